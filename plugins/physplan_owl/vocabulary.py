"""The physplan ontology's namespace, the bundled ontology files, and reading RDF files.

The TBox (``physplan.ttl``), the SHACL shapes (``shapes.ttl``) and the paper's
domain (``paper-domain.ttl``) ship in the package ``physplan_owl.ontologies``
and are read with :mod:`importlib.resources`. A scenario ``owl:imports`` the
domain it uses by IRI; :func:`load_with_imports` resolves the bundled IRIs to
those files (no network access ever), and relative or ``file:`` IRIs to files.
"""

from __future__ import annotations

import contextlib
import importlib.resources
import logging
import re
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from urllib.parse import unquote, urlparse

from physplan.errors import ScenarioError
from physplan.files import check_input
from rdflib import OWL, RDF, Graph, Namespace, URIRef
from rdflib.term import Node

__all__ = [
    "BUNDLED_IMPORTS",
    "ONTOLOGY_IRI",
    "PAPER_DOMAIN_IRI",
    "PP",
    "LoadedGraph",
    "bundled_graph",
    "format_for",
    "load_with_imports",
    "local_name",
    "parse_file",
    "qname",
]

PP = Namespace("https://w3id.org/physplan/onto#")
"""The physplan vocabulary (prefix ``pp:``)."""

ONTOLOGY_IRI = "https://w3id.org/physplan/onto"
PAPER_DOMAIN_IRI = "https://w3id.org/physplan/paper-domain"
SHAPES_IRI = "https://w3id.org/physplan/shapes"

BUNDLED_IMPORTS: dict[str, str] = {
    ONTOLOGY_IRI: "physplan.ttl",
    PAPER_DOMAIN_IRI: "paper-domain.ttl",
    SHAPES_IRI: "shapes.ttl",
}
"""Ontology IRI → file name in ``physplan_owl.ontologies``."""

_FORMATS = {".ttl": "turtle", ".nt": "nt", ".owl": "xml", ".rdf": "xml", ".xml": "xml"}

_cache: dict[str, Graph] = {}


def local_name(node: Node) -> str:
    """The part of an IRI after ``#`` (or the last ``/``): the task-level name."""
    text = str(node)
    if "#" in text:
        return text.rsplit("#", 1)[1]
    return text.rstrip("/").rsplit("/", 1)[-1]


def qname(node: Node) -> str:
    """``pp:mass`` for physplan terms, the local name for anything else."""
    text = str(node)
    if text.startswith(str(PP)):
        return "pp:" + text[len(str(PP)) :]
    if text.startswith(str(RDF)):
        return "rdf:" + text[len(str(RDF)) :]
    if text.startswith(str(OWL)):
        return "owl:" + text[len(str(OWL)) :]
    return local_name(node)


def format_for(path: Path) -> str:
    """The rdflib parser name for ``path``, by suffix (``.owl`` files are sniffed)."""
    suffix = path.suffix.lower()
    fmt = _FORMATS.get(suffix)
    if fmt is None:
        raise ScenarioError(
            f"not an RDF file (suffix {suffix or 'none'}; expected .ttl .owl .rdf .xml .nt)", source=str(path)
        )
    if suffix == ".owl":
        # Protégé writes RDF/XML by default, but an .owl file may hold Turtle too.
        with path.open("rb") as handle:
            head = handle.read(256).lstrip()
        if not head.startswith(b"<"):
            fmt = "turtle"
    return fmt


_LINE = re.compile(r"at line (\d+)")


def _syntax_message(exc: Exception, fmt: str, data: bytes) -> tuple[str, str | None]:
    """A one-line description of a parser failure and the line it points at."""
    kind = {"turtle": "Turtle", "xml": "RDF/XML", "nt": "N-Triples"}[fmt]
    text = " ".join(str(exc).split())
    line: int | None = None
    if hasattr(exc, "getLineNumber"):  # xml.sax.SAXParseException
        line = exc.getLineNumber()
        text = exc.getMessage() if hasattr(exc, "getMessage") else text
    else:
        match = _LINE.search(text)
        if match:
            line = int(match.group(1))
        why = re.search(r"Bad syntax \((.*?)\) at \^", text)
        if why:
            text = why.group(1)
        elif fmt == "nt":
            line = _first_bad_ntriples_line(data)
    if line is None:
        return f"{kind} syntax error: {text}", None
    return f"{kind} syntax error: {text}", f"line {line}"


def _first_bad_ntriples_line(data: bytes) -> int | None:
    """rdflib's N-Triples errors do not say where: find the first line that fails alone."""
    for number, raw in enumerate(data.splitlines(), start=1):
        stripped = raw.strip()
        if not stripped or stripped.startswith(b"#"):
            continue
        try:
            Graph().parse(data=raw.decode("utf-8", "replace"), format="nt")
        except Exception:  # any parser failure marks the line
            return number
    return None


MAX_ENTITY_LENGTH = 4096
"""The longest replacement text an RDF/XML entity may declare [characters] (Protégé's are namespace IRIs)."""

