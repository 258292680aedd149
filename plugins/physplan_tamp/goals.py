"""Whether goal atoms hold in end poses: a disc on its peg, a block on a block, a tray or the table.

Pure functions of the bodies' poses (4×4, world frame, metres), their
:class:`~physplan_tamp.contact.BodyGeometry` and the PDDL→body mapping. The
support predicates (``on``, ``on-surface``, ``on-table``...) and ``clear`` are
decided with :func:`~physplan_tamp.contact.rests_on`; ``smaller`` from the
bodies' sizes; predicates about the robot (``holding``, ``arm-empty``) cannot be
decided from poses and come back undecided (``holds`` None).

A goal is a tuple of alternatives (the Blocksworld's ``(or ...)``); it is met
when every atom of one alternative holds.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy.typing as npt
from physplan.models import Atom, FrozenModel
from pydantic import Field

from physplan_tamp.contact import BodyGeometry, ContactTolerances, Velocity, may_carry, rests_on
from physplan_tamp.facts import support_word
from physplan_tamp.mapping import ObjectMapping, name_tokens

__all__ = ["AtomCheck", "GoalCheck", "check_atom", "check_goal"]


class AtomCheck(FrozenModel):
    """The verdict on one ground atom."""

    atom: Atom = Field(description="the atom checked")
    holds: bool | None = Field(description="whether it holds; None: poses cannot decide it")
    reason: str = Field(description="one sentence: the measurement behind the verdict")


class GoalCheck(FrozenModel):
    """The verdict on a goal given as alternatives."""

    satisfied: bool = Field(description="whether every atom of some alternative holds")
    alternative: int | None = Field(description="index of the first alternative met, or None")
    alternatives: tuple[tuple[AtomCheck, ...], ...] = Field(description="each alternative's atom verdicts")


def check_atom(
    atom: Atom,
    poses: Mapping[str, npt.ArrayLike],
    geometries: Mapping[str, BodyGeometry],
    mapping: ObjectMapping,
    *,
    velocities: Mapping[str, Velocity] | None = None,
    tolerances: ContactTolerances | None = None,
) -> AtomCheck:
    """Decide one ground atom from body poses.

    :param poses: body name → 4×4 pose [m]; every body the atom needs (for
        ``clear``: every body) must be there; start with
        :func:`~physplan_tamp.contact.scene_poses` and update the moved ones.
    :param velocities: body name → velocity; a body listed must be at rest to rest on anything.
    :raises ValueError: for a missing or malformed pose.
    """
    bodies = mapping.bodies()
    unknown = [a for a in atom.args if a not in bodies]
    if unknown:
        return AtomCheck(atom=atom, holds=None, reason=f"{', '.join(unknown)} has no body in the scene")
    args = [bodies[a] for a in atom.args]
    speed = velocities or {}

    def pose(body: str) -> npt.ArrayLike:
        if body not in poses:
            raise ValueError(f"no pose for body {body!r}")
        return poses[body]

    word = support_word(atom.predicate)
    if word is not None and len(args) == 2:
        top, support = args
        contact = rests_on(
            geometries[top],
            pose(top),
            geometries[support],
            pose(support),
            tolerances=tolerances,
            velocity=speed.get(top),
        )
        return AtomCheck(atom=atom, holds=contact.holds, reason=contact.reason)
    if word and len(args) == 1:
        top = args[0]
        candidates = [g for name, g in geometries.items() if name != top and word in name_tokens(name)[0]]
        verdicts = [
            rests_on(geometries[top], pose(top), g, pose(g.name), tolerances=tolerances, velocity=speed.get(top))
            for g in candidates
        ]
        met = next((v for v in verdicts if v.holds), None)
        if met is not None:
            return AtomCheck(atom=atom, holds=True, reason=met.reason)
        named = ", ".join(g.name for g in candidates) or f"no body named with '{word}'"
        return AtomCheck(atom=atom, holds=False, reason=f"{top} rests on none of: {named}")
    if atom.predicate == "clear" and len(args) == 1:
        below = args[0]
        on_top = [
            name
            for name, g in geometries.items()
            if name != below
            and rests_on(
                g, pose(name), geometries[below], pose(below), tolerances=tolerances, velocity=speed.get(name)
            ).holds
        ]
        if on_top:
            return AtomCheck(atom=atom, holds=False, reason=f"{', '.join(on_top)} rests on {below}")
        return AtomCheck(atom=atom, holds=True, reason=f"nothing rests on {below}")
    if atom.predicate == "smaller" and len(args) == 2:
        wide, narrow = geometries[args[0]], geometries[args[1]]
        fits = may_carry(wide, narrow)
        verb = "may" if fits else "may not"
        return AtomCheck(atom=atom, holds=fits, reason=f"{narrow.name} {verb} go on {wide.name}")
    return AtomCheck(atom=atom, holds=None, reason=f"poses cannot decide ({atom.predicate} ...)")


def check_goal(
    goal: Sequence[Sequence[Atom]],
    poses: Mapping[str, npt.ArrayLike],
    geometries: Mapping[str, BodyGeometry],
    mapping: ObjectMapping,
    *,
    velocities: Mapping[str, Velocity] | None = None,
    tolerances: ContactTolerances | None = None,
) -> GoalCheck:
    """Decide a goal given as alternatives (:attr:`physplan.Problem.goal`) from body poses.

    An alternative is met when every atom holds (an undecided atom does not).

    :raises ValueError: for a missing or malformed pose.
    """
    checks = tuple(
        tuple(
            check_atom(a, poses, geometries, mapping, velocities=velocities, tolerances=tolerances) for a in alternative
        )
        for alternative in goal
    )
    met = next((i for i, c in enumerate(checks) if all(a.holds is True for a in c)), None)
    return GoalCheck(satisfied=met is not None, alternative=met, alternatives=checks)
