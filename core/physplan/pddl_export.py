"""Writing a task level (:class:`~physplan.Domain` + :class:`~physplan.Problem`) as PDDL text.

The output is plain PDDL 1.2 with typing: other planners read it. Goal
alternatives become ``(or (and ...) (and ...))`` and the requirement
``:disjunctive-preconditions`` is declared, in the domain and in the problem
(some parsers read the problem's requirements only). Negative preconditions
become ``(not ...)`` with ``:negative-preconditions``. Motion kinds and roles
have no PDDL form; they are written as comments.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

from physplan.errors import PhysplanError
from physplan.models import Atom, Domain, Problem

__all__ = ["domain_text", "problem_text", "requirements", "write_pddl"]


def requirements(domain: Domain, problem: Problem | None = None) -> tuple[str, ...]:
    """The PDDL requirements the domain (and the problem's goal) needs, in a fixed order."""
    needed = list(domain.requirements) or [":strips"]
    if domain.types and ":typing" not in needed:
        needed.append(":typing")
    if any(a.negative_preconditions for a in domain.actions) and ":negative-preconditions" not in needed:
        needed.append(":negative-preconditions")
    if problem is not None and len(problem.goal) > 1 and ":disjunctive-preconditions" not in needed:
        needed.append(":disjunctive-preconditions")
    return tuple(needed)


def _atom(atom: Atom) -> str:
    return str(atom)


def _conjunction(atoms: Iterable[str]) -> str:
    items = list(atoms)
    if len(items) == 1:
        return items[0]
    return "(and" + "".join(f" {a}" for a in items) + ")" if items else "(and)"


def _typed(names: Iterable[tuple[str, str]]) -> str:
    """``a b - t1 c - t2``: consecutive names of one type share the ``- type``."""
    out: list[str] = []
    group: list[str] = []
    current: str | None = None
    for name, kind in names:
        if current is not None and kind != current:
            out.append(" ".join(group) + f" - {current}")
            group = []
        group.append(name)
        current = kind
    if group:
        out.append(" ".join(group) + f" - {current}")
    return " ".join(out)


def domain_text(domain: Domain, problem: Problem | None = None) -> str:
    """The PDDL domain file (``problem`` only adds the requirements its goal needs)."""
    lines = [f"(define (domain {domain.name})"]
    lines.append(f"  (:requirements {' '.join(requirements(domain, problem))})")
    if domain.types:
        by_parent: dict[str, list[str]] = {}
        for t in domain.types:
            if t.name == "object":
                continue
            by_parent.setdefault(t.parent or "object", []).append(t.name)
        body = " ".join(" ".join(names) + f" - {parent}" for parent, names in by_parent.items())
        lines.append(f"  (:types {body})")
    if domain.constants:
        lines.append(f"  (:constants {_typed((c.name, c.type) for c in domain.constants)})")
    preds = []
    for predicate in domain.predicates:
        args = _typed((f"?x{i}", t) for i, t in enumerate(predicate.types, start=1))
        preds.append(f"({predicate.name}{' ' + args if args else ''})")
    lines.append("  (:predicates " + "\n               ".join(preds) + ")")
    for action in domain.actions:
        lines.append("")
        roles = " ".join(f"{b.role}={b.parameter}" for b in action.roles)
        lines.append(f"  ; motion: {action.motion.value}" + (f"; roles: {roles}" if roles else ""))
        lines.append(f"  (:action {action.name}")
        params = _typed((p.name, p.type) for p in action.parameters)
        lines.append(f"    :parameters ({params})")
        pre = [_atom(a) for a in action.preconditions] + [f"(not {_atom(a)})" for a in action.negative_preconditions]
        # An empty precondition is written as (and): some parsers (pddl 0.5.1) need the key.
        lines.append(f"    :precondition {_conjunction(pre)}")
        effects = [_atom(a) for a in action.add] + [f"(not {_atom(a)})" for a in action.delete]
        lines.append(f"    :effect {_conjunction(effects) if effects else '(and)'})")
    lines.append(")")
    return "\n".join(lines) + "\n"


def problem_text(problem: Problem, domain: Domain | None = None) -> str:
    """The PDDL problem file; several goal alternatives become ``(or (and ...) ...)``."""
    lines = [f"(define (problem {problem.name})", f"  (:domain {problem.domain})"]
    if domain is not None:
        lines.append(f"  (:requirements {' '.join(requirements(domain, problem))})")
    elif len(problem.goal) > 1:
        lines.append("  (:requirements :strips :typing :disjunctive-preconditions)")
    # Objects the domain declares as constants are not declared again.
    constants = {c.name for c in domain.constants} if domain is not None else set()
    objects = [(o.name, o.type) for o in problem.objects if o.name not in constants]
    if objects:
        lines.append(f"  (:objects {_typed(objects)})")
    lines.append("  (:init")
    lines += [f"    {_atom(fact)}" for fact in problem.init]
    lines.append("  )")
    alternatives = [[_atom(a) for a in alternative] for alternative in problem.goal]
    if len(alternatives) == 1:
        goal = _conjunction(alternatives[0]) if alternatives[0] else "(and)"
    else:
        goal = (
            "(or"
            + "".join(f"\n          (and {' '.join(a)})" if a else "\n          (and)" for a in alternatives)
            + ")"
        )
    lines.append(f"  (:goal {goal})")
    lines.append(")")
    return "\n".join(lines) + "\n"


def write_pddl(domain: Domain, problem: Problem, directory: Path, *, force: bool = False) -> tuple[Path, Path]:
    """Write ``directory/domain.pddl`` and ``directory/problem.pddl`` (the directory is created).

    :param force: overwrite existing files.
    :raises PhysplanError: when a file exists and ``force`` is false (nothing is written), or the
        directory cannot be created.
    """
    directory = Path(directory)
    targets = (directory / "domain.pddl", directory / "problem.pddl")
    if directory.exists() and not directory.is_dir():
        raise PhysplanError(f"{directory}: exists and is not a directory")
    existing = [str(t) for t in targets if t.exists()]
    if existing and not force:
        raise PhysplanError(f"{', '.join(existing)}: already exists; use --force to overwrite")
    texts = (domain_text(domain, problem), problem_text(problem, domain))
    try:
        directory.mkdir(parents=True, exist_ok=True)
        for target, text in zip(targets, texts, strict=True):
            target.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise PhysplanError(f"{directory}: cannot write PDDL files: {exc.strerror}") from exc
    return targets
