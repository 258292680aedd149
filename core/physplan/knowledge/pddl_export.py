"""Writing a task level (:class:`~physplan.Domain` + :class:`~physplan.Problem`) as PDDL text.

The output is plain PDDL 1.2 with typing: other planners read it. Goal
alternatives become ``(or (and ...) (and ...))`` and the requirement
``:disjunctive-preconditions`` is declared, in the domain and in the problem
(some parsers read the problem's requirements only). Negative preconditions
become ``(not ...)`` with ``:negative-preconditions``. Motion kinds and roles
have no PDDL form; they are written as comments.

PDDL readers such as Unified Planning's keep types, objects, predicates and
actions in one namespace, so a name used twice (the object ``robot`` of type
``robot``) is refused. :func:`pddl_names` renames the later kinds
consistently in both files, in this order of precedence: objects (and
constants) keep their names, then actions, then predicates, then types; a
clash gets a suffix (``robot`` the type becomes ``robot-type``). Plans mention
only actions and objects, so a plan read back in PDDL names maps to physplan's
with :meth:`PddlNames.action_from_pddl` (and usually needs nothing at all).
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

from physplan.errors import PhysplanError
from physplan.files import output_file, refuse_link
from physplan.models import Atom, Domain, GroundAction, Problem

__all__ = ["PddlNames", "domain_text", "pddl_names", "problem_text", "requirements", "write_pddl"]

_RESERVED = frozenset({"object", "either", "and", "or", "not", "define", "domain", "problem", "forall", "exists"})
"""Words a PDDL reader may take for its own in a name position (``object`` is the root type)."""

_SUFFIX = {"action": "act", "predicate": "pred", "type": "type", "object": "obj"}


@dataclass(frozen=True)
class PddlNames:
    """physplan name → PDDL name, per kind (every name, also those that keep their spelling)."""

    objects: Mapping[str, str] = field(default_factory=dict)
    actions: Mapping[str, str] = field(default_factory=dict)
    predicates: Mapping[str, str] = field(default_factory=dict)
    types: Mapping[str, str] = field(default_factory=dict)

    def object(self, name: str) -> str:
        """The PDDL name of object (or constant) ``name``."""
        return self.objects.get(name, name)

    def action(self, name: str) -> str:
        """The PDDL name of action schema ``name``."""
        return self.actions.get(name, name)

    def predicate(self, name: str) -> str:
        """The PDDL name of predicate ``name``."""
        return self.predicates.get(name, name)

    def type(self, name: str) -> str:
        """The PDDL name of type ``name``."""
        return self.types.get(name, name)

    def object_from_pddl(self, name: str) -> str:
        """The physplan name of the PDDL object ``name`` (PDDL is case-insensitive)."""
        return _reverse(self.objects, name)

    def action_from_pddl(self, name: str) -> str:
        """The physplan name of the PDDL action ``name``."""
        return _reverse(self.actions, name)

    def ground_action_from_pddl(self, name: str, args: Iterable[str]) -> GroundAction:
        """A ground action of a plan written in PDDL names, in physplan's names."""
        return GroundAction(name=self.action_from_pddl(name), args=tuple(self.object_from_pddl(a) for a in args))


def _reverse(mapping: Mapping[str, str], name: str) -> str:
    key = name.lower()
    for original, renamed in mapping.items():
        if renamed.lower() == key:
            return original
    return name


def pddl_names(domain: Domain | None, problem: Problem | None = None) -> PddlNames:
    """The renaming that makes every name of ``domain`` and ``problem`` unique across kinds.

    Objects and constants keep their names (unless one is a PDDL keyword), then
    actions, predicates and types in that order keep theirs unless an earlier
    kind (or a keyword) took it, case-insensitively; a renamed one gets a
    suffix by kind (``-act``, ``-pred``, ``-type``, then ``-2``, ``-3`` ...).
    Pass the same domain and problem for both files so they agree.
    """
    objects = [o.name for o in (*(domain.constants if domain else ()), *(problem.objects if problem else ()))]
    actions = [a.name for a in domain.actions] if domain else []
    predicates = [p.name for p in domain.predicates] if domain else []
    types = [t.name for t in domain.types if t.name != "object"] if domain else []
    if problem is not None:
        types += [o.type for o in problem.objects if o.type != "object"]
    everything = {n.lower() for n in (*objects, *actions, *predicates, *types)}
    taken: set[str] = set()
    maps: dict[str, dict[str, str]] = {}
    for kind, names in (("object", objects), ("action", actions), ("predicate", predicates), ("type", types)):
        renamed: dict[str, str] = {}
        kept: set[str] = set()
        for name in dict.fromkeys(names):
            key = name.lower()
            if key in taken or key in _RESERVED:
                candidate = f"{name}-{_SUFFIX[kind]}"
                number = 2
                while candidate.lower() in everything or candidate.lower() in taken or candidate.lower() in kept:
                    candidate = f"{name}-{_SUFFIX[kind]}-{number}"
                    number += 1
                renamed[name] = candidate
                kept.add(candidate.lower())
            else:
                renamed[name] = name
                kept.add(key)
        taken |= kept
        maps[kind] = renamed
    return PddlNames(objects=maps["object"], actions=maps["action"], predicates=maps["predicate"], types=maps["type"])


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


