"""The benchmark's PDDL domain and problem, read by physplan's own PDDL reader after three repairs.

The published files have defects that a strict reader refuses; each is repaired
in a temporary copy and reported in one sentence naming the file and line:

* a problem file that ends before its ``(define`` is closed (every Blocksworld
  and clutter problem, the non-monotonic one): the missing ``)`` are added;
* a domain that types its predicates (``?x - objs``) without declaring the types
  (Blocksworld, clutter, non-monotonic): ``(:types ...)`` and ``:typing`` are added;
* an initial fact naming an object the problem does not declare (Blocksworld C's
  ``(clear d)``): the fact is left out and handed back (:attr:`TaskFiles.dropped`),
  so that the start state derived from the scene reports it with what the scene has.

The copies are read with :func:`physplan.load_scenario`, so whichever knowledge
source reads PDDL (the bundled ``pddl`` plugin) builds the
:class:`~physplan.Domain` and :class:`~physplan.Problem`; this module parses only
as much of the text as the repairs need.
"""

from __future__ import annotations

import re
import tempfile
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import physplan
from physplan.errors import DomainError, ScenarioError
from physplan.models import Atom, FrozenModel, Scenario
from pydantic import Field

__all__ = ["DroppedFact", "TaskFiles", "find_domain", "is_domain_file", "load_task"]

MAX_PDDL_BYTES = 16 * 1024 * 1024
"""The largest PDDL file read for repair, in bytes."""


class DroppedFact(FrozenModel):
    """An initial fact left out of the problem because it names an undeclared object."""

    atom: Atom = Field(description="the fact as written")
    unknown: tuple[str, ...] = Field(min_length=1, description="its arguments that are no declared object")
    line: int = Field(ge=1, description="line of the problem file it is on")
    file: str = Field(description="the problem file's name")

    @property
    def sentence(self) -> str:
        """What was left out and why, naming the file and line."""
        names = ", ".join(repr(u) for u in self.unknown)
        return (
            f"{self.file}: line {self.line}: initial fact {self.atom} names {names}, "
            "which the problem does not declare; left out"
        )


class TaskFiles(FrozenModel):
    """The task level of a benchmark problem: what physplan's PDDL reader made of the repaired files."""

    domain_file: str = Field(description="the domain file")
    problem_file: str = Field(description="the problem file")
    scenario: Scenario = Field(description="task-level scenario (no world); source is the problem file")
    repairs: tuple[str, ...] = Field((), description="one sentence per repair of the text (parentheses, types)")
    dropped: tuple[DroppedFact, ...] = Field((), description="initial facts left out (undeclared objects)")


# --- a scanner that keeps character offsets -------------------------------------------------------


@dataclass
class _Node:
    """An s-expression: a symbol (``text``) or a list (``items``), with its span in the file."""

    start: int
    end: int = -1
    line: int = 1
    text: str | None = None
    items: list[_Node] = field(default_factory=list)

    def head(self) -> str | None:
        if self.items and self.items[0].text is not None:
            return self.items[0].text.lower()
        return None

    def section(self, key: str) -> _Node | None:
        return next((n for n in self.items if n.head() == key), None)


_TOKEN = re.compile(r";[^\n]*|\(|\)|[^\s();]+")


@dataclass
class _Scan:
    """The top-level forms of a file, and how many ``(`` are still open at its end."""

    forms: list[_Node]
    unclosed: list[_Node]
    surplus: bool


def _scan(text: str) -> _Scan:
    stack: list[_Node] = []
    forms: list[_Node] = []
    surplus = False
    for match in _TOKEN.finditer(text):
        token = match.group()
        if token.startswith(";"):
            continue
        line = text.count("\n", 0, match.start()) + 1
        if token == "(":
            stack.append(_Node(start=match.start(), line=line))
        elif token == ")":
            if not stack:
                surplus = True
                continue
            node = stack.pop()
            node.end = match.end()
            (stack[-1].items if stack else forms).append(node)
        else:
            symbol = _Node(start=match.start(), end=match.end(), line=line, text=token)
            (stack[-1].items if stack else forms).append(symbol)
    unclosed = list(stack)
    # Close what is left open so that the structure can still be inspected.
    while stack:
        node = stack.pop()
        node.end = len(text)
        (stack[-1].items if stack else forms).append(node)
    return _Scan(forms=forms, unclosed=unclosed, surplus=surplus)


