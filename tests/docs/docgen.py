"""Generated regions of the docs: code included from real files, reference tables built from the code.

A Markdown page in ``docs/`` may contain regions like::

    <!-- begin: include examples/physplan-example/pyproject.toml -->
    ...a fenced copy of the file...
    <!-- end: include -->

    <!-- begin: generated models physplan.models.world -->
    ...tables built from the pydantic models...
    <!-- end: generated -->

Everything between the markers is owned by this module. ``python tests/docs/docgen.py``
rewrites the regions in place; ``python tests/docs/docgen.py --check`` (and the test
``tests/docs/test_generated.py``) fails when a region differs from what the code and the
files say now, so the docs cannot drift from them.

Generators (``<!-- begin: generated NAME ARGS -->``):

``models MODULE``       one table per public pydantic model of MODULE: field, type, default,
                        constraints and description (the description carries the unit).
``ontology PART``       the classes or properties of ``ontologies/physplan.ttl``
                        (PART: classes, object-properties, datatype-properties,
                        annotation-properties), with domain, range and QUDT unit.
``cli``                 ``--help`` of every ``physplan`` command.
``hooks``               the list of hooks (names and signatures) in ``physplan.plugin.hookspecs``.
``hookdoc NAME``        the docstring of hook NAME, as a quote block.
``world SCENARIO``      a bundled scenario's floor, robot and boxes with their physical numbers.
``environment``         the environment variables physplan reads.
``modules DIRECTORY``    every Python module under DIRECTORY with the summary of its docstring.
``components``          every component of physplan's own plugins: kind, name, capabilities.
``docstring MODULE HEADING``  the part of MODULE's docstring after the paragraph that starts
                        with HEADING (reST definition lists become Markdown ones).
``report-schema``       the JSON Schema of the report file, generated from ``ReportFile``.

``docgen.py`` also rewrites ``core/physplan/schemas/report.schema.json`` (the schema shipped
in the package) when it differs from the one the code generates.
"""

from __future__ import annotations

import importlib
import inspect
import re
import sys
import types
import typing
from collections.abc import Callable
from enum import Enum
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
ONTOLOGY = ROOT / "ontologies" / "physplan.ttl"

_REGION = re.compile(
    r"(?P<begin><!-- begin: (?P<kind>include|generated) (?P<arg>[^>]*?) -->\n)"
    r"(?P<body>.*?)"
    r"(?P<end><!-- end: (?P=kind) -->)",
    re.DOTALL,
)

_LANGUAGES = {".py": "python", ".toml": "toml", ".ttl": "turtle", ".md": "markdown", ".yml": "yaml", ".cfg": "ini"}


# --- includes ------------------------------------------------------------------------------


def render_include(path: str) -> str:
    """A fenced copy of the repository file ``path`` (relative to the repository root)."""
    file = ROOT / path
    text = file.read_text(encoding="utf-8")
    if not text.endswith("\n"):
        text += "\n"
    fence = "````" if "```" in text else "```"
    return f"{fence}{_LANGUAGES.get(file.suffix, '')}\n{text}{fence}\n"


# --- pydantic models -----------------------------------------------------------------------


def _type_name(tp: Any) -> str:
    """A short, readable spelling of a field's type."""
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if origin is typing.Annotated:
        base = args[0]
        names = {getattr(m, "func", None).__name__ for m in args[1:] if hasattr(m, "func")}  # type: ignore[union-attr]
        if base is float and "_finite" in names:
            return "finite float"
        return _type_name(base)
    if origin is typing.Literal:
        return " | ".join(repr(a) for a in args)
    if origin in (typing.Union, types.UnionType):
        return " | ".join(_type_name(a) for a in args)
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            return f"tuple[{_type_name(args[0])}, ...]"
        return "tuple[" + ", ".join(_type_name(a) for a in args) + "]"
    if origin in (dict, list, set, frozenset) or (origin is not None and args):
        name = getattr(origin, "__name__", str(origin))
        return f"{name}[" + ", ".join(_type_name(a) for a in args) + "]"
    if tp is type(None):
        return "None"
    if isinstance(tp, type):
        return tp.__name__
    return str(tp)


def _constraints(info: Any) -> str:
    parts = []
    for meta in info.metadata:
        for attr, symbol in (("gt", ">"), ("ge", "≥"), ("lt", "<"), ("le", "≤")):
            if getattr(meta, attr, None) is not None:
                parts.append(f"{symbol} {getattr(meta, attr)}")
        if getattr(meta, "min_length", None) is not None:
            parts.append(f"length ≥ {meta.min_length}")
        if getattr(meta, "max_length", None) is not None:
            parts.append(f"length ≤ {meta.max_length}")
    return ", ".join(parts)