_ENTITY = re.compile(rb"<!ENTITY\s+(%\s+)?([^\s>]+)\s+(SYSTEM|PUBLIC|\"([^\"]*)\"|'([^']*)')", re.IGNORECASE)


def _check_entities(data: bytes, path: Path) -> None:
    """Refuse the entity declarations that make an XML parser expand without bound ("billion laughs")
    or read other files: entities that use other entities, external ones, parameter ones, long ones.
    Plain abbreviations such as Protégé's ``<!ENTITY owl "http://www.w3.org/2002/07/owl#">`` pass."""
    if b"<!ENTITY" not in data.upper() and b"<!entity" not in data:
        return
    for match in _ENTITY.finditer(data):
        name = match.group(2).decode("utf-8", "replace")
        value = match.group(4) if match.group(4) is not None else match.group(5)
        if match.group(1) or value is None:
            why = "a parameter entity" if match.group(1) else "an external entity"
            raise ScenarioError(f"RDF/XML declares {why} {name!r}, which physplan does not read", source=str(path))
        if b"&" in value or b"%" in value:
            raise ScenarioError(
                f"RDF/XML entity {name!r} refers to other entities: nested entity expansion is refused",
                source=str(path),
            )
        if len(value) > MAX_ENTITY_LENGTH:
            raise ScenarioError(
                f"RDF/XML entity {name!r} is {len(value)} characters long (at most {MAX_ENTITY_LENGTH})",
                source=str(path),
            )


@contextlib.contextmanager
def _quiet_rdflib() -> Iterator[None]:
    """rdflib logs its own traceback for a literal it cannot convert; physplan reports the element instead."""
    logger = logging.getLogger("rdflib")
    level = logger.level
    logger.setLevel(logging.CRITICAL)
    try:
        yield
    finally:
        logger.setLevel(level)


def parse_file(path: Path, fmt: str | None = None) -> Graph:
    """Parse one RDF file.

    Only what :func:`physplan.files.check_input` lets through is read (an
    existing regular file of at most 64 MiB), and RDF/XML entity declarations
    that could expand without bound are refused.

    :raises ScenarioError: for a missing, unreadable, irregular or oversized
        file, a refused entity, or a syntax error (with its line).
    """
    check_input(path, what="scenario file")
    fmt = fmt or format_for(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise ScenarioError(f"cannot read file: {exc.strerror}", source=str(path)) from exc
    if fmt == "xml":
        _check_entities(data, path)
    graph = Graph()
    try:
        with _quiet_rdflib():
            graph.parse(data=data, format=fmt, publicID=path.resolve().as_uri())
    except Exception as exc:  # rdflib raises many unrelated types for malformed input
        message, where = _syntax_message(exc, fmt, data)
        raise ScenarioError(message, source=str(path), element=where) from None
    return graph


def bundled_graph(name: str) -> Graph:
    """The parsed bundled ontology file ``name`` (cached; do not modify it)."""
    if name not in _cache:
        resource = importlib.resources.files("physplan_owl.ontologies").joinpath(name)
        graph = Graph()
        graph.parse(data=resource.read_bytes(), format="turtle")
        _cache[name] = graph
    return _cache[name]


@dataclass
class LoadedGraph:
    """A scenario file and everything it imports.

    :ivar user: the triples of the file itself.
    :ivar merged: the file, its imports (transitively) and the physplan TBox.
    """

    user: Graph
    merged: Graph


def _resolve(iri: str, base: Path) -> tuple[str, Graph]:
    if iri in BUNDLED_IMPORTS:
        return iri, bundled_graph(BUNDLED_IMPORTS[iri])
    parsed = urlparse(iri)
    if parsed.scheme == "file":
        target = Path(unquote(parsed.path))
    elif not parsed.scheme:
        target = base.parent / iri
    else:
        known = ", ".join(sorted(BUNDLED_IMPORTS))
        raise ScenarioError(
            f"cannot resolve owl:imports <{iri}>: physplan never downloads; import a bundled ontology ({known}) "
            "or a local file",
            source=str(base),
            element=iri,
        )
    return str(target.resolve()), parse_file(target)


def load_with_imports(path: Path, fmt: str | None = None) -> LoadedGraph:
    """Parse ``path``, follow its ``owl:imports`` and add the physplan TBox.

    :raises ScenarioError: for unreadable or malformed files and unresolvable imports.
    """
    user = parse_file(path, fmt)
    merged = Graph()
    merged.bind("pp", PP)
    for triple in user:
        merged.add(triple)
    done: set[str] = set()
    pending: list[tuple[str, Path]] = [(str(o), path) for o in user.objects(None, OWL.imports)]
    pending.append((ONTOLOGY_IRI, path))
    while pending:
        iri, base = pending.pop()
        if iri in done:
            continue
        key, graph = _resolve(iri, base)
        done.add(iri)
        done.add(key)
        for triple in graph:
            merged.add(triple)
        next_base = Path(key) if key not in BUNDLED_IMPORTS else base
        pending.extend((str(o), next_base) for o in graph.objects(None, OWL.imports) if isinstance(o, URIRef))
    return LoadedGraph(user=user, merged=merged)