def _atom(atom: Atom, names: PddlNames) -> str:
    args = (a if a.startswith("?") else names.object(a) for a in atom.args)
    return "(" + " ".join((names.predicate(atom.predicate), *args)) + ")"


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


def domain_text(domain: Domain, problem: Problem | None = None, *, names: PddlNames | None = None) -> str:
    """The PDDL domain file (``problem`` adds the requirements its goal needs and the names it takes).

    :param names: the renaming (default: :func:`pddl_names` of ``domain`` and ``problem``).
    """
    names = names or pddl_names(domain, problem)
    lines = [f"(define (domain {domain.name})"]
    lines.append(f"  (:requirements {' '.join(requirements(domain, problem))})")
    if domain.types:
        by_parent: dict[str, list[str]] = {}
        for t in domain.types:
            if t.name == "object":
                continue
            by_parent.setdefault(names.type(t.parent or "object"), []).append(names.type(t.name))
        body = " ".join(" ".join(names) + f" - {parent}" for parent, names in by_parent.items())
        lines.append(f"  (:types {body})")
    if domain.constants:
        constants = _typed((names.object(c.name), names.type(c.type)) for c in domain.constants)
        lines.append(f"  (:constants {constants})")
    preds = []
    for predicate in domain.predicates:
        args = _typed((f"?x{i}", names.type(t)) for i, t in enumerate(predicate.types, start=1))
        preds.append(f"({names.predicate(predicate.name)}{' ' + args if args else ''})")
    lines.append("  (:predicates " + "\n               ".join(preds) + ")")
    for action in domain.actions:
        lines.append("")
        roles = " ".join(f"{b.role}={b.parameter}" for b in action.roles)
        lines.append(f"  ; kind: {action.kind or 'none'}" + (f"; roles: {roles}" if roles else ""))
        lines.append(f"  (:action {names.action(action.name)}")
        params = _typed((p.name, names.type(p.type)) for p in action.parameters)
        lines.append(f"    :parameters ({params})")
        pre = [_atom(a, names) for a in action.preconditions]
        pre += [f"(not {_atom(a, names)})" for a in action.negative_preconditions]
        # An empty precondition is written as (and): some parsers (pddl 0.5.1) need the key.
        lines.append(f"    :precondition {_conjunction(pre)}")
        effects = [_atom(a, names) for a in action.add] + [f"(not {_atom(a, names)})" for a in action.delete]
        lines.append(f"    :effect {_conjunction(effects) if effects else '(and)'})")
    lines.append(")")
    return "\n".join(lines) + "\n"


def problem_text(problem: Problem, domain: Domain | None = None, *, names: PddlNames | None = None) -> str:
    """The PDDL problem file; several goal alternatives become ``(or (and ...) ...)``.

    :param names: the renaming (default: :func:`pddl_names` of ``domain`` and ``problem``).
    """
    names = names or pddl_names(domain, problem)
    lines = [f"(define (problem {problem.name})", f"  (:domain {problem.domain})"]
    if domain is not None:
        lines.append(f"  (:requirements {' '.join(requirements(domain, problem))})")
    elif len(problem.goal) > 1:
        lines.append("  (:requirements :strips :typing :disjunctive-preconditions)")
    # Objects the domain declares as constants are not declared again.
    constants = {c.name for c in domain.constants} if domain is not None else set()
    objects = [(names.object(o.name), names.type(o.type)) for o in problem.objects if o.name not in constants]
    if objects:
        lines.append(f"  (:objects {_typed(objects)})")
    lines.append("  (:init")
    lines += [f"    {_atom(fact, names)}" for fact in problem.init]
    lines.append("  )")
    alternatives = [[_atom(a, names) for a in alternative] for alternative in problem.goal]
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
    :raises PhysplanError: when a file exists and ``force`` is false (nothing is written), a file is a
        symbolic link, or the directory cannot be created or written.
    """
    directory = Path(directory)
    targets = (directory / "domain.pddl", directory / "problem.pddl")
    if directory.exists() and not directory.is_dir():
        raise PhysplanError(f"{directory}: exists and is not a directory")
    for target in targets:
        refuse_link(target, what="PDDL file")
    existing = [str(t) for t in targets if t.exists()]
    if existing and not force:
        raise PhysplanError(f"{', '.join(existing)}: already exists; use --force to overwrite")
    names = pddl_names(domain, problem)
    texts = (domain_text(domain, problem, names=names), problem_text(problem, domain, names=names))
    created = not directory.exists()
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise PhysplanError(f"{directory}: cannot create the folder: {exc.strerror}") from exc
    try:
        # Both files are written in full before either replaces anything: a failure leaves neither.
        with output_file(targets[0]) as domain_tmp, output_file(targets[1]) as problem_tmp:
            for temporary, text in ((domain_tmp, texts[0]), (problem_tmp, texts[1])):
                with open(temporary, "w", encoding="utf-8") as stream:
                    stream.write(text)
    except PhysplanError:
        if created:
            with contextlib.suppress(OSError):
                directory.rmdir()
        raise
    return targets
