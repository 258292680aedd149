"""The paper's lightweight reasoning: possible initial conditions and goal alternatives.

From the world (Akbari et al., Section III-C):

- ``(has-access robot p)`` for every path ``p`` leaving an initial region;
- ``(in o c)`` for every movable object ``o`` whose footprint overlaps a critical region ``c``;
- static facts from the graph: ``(manip-region o m)`` from region owners,
  ``(opens c p)`` when path ``p`` goes through critical region ``c`` or ends in it,
  ``(starts-at p m)`` and ``(leads-to p g)`` from path ends,
  ``(placement s)`` for every placement region ``s`` (where a held object may be set down);
- ``(hand-empty robot)`` for a robot with a gripper: it holds nothing at the start;
- goal alternatives ``(at robot g p)`` for every path ``p`` into a goal region ``g``.

A fact is produced only when the domain declares its predicate, so a domain
without the static guards still loads.
"""

from __future__ import annotations

from physplan.models import Atom, RegionKind, World

from physplan_owl.geometry import outline, penetration

__all__ = ["IN_TOLERANCE", "goal_alternatives", "initial_facts", "objects_in_region"]

IN_TOLERANCE = 1e-6
"""An object is In a region when the footprints overlap by more than this [m] (touching is not In)."""


def objects_in_region(world: World, region_name: str) -> list[str]:
    """The movable objects overlapping region ``region_name``, in state-vector order."""
    region = world.region(region_name)
    area = outline(region.shape, region.pose)
    return [body.name for body in world.movable if penetration(outline(body.shape, body.pose), area) > IN_TOLERANCE]


def initial_facts(world: World, declared: set[str]) -> list[Atom]:
    """The initial state: has-access, in, then the static facts, each group sorted."""
    robot = world.robot.name
    initial = {r.name for r in world.regions if r.has(RegionKind.INITIAL)}
    critical = [r for r in world.regions if r.has(RegionKind.CRITICAL)]
    paths = sorted(world.paths, key=lambda p: p.name)
    order = {body.name: i for i, body in enumerate(world.movable)}
    facts: list[Atom] = []
    facts += [Atom(predicate="has-access", args=(robot, p.name)) for p in paths if p.source in initial]
    inside = [(obj, r.name) for r in critical for obj in objects_in_region(world, r.name)]
    inside.sort(key=lambda pair: (order[pair[0]], pair[1]))
    facts += [Atom(predicate="in", args=pair) for pair in inside]
    owned = sorted(
        ((r.owner, r.name) for r in world.regions if r.owner is not None), key=lambda pair: (order[pair[0]], pair[1])
    )
    facts += [Atom(predicate="manip-region", args=pair) for pair in owned]
    critical_names = {r.name for r in critical}
    for path in paths:
        opened = [c for c in (*path.via, path.target) if c in critical_names]
        facts += [Atom(predicate="opens", args=(c, path.name)) for c in dict.fromkeys(opened)]
    facts += [Atom(predicate="starts-at", args=(p.name, p.source)) for p in paths]
    facts += [Atom(predicate="leads-to", args=(p.name, p.target)) for p in paths]
    placements = sorted(r.name for r in world.regions if r.has(RegionKind.PLACEMENT))
    facts += [Atom(predicate="placement", args=(name,)) for name in placements]
    if world.robot.gripper is not None:
        facts.append(Atom(predicate="hand-empty", args=(robot,)))
    return [fact for fact in facts if fact.predicate in declared]


def goal_alternatives(world: World) -> list[tuple[Atom, ...]]:
    """One alternative ``((at robot g p),)`` per path ``p`` into a goal region ``g``, sorted by path."""
    goals = {r.name for r in world.regions if r.has(RegionKind.GOAL)}
    return [
        (Atom(predicate="at", args=(world.robot.name, p.target, p.name)),)
        for p in sorted(world.paths, key=lambda p: p.name)
        if p.target in goals
    ]