def _default(info: Any) -> str:
    if info.is_required():
        return "required"
    value = info.default
    if isinstance(value, Enum):
        return f"`{value.value}`"
    if hasattr(value, "model_dump"):
        return f"`{type(value).__name__}()`"
    return f"`{value!r}`"


def _cell(text: str) -> str:
    return " ".join(text.split()).replace("|", "\\|")


_ROLE = re.compile(r":\w+:`(?P<tilde>~?)(?P<target>[\w.]+)`")
_LITERAL = re.compile(r"``([^`]+)``")


def _first_paragraph(doc: str | None) -> str:
    """The first paragraph of a docstring, on one line, Sphinx roles turned into code spans."""
    if not doc:
        return ""
    text = " ".join(inspect.cleandoc(doc).split("\n\n")[0].split())
    text = _LITERAL.sub(lambda m: f"`{m[1]}`", text)
    return _ROLE.sub(lambda m: f"`{m['target'].rsplit('.', 1)[-1] if m['tilde'] else m['target']}`", text)


def render_models(module_name: str) -> str:
    """One section per public model (or enum) of ``module_name``, in ``__all__`` order."""
    from pydantic import BaseModel

    module = importlib.import_module(module_name)
    out: list[str] = []
    for name in module.__all__:
        obj = getattr(module, name)
        if isinstance(obj, type) and issubclass(obj, BaseModel):
            out.append(f"### {name}\n")
            out.append(f"{_cell(_first_paragraph(obj.__doc__))}\n")
            out.append("| field | type | default | constraints | description |")
            out.append("|---|---|---|---|---|")
            for field, info in obj.model_fields.items():
                type_name = _type_name(info.annotation)
                if type_name == "float" and any(
                    getattr(getattr(m, "func", None), "__name__", "") == "_finite" for m in info.metadata
                ):
                    type_name = "finite float"
                out.append(
                    f"| `{field}` | {_cell(type_name)} | {_default(info)} | "
                    f"{_constraints(info)} | {_cell(info.description or '')} |"
                )
            out.append("")
        elif isinstance(obj, type) and issubclass(obj, Enum):
            out.append(f"### {name}\n")
            out.append(f"{_cell(_first_paragraph(obj.__doc__))}\n")
            out.append("| value | meaning |")
            out.append("|---|---|")
            for member in obj:
                doc = member.__doc__ if member.__doc__ != obj.__doc__ else ""
                out.append(f"| `{member.value}` | {_cell(_first_paragraph(doc))} |")
            out.append("")
    return "\n".join(out)


# --- the ontology --------------------------------------------------------------------------

_PP = "https://w3id.org/physplan/onto#"
_QUDT_SYMBOLS = {
    "M": "m",
    "RAD": "rad",
    "KiloGM": "kg",
    "N": "N",
    "UNITLESS": "-",
    "N-SEC-PER-M": "N·s/m",
    "M-PER-SEC2": "m/s²",
    "M-PER-SEC": "m/s",
    "SEC": "s",
}


def _curie(term: Any) -> str:
    text = str(term)
    for prefix, ns in (
        ("pp", _PP),
        ("xsd", "http://www.w3.org/2001/XMLSchema#"),
        ("unit", "http://qudt.org/vocab/unit/"),
        ("owl", "http://www.w3.org/2002/07/owl#"),
        ("rdfs", "http://www.w3.org/2000/01/rdf-schema#"),
    ):
        if text.startswith(ns):
            return f"{prefix}:{text[len(ns) :]}"
    return f"<{text}>"


