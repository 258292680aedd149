"""What a tracked move or push costs at least, before it is played (:class:`~physplan.plugin.protocols.CostFloors`).

The tracker's costs are defined at a nominal speed v and a control period T
(docs/plugins/tracking.md), and that is what gives them a floor: a move cannot
be made cheaper by crawling, nor a push by pushing slowly.

**Move** (``drive_effort`` = Σ|f_i|·T·ρ_i). Between contacts the robot obeys
m·dv/dt = f − c·v, so over one period f_i·T = m·Δv_i + c·Δx_i exactly and

    |f_i|·T·ρ_i ≥ (f_i·T)·Δx_i = c·|Δx_i|² + m·Δv_i·Δx_i .

Summed over a move from rest to rest the m·Δv·Δx terms add up to a
non-negative number less a negligible start term, so drive_effort ≥ c·Σ|Δx_i|²;
cruising at the nominal speed, |Δx_i| = v·T, that is c·v·T per metre. The
tracker slows down only before corners and in its last periods, where it
brakes actively (|f|·ρ is then well above f·Δx), so its cost per metre stays
at or above c·v·T: measured over every move of the scaling benchmark the
ratio drive_effort / (c·v·T·D), D the straight-line distance from the start
to the target region, was never below :data:`MOVE_MEASURED`. The floor is
``MOVE_FACTOR·c·v·T·D`` (docs/performance.md, "The floors").

**Push** (``contact_power`` = Σ_k F_k·d_k/T, F_k the mean contact force). The
object starts and ends at rest and slides against Coulomb friction μ·m·g, so
the robot's contact work Σ F_k·d_k is at least μ·m·g times the distance it
slides; the tracker pushes it along a face normal by at least the shortest
clearing distance of any face whose sweep is free of fixed obstacles (and of
the objects still where they were). The floor is
``PUSH_FACTOR·μ·m·g·d_min/T``; ``PUSH_FACTOR`` absorbs that F_k is a mean
over the period (measured ratio to the true μ·m·g·d: 0.986–0.998).

**Knowing the tracker's choice.** From an exact start with the robot at
rest, the face the tracker pushes and how far is known before any physics
(its :func:`~physplan_tracking.push.plan_push` is geometry alone): the floor
then uses that distance. When no face can be reached the tracker will hand
the push to KPIECE1 with its whole budget: the floor is then that of a push
whose controls last up to ``max_control_steps`` steps, and the floor says the
action is *costly* (the search plays it last).

**End states.** After a move the robot's centre is in the target region.
After a push it is behind the object where that face's push ends (within
:data:`END_SLACK`), for one of the candidate faces; the object itself is then
somewhere else (its pose unknown to the next floors).

An action the tracker cannot track falls back to KPIECE1, whose costs follow
other rules: its floors may then not hold, and the search reports it (the
core checks every played action against its floor).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from physplan.models import Disc, Floor, MotionRequest, StartEstimate, World, shape_at

from physplan_tracking.controller import STOP_SPEED
from physplan_tracking.goals import PushGoal
from physplan_tracking.move import margins
from physplan_tracking.push import plan_push
from physplan_tracking.shapes import ConvexPolygon, footprint, overlap

__all__ = ["END_SLACK", "MOVE_FACTOR", "MOVE_MEASURED", "PUSH_FACTOR", "move_floor", "push_floor"]

MOVE_FACTOR = 0.9
"""Share of c·v·T·D a tracked move's drive_effort is floored at [-]."""
MOVE_MEASURED = 1.0
"""The lowest drive_effort / (c·v·T·D) measured over the scaling benchmark's moves (docs/performance.md)."""
PUSH_FACTOR = 0.95
"""Share of μ·m·g·d_min/T a tracked push's contact_power is floored at [-]."""
END_SLACK = 0.3
"""How far from the end of its push the robot's centre may stop [m] (braking, a turned object)."""


def _region_outline(world: World, name: str) -> tuple[tuple[float, float], ...]:
    """A convex polygon containing region ``name`` (a disc by its circumscribed square)."""
    region = world.region(name)
    if isinstance(region.shape, Disc):
        r, x, y = region.shape.radius, region.pose.x, region.pose.y
        return ((x - r, y - r), (x + r, y - r), (x + r, y + r), (x - r, y + r))
    return tuple(shape_at(region.shape, region.pose))


def _square(x: float, y: float, half: float) -> tuple[tuple[float, float], ...]:
    return ((x - half, y - half), (x + half, y - half), (x + half, y + half), (x - half, y + half))


def _unknown(start: StartEstimate, also: str | None = None) -> StartEstimate:
    """Nothing known of the robot; ``also`` moved too."""
    moved = None if start.moved is None else start.moved | ({also} if also else set())
    return StartEstimate(state=start.state, exact=False, robot=(), moved=moved)