def _define(scan: _Scan, kind: str) -> tuple[_Node, str] | None:
    """The ``(define (KIND NAME) ...)`` form and NAME, if the file has one."""
    for form in scan.forms:
        if form.head() == "define" and len(form.items) > 1:
            header = form.items[1]
            if header.head() == kind and len(header.items) > 1 and header.items[1].text:
                return form, header.items[1].text.lower()
    return None


def _read(path: Path) -> str:
    if not path.is_file():
        raise ScenarioError("no such file" if not path.exists() else "is not a file", source=str(path))
    size = path.stat().st_size
    if size > MAX_PDDL_BYTES:
        raise ScenarioError(f"is {size} bytes, more than a PDDL file may be ({MAX_PDDL_BYTES})", source=str(path))
    try:
        return path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ScenarioError(f"is not UTF-8 text (byte {exc.start})", source=str(path)) from None


# --- the repairs --------------------------------------------------------------------------------------


def _close(text: str, scan: _Scan, name: str) -> tuple[str, list[str]]:
    if not scan.unclosed or scan.surplus:
        return text, []
    outer = scan.unclosed[0]
    count = len(scan.unclosed)
    first = next((i.text for i in outer.items if i.text), "")
    what = f"the '({first}' on line {outer.line}" if first else f"the '(' on line {outer.line}"
    noun = "')'" if count == 1 else f"{count} ')'"
    sentence = f"{name}: {what} is never closed; read with {noun} added at the end"
    return text.rstrip() + "\n" + ")" * count + "\n", [sentence]


def _typed_names(items: Sequence[_Node]) -> Iterator[str]:
    """The type names of a typed list (``a b - t c - u`` → t, u)."""
    for i, item in enumerate(items[:-1]):
        if item.text == "-" and items[i + 1].text:
            yield str(items[i + 1].text).lower()


def _declare_types(text: str, scan: _Scan, name: str) -> tuple[str, list[str]]:
    found = _define(scan, "domain")
    if found is None:
        return text, []
    define, _ = found
    used: list[str] = []

    def collect(items: Sequence[_Node]) -> None:
        for kind in _typed_names(items):
            if kind not in used and kind != "object":
                used.append(kind)

    constants = define.section(":constants")
    if constants:
        collect(constants.items[1:])
    predicates = define.section(":predicates")
    for predicate in predicates.items[1:] if predicates else ():
        collect(predicate.items[1:])
    for action in (n for n in define.items if n.head() == ":action"):
        for i, item in enumerate(action.items[:-1]):
            if (item.text or "").lower() == ":parameters":
                collect(action.items[i + 1].items)
    types = define.section(":types")
    declared = {str(i.text).lower() for i in types.items[1:] if i.text and i.text != "-"} if types else set()
    missing = [t for t in used if t not in declared]
    if not missing:
        return text, []
    # Inserted on existing lines, so that the reader's line numbers still match the file.
    edits: list[tuple[int, str]] = []
    requirements = define.section(":requirements")
    typing = requirements is not None and ":typing" in {(i.text or "").lower() for i in requirements.items}
    declaration = "(:types " + " ".join(missing) + ")"
    if types is not None:
        edits.append((types.end - 1, " " + " ".join(missing)))
    elif requirements is not None:
        edits.append((requirements.end, " " + declaration))
    else:
        edits.append((define.items[1].end, " (:requirements :strips :typing) " + declaration))
    if requirements is not None and not typing:
        edits.append((requirements.end - 1, " :typing"))
    added_typing = not typing
    for offset, insert in sorted(edits, reverse=True):
        text = text[:offset] + insert + text[offset:]
    line = predicates.line if predicates else define.line
    plural = "s" if len(missing) > 1 else ""
    what = f"type{plural} {', '.join(missing)} used from line {line} but not declared"
    also = " and ':typing'" if added_typing else ""
    return text, [f"{name}: {what}; read with '(:types {' '.join(missing)})'{also} added"]


def _drop_unknown_facts(text: str, scan: _Scan, name: str, constants: Sequence[str]) -> tuple[str, list[DroppedFact]]:
    found = _define(scan, "problem")
    if found is None:
        return text, []
    define, _ = found
    objects = define.section(":objects")
    init = define.section(":init")
    if objects is None or init is None:
        return text, []
    declared = {str(i.text).lower() for i in objects.items[1:] if i.text}
    declared -= {"-"}
    declared -= set(_typed_names(objects.items[1:]))
    declared |= {c.lower() for c in constants}
    dropped: list[DroppedFact] = []
    spans: list[tuple[int, int]] = []
    for fact in init.items[1:]:
        parts = [i.text for i in fact.items]
        if not parts or any(p is None for p in parts):
            continue  # not a plain atom: the reader says what is wrong
        symbols = [str(p).lower() for p in parts]
        unknown = tuple(dict.fromkeys(a for a in symbols[1:] if a not in declared))
        if unknown:
            try:
                atom = Atom(predicate=symbols[0], args=tuple(symbols[1:]))
            except ValueError:
                continue
            dropped.append(DroppedFact(atom=atom, unknown=unknown, line=fact.line, file=name))
            spans.append((fact.start, fact.end))
    for start, end in sorted(spans, reverse=True):
        text = text[:start] + text[end:]
    return text, dropped