def ontology_terms(path: Path = ONTOLOGY) -> dict[str, list[dict[str, str]]]:
    """Every class and property the TBox declares, grouped by kind, sorted by IRI.

    Each term: ``iri`` (as a CURIE), ``label``, ``comment``, ``parent`` (rdfs:subClassOf or
    rdfs:subPropertyOf), ``domain``, ``range``, ``unit`` (QUDT CURIE), ``symbol`` (unit
    symbol), ``task_type``, ``region_kind``.
    """
    from rdflib import OWL, RDF, RDFS, Graph, Namespace, URIRef

    pp = Namespace(_PP)
    graph = Graph()
    graph.parse(path, format="turtle")
    kinds = {
        "classes": OWL.Class,
        "object-properties": OWL.ObjectProperty,
        "datatype-properties": OWL.DatatypeProperty,
        "annotation-properties": OWL.AnnotationProperty,
    }

    def one(subject: URIRef, predicate: URIRef) -> str:
        values = sorted(str(v) for v in graph.objects(subject, predicate))
        return ", ".join(values)

    def curies(subject: URIRef, predicate: URIRef) -> str:
        return ", ".join(sorted(_curie(v) for v in graph.objects(subject, predicate)))

    result: dict[str, list[dict[str, str]]] = {}
    for kind, owl_type in kinds.items():
        terms = []
        for subject in sorted(set(graph.subjects(RDF.type, owl_type)), key=str):
            if not isinstance(subject, URIRef) or not str(subject).startswith(_PP):
                continue
            unit = curies(subject, pp.unit)
            terms.append(
                {
                    "iri": _curie(subject),
                    "label": one(subject, RDFS.label),
                    "comment": one(subject, RDFS.comment),
                    "parent": curies(subject, RDFS.subClassOf) or curies(subject, RDFS.subPropertyOf),
                    "domain": curies(subject, RDFS.domain),
                    "range": curies(subject, RDFS.range),
                    "unit": unit,
                    "symbol": _QUDT_SYMBOLS.get(unit.removeprefix("unit:"), unit),
                    "task_type": one(subject, pp.taskType),
                    "region_kind": one(subject, pp.regionKind),
                    "functional": "yes" if (subject, RDF.type, OWL.FunctionalProperty) in graph else "",
                }
            )
        result[kind] = terms
    return result


def render_ontology(part: str) -> str:
    """A table of one part of the ontology (see :func:`ontology_terms`)."""
    terms = ontology_terms()[part]
    out: list[str] = []
    if part == "classes":
        out += ["| class | subclass of | task type | region kind | meaning |", "|---|---|---|---|---|"]
        for t in terms:
            out.append(
                f"| `{t['iri']}` | {_code(t['parent'])} | {_code(t['task_type'])} | {_code(t['region_kind'])} | "
                f"{_cell(t['comment'])} |"
            )
    elif part == "datatype-properties":
        out += ["| property | domain | range | unit | functional | meaning |", "|---|---|---|---|---|---|"]
        for t in terms:
            unit = f"`{t['unit']}` [{t['symbol']}]" if t["unit"] else ""
            out.append(
                f"| `{t['iri']}` | {_code(t['domain'])} | {_code(t['range'])} | {unit} | {t['functional']} | "
                f"{_cell(t['comment'])} |"
            )
    elif part in ("object-properties", "annotation-properties"):
        out += ["| property | subproperty of | domain | range | functional | meaning |", "|---|---|---|---|---|---|"]
        for t in terms:
            out.append(
                f"| `{t['iri']}` | {_code(t['parent'])} | {_code(t['domain'])} | {_code(t['range'])} | "
                f"{t['functional']} | {_cell(t['comment'])} |"
            )
    else:
        raise ValueError(f"unknown ontology part {part!r}")
    return "\n".join(out) + "\n"


def _code(text: str) -> str:
    return ", ".join(f"`{part}`" for part in text.split(", ")) if text else ""


# --- the CLI and the hooks -----------------------------------------------------------------


def render_cli() -> str:
    """``physplan COMMAND --help`` for every command, in name order."""
    import click
    from physplan.cli import cli

    out: list[str] = []
    group_ctx = click.Context(cli, info_name="physplan", **cli.context_settings)
    for name in sorted(cli.list_commands(group_ctx)):
        command = cli.get_command(group_ctx, name)
        assert command is not None
        ctx = click.Context(command, info_name=name, parent=group_ctx, terminal_width=100, max_content_width=100)
        help_text = command.get_help(ctx)
        out.append(f"### physplan {name}\n")
        out.append(f"```text\n{help_text}\n```\n")
    return "\n".join(out)


def hook_signature(function: Callable[..., Any]) -> str:
    """``name(param: Type, ...) -> Return`` exactly as the hookspec declares it."""
    sig = inspect.signature(function)
    params = []
    for param in sig.parameters.values():
        annotation = param.annotation
        text = param.name
        if annotation is not inspect.Parameter.empty:
            text += f": {annotation if isinstance(annotation, str) else _type_name(annotation)}"
        params.append(text)
    ret = sig.return_annotation
    ret_text = "" if ret is inspect.Signature.empty else f" -> {ret if isinstance(ret, str) else _type_name(ret)}"
    return f"{function.__name__}({', '.join(params)}){ret_text}"


def hookspecs() -> dict[str, Callable[..., Any]]:
    """Every hook ``physplan.plugin.hookspecs`` declares (marked with ``@hookspec``), by name."""
    from physplan.plugin import hookspecs as module

    return {
        name: obj
        for name, obj in vars(module).items()
        if name.startswith("physplan_") and callable(obj) and hasattr(obj, f"{module.PROJECT}_spec")
    }