def move_floor(request: MotionRequest, start: StartEstimate, *, speed: float, period: float) -> Floor:
    """The floor of a tracked move (see the module docs)."""
    world = request.world
    if request.held or not isinstance(world, World):
        # A carry (the robot and what it holds obey other dynamics, at a slower nominal speed) or a scene in
        # space (not the tracker's): no floor, and nothing known of the end.
        return Floor({}, StartEstimate(state=start.state, exact=False, robot=(), moved=None))
    target = request.role("target")
    if target is None:
        return Floor({}, _unknown(start))
    outline = _region_outline(world, target)
    distance = start.robot_distance(outline)
    effort = MOVE_FACTOR * world.robot.drag * speed * period * distance
    end = StartEstimate(state=start.state, exact=False, robot=(outline,), moved=start.moved)
    return Floor({"drive_effort": effort}, end)


def _free_pushes(
    world: World, start: StartEstimate, obj: str, goal: PushGoal, push_margin: float
) -> list[tuple[float, tuple[float, float]]]:
    """(distance [m], the robot's centre at the push's end [m]) for every face of ``obj`` whose push is free
    of fixed obstacles, of the workspace's edges and of the objects whose pose is known (the tracker's valid
    candidates, the robot's reach and the moved objects ignored, so a superset of them)."""
    state = start.state
    o = world.object_offset(obj)
    bx, by, yaw = state[o], state[o + 1], state[o + 2]
    body = goal.footprint(bx, by, yaw)
    grown = body.inflated(push_margin)
    radius = world.robot.shape.radius
    hard: list[ConvexPolygon] = [footprint(f.shape, f.pose.x, f.pose.y, f.pose.yaw) for f in world.fixed]
    for other in world.movable:
        if other.name != obj and start.knows_pose(other.name):
            k = world.object_offset(other.name)
            hard.append(footprint(other.shape, state[k], state[k + 1], state[k + 2]))
    b = world.bounds
    out: list[tuple[float, tuple[float, float]]] = []
    for nx, ny, _ in body.planes:
        d = (-nx, -ny)
        distance = goal.clearing_distance(grown, d)
        if not math.isfinite(distance):
            continue
        swept = body.swept(distance * d[0], distance * d[1])
        if any(not b.contains(x, y) for x, y in swept.vertices):
            continue
        if any(overlap(swept, polygon) for polygon in hard):
            continue
        behind = body.support((nx, ny)) - (bx * nx + by * ny)
        contact = (bx + nx * (behind + radius), by + ny * (behind + radius))
        out.append((distance, (contact[0] + distance * d[0], contact[1] + distance * d[1])))
    return out


def push_floor(
    request: MotionRequest,
    start: StartEstimate,
    *,
    period: float,
    push_margin: float,
    margin: float,
    critical: Sequence[str],
) -> Floor:
    """The floor of a tracked push (see the module docs).

    From an exact start with the robot at rest the tracker's choice is known
    before any physics (:func:`~physplan_tracking.push.plan_push` is geometry
    alone, and the tracker makes it from that very state): the floor then uses
    the face it will push and how far, and says ``costly`` when no face can be
    reached (the tracker will fall back to KPIECE1 with its whole budget).
    """
    world = request.world
    obj = request.role("object")
    if not isinstance(world, World):
        return Floor({}, StartEstimate(state=start.state, exact=False, robot=(), moved=None))
    if obj is None or not critical or not start.knows_pose(obj):
        return Floor({}, _unknown(start, obj))
    goal = PushGoal(world, obj, critical)
    o = world.object_offset(obj)
    if goal.clear(start.state[o], start.state[o + 1], start.state[o + 2]):
        return Floor({}, start)  # already done: nothing moves
    sliding = world.sliding_force(obj)
    if sliding > world.robot.max_force:
        return Floor({}, _unknown(start, obj))  # the kind refuses it: infeasible, whatever its floor
    moved = None if start.moved is None else start.moved | {obj}
    state = start.state
    if start.exact and math.hypot(state[2], state[3]) <= STOP_SPEED:
        plan = plan_push(world, state, obj, goal, margins=margins(margin), push_margin=push_margin)
        if plan is None:
            # No face the robot reaches: KPIECE1 takes over with the whole budget. Its controls last at most
            # max_control_steps steps, so its contact power is floored like a push at that period.
            pushes = _free_pushes(world, start, obj, goal, push_margin)
            longest = max(period, request.max_control_steps * request.step_size)
            shortest = min((distance for distance, _ in pushes), default=0.0)
            terms = {"contact_power": PUSH_FACTOR * sliding * shortest / longest} if shortest > 0 else {}
            return Floor(terms, _unknown(start, obj), costly=True)
        x = plan.contact[0] + plan.distance * plan.direction[0]
        y = plan.contact[1] + plan.distance * plan.direction[1]
        power = PUSH_FACTOR * sliding * plan.distance / period
        end = StartEstimate(state=state, exact=False, robot=(_square(x, y, END_SLACK),), moved=moved)
        return Floor({"contact_power": power}, end)
    pushes = _free_pushes(world, start, obj, goal, push_margin)
    if not pushes:
        return Floor({}, _unknown(start, obj))  # the tracker falls back to KPIECE1: no floor
    shortest = min(distance for distance, _ in pushes)
    power = PUSH_FACTOR * sliding * shortest / period
    ends = tuple(_square(x, y, END_SLACK) for _, (x, y) in pushes)
    return Floor({"contact_power": power}, StartEstimate(state=state, exact=False, robot=ends, moved=moved))
