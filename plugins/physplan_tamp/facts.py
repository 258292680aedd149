"""The start state from the scene: what rests on what, as PDDL facts, checked against the problem's ``:init``.

The benchmark's PDDL start states are not always those of its XML scenes
(Blocksworld C declares ``(clear d)`` for a block that does not exist and
lacks ``(clear b)``; every Blocksworld puts the blocks on other surfaces than
the scene does). The scene is taken as the truth: each body's support is the
body whose ``<attachments>`` list it, else the best geometric support
(:func:`~physplan_tamp.contact.rests_on`; nearest placement height first, a
point region before an area), and the facts follow from that relation.

Predicates derived from the scene, by name (other predicates are kept as the
problem gives them and listed as unchecked):

* binary ``on`` and ``on-*``/``on_*`` (``on-surface``, ``on-tray``...): ``(p X Y)`` iff X rests
  on Y and both fit the predicate's argument types;
* unary ``on-K``/``onK`` (``on-table``, ``ontable``): X rests on a body named with the word K;
* ``clear``: nothing rests on X;
* ``smaller`` (Hanoi, ``(smaller X Y)``: Y may go on X): Y is moveable, X has a
  placement region, and X is fixed (a peg) or wider than Y;
* ``arm-empty``, ``handempty``, ``hand-empty``: true (the scene's robot holds nothing);
  ``holding``: false for every object.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

import numpy.typing as npt
from physplan.models import Atom, Domain, FrozenModel, Problem
from pydantic import Field

from physplan_tamp.contact import BodyGeometry, Contact, ContactTolerances, may_carry, rests_on, world_box
from physplan_tamp.mapping import ObjectMapping, map_objects, name_tokens
from physplan_tamp.scene import TampScene
from physplan_tamp.task import DroppedFact

__all__ = ["StartState", "Support", "derive_start_state", "support_relation", "support_word"]

_EMPTY_HAND = frozenset({"arm-empty", "armempty", "handempty", "hand-empty", "arm-free", "emptyhand"})


class Support(FrozenModel):
    """What carries one body at the start, and why."""

    body: str = Field(description="the body carried")
    support: str | None = Field(description="the body it rests on; None: nothing (fixed bodies, the floor)")
    by: str = Field(description="'attachments' (the XML says so) or 'geometry' (found from the poses)")
    contact: Contact | None = Field(description="the geometric test between them, when there is a support")


class StartState(FrozenModel):
    """The start state derived from the scene and how it differs from the problem's ``:init``."""

    supports: tuple[Support, ...] = Field(description="one entry per body, in scene order")
    derived: tuple[Atom, ...] = Field(description="facts of the derived predicates that hold in the scene")
    init: tuple[Atom, ...] = Field(description="the corrected initial state: derived facts plus unchecked ones")
    corrections: tuple[str, ...] = Field((), description="one sentence per fact removed or added")
    unchecked: tuple[Atom, ...] = Field((), description="initial facts of predicates the scene cannot decide, kept")
    warnings: tuple[str, ...] = Field((), description="scene findings: attachments the geometry denies, overlaps")

    def support_of(self, body: str) -> str | None:
        """The body ``body`` rests on at the start, or None."""
        return next((s.support for s in self.supports if s.body == body), None)


def _rank(contact: Contact) -> tuple[float, int, str]:
    return (abs(contact.height_gap or 0.0), 0 if contact.point_region else 1, contact.support)


def support_relation(
    scene: TampScene,
    geometries: Mapping[str, BodyGeometry],
    poses: Mapping[str, npt.ArrayLike] | None = None,
    tolerances: ContactTolerances | None = None,
) -> tuple[tuple[Support, ...], tuple[str, ...]]:
    """Each body's support, and sentences for what looks wrong in the scene.

    The support is the body whose ``<attachments>`` list it (checked against the
    geometry: a denial is a warning), else the geometric support that fits best.
    Warnings also name moveable bodies that rest on nothing and pairs of
    moveable bodies that occupy the same space.

    :param poses: body → 4×4 pose; default: the scene's start poses.
    """
    limits = tolerances or ContactTolerances()
    where = {o.name: (poses[o.name] if poses is not None and o.name in poses else o.pose) for o in scene.objects}
    warnings: list[str] = []
    supports: list[Support] = []
    for body in scene.objects:
        contacts = {
            other.name: rests_on(
                geometries[body.name], where[body.name], geometries[other.name], where[other.name], tolerances=limits
            )
            for other in scene.objects
            if other.name != body.name
        }
        listed = scene.supporter_of(body.name)
        if listed:
            if len(listed) > 1:
                warnings.append(
                    f"{scene.file_name}: {body.name} is in the <attachments> of {', '.join(listed)}; taking {listed[0]}"
                )
            chosen = listed[0]
            contact = contacts[chosen]
            if not contact.holds:
                warnings.append(
                    f'{scene.file_name}: <obj name="{chosen}"> <attachments> lists {body.name}, '
                    f"but the geometry disagrees: {contact.reason}"
                )
            supports.append(Support(body=body.name, support=chosen, by="attachments", contact=contact))
            continue
        holding = sorted((c for c in contacts.values() if c.holds), key=_rank)
        if holding:
            best = holding[0]
            supports.append(Support(body=body.name, support=best.support, by="geometry", contact=best))
        else:
            supports.append(Support(body=body.name, support=None, by="geometry", contact=None))
            if body.moveable:
                warnings.append(f"{scene.file_name}: moveable body {body.name} rests on nothing at the start")
    warnings += _overlaps(scene, geometries, where, supports)
    return tuple(supports), tuple(warnings)