def _constants(domain_text: str) -> list[str]:
    found = _define(_scan(domain_text), "domain")
    if found is None:
        return []
    section = found[0].section(":constants")
    if section is None:
        return []
    kinds = set(_typed_names(section.items[1:]))
    return [str(i.text) for i in section.items[1:] if i.text and i.text != "-" and i.text.lower() not in kinds]


def is_domain_file(path: str | Path) -> bool:
    """Whether ``path`` is a PDDL file that defines a domain (False for one that cannot be read)."""
    try:
        return _define(_scan(_read(Path(path))), "domain") is not None
    except ScenarioError:
        return False


def find_domain(problem: str | Path) -> Path:
    """The domain file of ``problem``: ``domain.pddl`` beside it, else the ``.pddl`` beside it defining its domain.

    :raises ScenarioError: if the problem names no domain or none is beside it.
    """
    problem = Path(problem)
    found = _define(_scan(_read(problem)), "problem")
    wanted = None
    if found is not None:
        section = found[0].section(":domain")
        if section is not None and len(section.items) > 1 and section.items[1].text:
            wanted = section.items[1].text.lower()
    if wanted is None:
        raise ScenarioError("expected '(define (problem NAME) (:domain NAME) ...)'", source=str(problem))
    folder = problem.parent
    beside = folder / "domain.pddl"
    candidates = [beside] if beside.is_file() else []
    candidates += sorted(p for p in folder.glob("*.pddl") if p not in (beside, problem))
    for candidate in candidates:
        try:
            defined = _define(_scan(_read(candidate)), "domain")
        except ScenarioError:
            continue
        if defined is not None and defined[1] == wanted:
            return candidate
    raise ScenarioError(f"no domain file for domain {wanted!r} beside it (domain.pddl or *.pddl)", source=str(problem))


def load_task(problem: str | Path, domain: str | Path | None = None) -> TaskFiles:
    """Read a benchmark PDDL problem and its domain, repairing the published defects first.

    :param problem: the problem file.
    :param domain: the domain file; default: found beside the problem (:func:`find_domain`).
    :returns: the scenario (``source`` is ``problem``), the repairs made and the facts left out.
    :raises ScenarioError: naming the original file (and line) for anything the
        repairs do not cover.
    :raises DomainError: for a domain that breaks physplan's model invariants.
    """
    problem = Path(problem)
    domain = Path(domain) if domain is not None else find_domain(problem)
    domain_text = _read(domain)
    problem_text = _read(problem)
    repairs: list[str] = []
    domain_text, made = _close(domain_text, _scan(domain_text), domain.name)
    repairs += made
    domain_text, made = _declare_types(domain_text, _scan(domain_text), domain.name)
    repairs += made
    problem_text, made = _close(problem_text, _scan(problem_text), problem.name)
    repairs += made
    problem_text, dropped = _drop_unknown_facts(
        problem_text, _scan(problem_text), problem.name, _constants(domain_text)
    )
    with tempfile.TemporaryDirectory(prefix="physplan-tamp-") as folder:
        copy_domain = Path(folder) / "domain.pddl"
        copy_problem = Path(folder) / ("problem.pddl" if problem.name == "domain.pddl" else problem.name)
        copy_domain.write_text(domain_text, encoding="utf-8")
        copy_problem.write_text(problem_text, encoding="utf-8")
        try:
            scenario = physplan.load_scenario(copy_problem)
        except ScenarioError as exc:
            original = domain if exc.source == str(copy_domain) else problem
            raise ScenarioError(exc.detail, source=str(original), element=exc.element) from None
        except DomainError as exc:
            text = str(exc).replace(str(copy_domain), str(domain)).replace(str(copy_problem), str(problem))
            raise DomainError(text) from None
    scenario = scenario.model_copy(update={"source": str(problem)})
    return TaskFiles(
        domain_file=str(domain),
        problem_file=str(problem),
        scenario=scenario,
        repairs=tuple(repairs),
        dropped=tuple(dropped),
    )