def render_hookdoc(name: str) -> str:
    """The full docstring of hook ``name`` as Markdown (a quote block), so its section says what the code says."""
    doc = inspect.cleandoc(hookspecs()[name].__doc__ or "")
    paragraphs = []
    for paragraph in doc.split("\n\n"):
        text = " ".join(paragraph.split())
        text = re.sub(r"^:param (\w+): ", r"**\1**: ", text)
        text = re.sub(r"^\.\. versionadded:: (\S+)$", r"*Added in version \1.*", text)
        text = _LITERAL.sub(lambda m: f"`{m[1]}`", text)
        text = _ROLE.sub(lambda m: f"`{m['target'].rsplit('.', 1)[-1] if m['tilde'] else m['target']}`", text)
        paragraphs.append("> " + text)
    return "\n>\n".join(paragraphs) + "\n"


def render_hooks() -> str:
    """A table of the hooks, their signatures and the first line of their docs."""
    out = ["| hook | registers |", "|---|---|"]
    for name, function in hookspecs().items():  # declaration order: pipeline order
        out.append(f"| [`{hook_signature(function)}`](#{name}) | {_cell(_first_paragraph(function.__doc__))} |")
    return "\n".join(out) + "\n"


# --- bundled components ----------------------------------------------------------------------


def render_components() -> str:
    """Every component of the plugins physplan itself ships (its own entry points only, so
    that third-party plugins installed alongside do not change the page)."""
    import importlib.metadata

    from physplan.plugin.hookspecs import PROJECT
    from physplan.plugin.manager import PluginManager
    from physplan.plugin.registry import KINDS

    manager = PluginManager(entry_points=False)
    for ep in sorted(importlib.metadata.entry_points(group=PROJECT), key=lambda e: e.name):
        if ep.dist is not None and ep.dist.name == "physplan":
            manager.register(ep.load(), ep.name)
    out = ["| kind | name | plugin | capabilities | description |", "|---|---|---|---|---|"]
    for kind in KINDS:
        for c in manager.registry(kind):
            caps = ", ".join(f"`{cap}`" for cap in sorted(c.capabilities))
            out.append(f"| {kind} | `{c.name}` | `{c.plugin}` | {caps} | {_cell(c.description)} |")
    return "\n".join(out) + "\n"


# --- the environment ---------------------------------------------------------------------


def render_environment() -> str:
    """Every environment variable physplan reads: the plugin allow/block lists and the default components."""
    from physplan.plugin.defaults import DEFAULTS
    from physplan.plugin.manager import ALLOW_ENV, BLOCK_ENV

    out = ["| variable | effect | default |", "|---|---|---|"]
    out.append(
        f"| `{ALLOW_ENV}` | comma-separated entry-point names: load only these plugins (set but empty: none) | unset: all |"
    )
    out.append(f"| `{BLOCK_ENV}` | comma-separated entry-point names: never load these plugins | unset: none |")
    for kind, name in DEFAULTS.items():
        out.append(f"| `PHYSPLAN_DEFAULT_{kind.upper()}` | the {kind} component used when none is named | `{name}` |")
    return "\n".join(out) + "\n"


# --- a scenario's world, summarised ---------------------------------------------------------


def render_world(scenario: str) -> str:
    """One table of a bundled scenario's physical numbers, read through its knowledge source."""
    import physplan

    world = physplan.load_scenario(scenario).world
    assert world is not None
    b, robot = world.bounds, world.robot
    out = ["| body | numbers |", "|---|---|"]
    out.append(
        f"| floor | {b.x_max - b.x_min:g} m × {b.y_max - b.y_min:g} m "
        f"(x {b.x_min:g}..{b.x_max:g}, y {b.y_min:g}..{b.y_max:g}) |"
    )
    out.append(
        f"| `{robot.name}` | disc r = {robot.shape.radius:g} m, {robot.mass:g} kg, "
        f"max force {robot.max_force:g} N, drag {robot.drag:g} N·s/m |"
    )
    for body in world.movable:
        out.append(
            f"| `{body.name}` | {body.mass:g} kg, μ = {body.friction:g}: slides under "
            f"μ·m·g = {world.sliding_force(body):.1f} N |"
        )
    out.append(f"| fixed obstacles | {', '.join(f'`{f.name}`' for f in world.fixed)} |")
    return "\n".join(out) + "\n"


# --- the module map ----------------------------------------------------------------------


def _module_summary(path: Path) -> str:
    """The first sentence-paragraph of a module's docstring, read without importing it."""
    import ast

    doc = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8"))) or ""
    return _cell(_first_paragraph(doc))