def _overlaps(
    scene: TampScene,
    geometries: Mapping[str, BodyGeometry],
    where: Mapping[str, npt.ArrayLike],
    supports: Sequence[Support],
) -> list[str]:
    """Pairs of moveable bodies whose bounding boxes share more than half of the smaller one (neither on the other)."""
    carried = {(s.body, s.support) for s in supports}
    moveable = [o.name for o in scene.objects if o.moveable]
    found: list[str] = []
    boxes: dict[str, tuple[float, float, float, float, float, float]] = {}
    for name in moveable:
        boxes[name] = world_box(geometries[name], where[name])
    for i, first in enumerate(moveable):
        for second in moveable[i + 1 :]:
            if (first, second) in carried or (second, first) in carried:
                continue
            a, b = boxes[first], boxes[second]
            shared = 1.0
            smaller = 1.0
            for axis in range(3):
                low, high = max(a[axis], b[axis]), min(a[axis + 3], b[axis + 3])
                shared *= max(0.0, high - low)
                smaller *= min(a[axis + 3] - a[axis], b[axis + 3] - b[axis])
            if smaller > 0 and shared > 0.5 * smaller:
                found.append(
                    f"{scene.file_name}: {first} and {second} occupy the same space at the start "
                    f"({shared / smaller:.0%} of the smaller one's box)"
                )
    return found


def _fits(domain: Domain, kinds: Mapping[str, str], args: Sequence[str], types: Sequence[str]) -> bool:
    supertypes = domain.supertypes(kinds.values())
    return all(
        t in supertypes.get(kinds.get(a, "object"), frozenset({"object"})) for a, t in zip(args, types, strict=True)
    )


def support_word(name: str) -> str | None:
    """Whether predicate ``name`` tells what rests on what: ``""`` for ``on``, K for ``on-K``/``on_K``/``onK``.

    None for any other predicate.

    A binary one relates the body and its support; a unary ``on-K`` says the
    body rests on a body named with the word K (``on-table``).
    """
    if name == "on":
        return ""
    for prefix in ("on-", "on_"):
        if name.startswith(prefix) and len(name) > len(prefix):
            return name[len(prefix) :]
    if name.startswith("on") and name[2:] in ("table", "tray", "surface", "floor", "ground"):
        return name[2:]
    return None