def render_modules(directory: str) -> str:
    """A table of every Python module under ``directory`` (a repository path) and its docstring's summary."""
    root = ROOT / directory
    out = ["| module | what it is |", "|---|---|"]
    for path in sorted(root.rglob("*.py")):
        if "__pycache__" in path.parts:
            continue
        relative = path.relative_to(ROOT).as_posix()
        out.append(f"| `{relative}` | {_module_summary(path)} |")
    return "\n".join(out) + "\n"


# --- docstrings ----------------------------------------------------------------------------


def render_docstring(module_name: str, *heading: str) -> str:
    """The part of a module's docstring after the paragraph starting with ``heading``, as Markdown.

    reST definition lists (a ````term```` line, then indented text) become Markdown
    definition lists; ````literal```` becomes a code span; Sphinx roles become code spans.
    """
    module = importlib.import_module(module_name)
    doc = inspect.cleandoc(module.__doc__ or "")
    start = doc.find(" ".join(heading))
    if start < 0:
        raise ValueError(f"{module_name}'s docstring has no paragraph starting {' '.join(heading)!r}")
    lines = doc[start:].split("\n")[1:]
    out: list[str] = []
    definition: list[str] = []

    def flush() -> None:
        if definition:
            out.append(": " + " ".join(definition))
            out.append("")
            definition.clear()

    for line in lines:
        if not line.strip():
            continue
        if line.startswith((" ", "\t")):
            definition.append(line.strip())
        else:
            flush()
            out.append(line.strip())
    flush()
    text = "\n".join(out)
    text = _LITERAL.sub(lambda m: f"`{m[1]}`", text)
    return _ROLE.sub(lambda m: f"`{m['target'].rsplit('.', 1)[-1] if m['tilde'] else m['target']}`", text) + "\n"


# --- the report's JSON Schema ---------------------------------------------------------------

REPORT_SCHEMA = ROOT / "core" / "physplan" / "schemas" / "report.schema.json"


def _report_schema_text() -> str:
    from physplan.models.report import report_schema_text

    return report_schema_text()


def render_report_schema() -> str:
    """The report file's JSON Schema as a fenced block (the text of the shipped file)."""
    return f"```json\n{_report_schema_text()}```\n"


# --- regions -------------------------------------------------------------------------------

_GENERATORS: dict[str, Callable[..., str]] = {
    "models": render_models,
    "ontology": render_ontology,
    "cli": render_cli,
    "hooks": render_hooks,
    "hookdoc": render_hookdoc,
    "docstring": render_docstring,
    "components": render_components,
    "modules": render_modules,
    "environment": render_environment,
    "world": render_world,
    "report-schema": render_report_schema,
}


def render_region(kind: str, arg: str) -> str:
    """The content a region should have now."""
    if kind == "include":
        return render_include(arg.strip())
    name, *args = arg.split()
    return _GENERATORS[name](*args)


def regenerate(text: str) -> str:
    """``text`` with every region rendered afresh."""

    def replace(match: re.Match[str]) -> str:
        return match["begin"] + render_region(match["kind"], match["arg"]) + match["end"]

    return _REGION.sub(replace, text)


def regions(text: str) -> list[tuple[str, str, str]]:
    """(kind, argument, current body) of every region in ``text``."""
    return [(m["kind"], m["arg"], m["body"]) for m in _REGION.finditer(text)]


def pages() -> list[Path]:
    """Every Markdown page of the docs."""
    return sorted(DOCS.rglob("*.md"))


def stale_pages() -> list[Path]:
    """Pages whose regions differ from what would be generated now."""
    return [page for page in pages() if regenerate(page.read_text(encoding="utf-8")) != page.read_text("utf-8")]


def main(argv: list[str]) -> int:
    """``docgen.py`` rewrites stale pages; ``docgen.py --check`` only lists them (exit 1 if any)."""
    check = "--check" in argv
    schema_stale = REPORT_SCHEMA.read_text(encoding="utf-8") != _report_schema_text()
    if schema_stale:
        print(f"{'stale' if check else 'regenerated'}: {REPORT_SCHEMA.relative_to(ROOT)}")
        if not check:
            REPORT_SCHEMA.write_text(_report_schema_text(), encoding="utf-8")
    stale = stale_pages()
    for page in stale:
        print(f"{'stale' if check else 'regenerated'}: {page.relative_to(ROOT)}")
        if not check:
            page.write_text(regenerate(page.read_text(encoding="utf-8")), encoding="utf-8")
    return 1 if check and (stale or schema_stale) else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