def derive_start_state(
    scene: TampScene,
    geometries: Mapping[str, BodyGeometry],
    mapping: ObjectMapping,
    domain: Domain,
    problem: Problem,
    *,
    dropped: Iterable[DroppedFact] = (),
    tolerances: ContactTolerances | None = None,
) -> StartState:
    """Derive the start facts from the scene and compare them with ``problem.init``.

    :param dropped: initial facts the PDDL reader was not given because they name
        undeclared objects (:attr:`~physplan_tamp.task.TaskFiles.dropped`); each becomes a correction.
    :returns: the start state; ``init`` keeps the problem's order for the facts it
        keeps, then the added ones; goal alternatives are not touched.
    """
    supports, scene_warnings = support_relation(scene, geometries, tolerances=tolerances)
    warnings = list(scene_warnings)
    carrier = {s.body: s.support for s in supports}
    reasons = {s.body: s.contact.reason if s.contact else "" for s in supports}
    to_pddl = {e.body: e.pddl for e in mapping.mapped}
    to_body = mapping.bodies()
    kinds = {o.name: o.type for o in (*problem.objects, *domain.constants)}
    names = [o.name for o in (*problem.objects, *domain.constants)]
    derived: list[Atom] = []
    why: dict[Atom, str] = {}
    decided: set[str] = set()
    for predicate in domain.predicates:
        rule = support_word(predicate.name)
        if rule is not None and predicate.arity == 2:
            decided.add(predicate.name)
            for body, under in carrier.items():
                if under is None or body not in to_pddl or under not in to_pddl:
                    continue
                args = (to_pddl[body], to_pddl[under])
                if _fits(domain, kinds, args, predicate.types):
                    atom = Atom(predicate=predicate.name, args=args)
                    derived.append(atom)
                    why[atom] = reasons[body]
        elif rule and predicate.arity == 1:
            decided.add(predicate.name)
            for body, under in carrier.items():
                if under is None or body not in to_pddl or rule not in name_tokens(under)[0]:
                    continue
                if _fits(domain, kinds, (to_pddl[body],), predicate.types):
                    atom = Atom(predicate=predicate.name, args=(to_pddl[body],))
                    derived.append(atom)
                    why[atom] = reasons[body]
        elif predicate.name == "clear" and predicate.arity == 1:
            decided.add(predicate.name)
            loaded = {under for under in carrier.values() if under is not None}
            for name in names:
                if name in to_body and to_body[name] not in loaded and _fits(domain, kinds, (name,), predicate.types):
                    atom = Atom(predicate="clear", args=(name,))
                    derived.append(atom)
                    why[atom] = f"nothing rests on {to_body[name]}"
        elif predicate.name == "smaller" and predicate.arity == 2:
            decided.add(predicate.name)
            for x in names:
                for y in names:
                    if x == y or x not in to_body or y not in to_body:
                        continue
                    gx, gy = geometries[to_body[x]], geometries[to_body[y]]
                    if may_carry(gx, gy) and _fits(domain, kinds, (x, y), predicate.types):
                        atom = Atom(predicate="smaller", args=(x, y))
                        derived.append(atom)
                        kind = "a fixed support" if not gx.moveable else f"{gx.footprint_size * 1000:.0f} mm wide"
                        why[atom] = f"{gy.name} ({gy.footprint_size * 1000:.0f} mm wide) may go on {gx.name} ({kind})"
        elif predicate.name in _EMPTY_HAND and predicate.arity == 0:
            decided.add(predicate.name)
            atom = Atom(predicate=predicate.name)
            derived.append(atom)
            why[atom] = "the robot holds nothing at the start"
        elif predicate.name == "holding" and predicate.arity == 1:
            decided.add(predicate.name)
    given = list(dict.fromkeys(problem.init))
    derived_set = set(derived)
    file = scene.file_name
    corrections: list[str] = []
    for left_out in dropped:
        # Would the name map to a body if the problem declared it? (a forgotten object, or a block that is not there)
        trial = map_objects([*names, *left_out.unknown], scene).bodies()
        known = [trial[u] for u in left_out.unknown if u in trial]
        there = f"body {', '.join(known)} exists but" if known else f"no body of {file} matches it and"
        corrections.append(
            f"{left_out.file} line {left_out.line}: {left_out.atom} names "
            f"{', '.join(repr(u) for u in left_out.unknown)}: {there} the problem declares no such object; removed"
        )
    unchecked: list[Atom] = []
    init: list[Atom] = []
    for fact in given:
        unmapped = [a for a in fact.args if a not in to_body]
        if fact.predicate not in decided or unmapped:
            unchecked.append(fact)
            init.append(fact)
            if fact.predicate in decided:
                warnings.append(f"{fact} names {', '.join(unmapped)}, which has no body in {file}: kept unchecked")
            continue
        if fact in derived_set:
            init.append(fact)
            continue
        corrections.append(f"{fact} does not hold in {file} ({_denial(fact, carrier, to_body)}); removed")
    for fact in derived:
        if fact not in given:
            init.append(fact)
            corrections.append(f"{fact} holds in {file} ({why[fact]}) but the problem lacks it; added")
    return StartState(
        supports=supports,
        derived=tuple(derived),
        init=tuple(dict.fromkeys(init)),
        corrections=tuple(corrections),
        unchecked=tuple(unchecked),
        warnings=tuple(warnings),
    )


def _denial(fact: Atom, carrier: Mapping[str, str | None], to_body: Mapping[str, str]) -> str:
    """Why a fact of a derived predicate is false in the scene, in a few words."""
    if fact.predicate == "clear":
        body = to_body[fact.args[0]]
        on_top = sorted(b for b, under in carrier.items() if under == body)
        return f"{', '.join(on_top)} {'rests' if len(on_top) == 1 else 'rest'} on {body}"
    if fact.predicate in _EMPTY_HAND:
        return "the robot holds nothing"
    if fact.predicate == "holding":
        return "the robot holds nothing at the start"
    if fact.predicate == "smaller":
        return f"{to_body[fact.args[1]]} may not be placed on {to_body[fact.args[0]]}"
    body = to_body[fact.args[0]]
    under = carrier.get(body)
    if len(fact.args) == 2:
        target = to_body[fact.args[1]]
        return f"{body} rests on {under}, not on {target}" if under else f"{body} rests on nothing"
    return f"{body} rests on {under}" if under else f"{body} rests on nothing"
