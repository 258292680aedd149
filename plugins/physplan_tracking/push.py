"""A ``push`` under the tracker: which face to push, the free travel to it, the push and the release.

**Which face.** Each face of the object's footprint, pushed along its inward
normal d, is a candidate. Its *push distance* is the shortest travel along d
after which the footprint, grown by the push margin, overlaps no critical
region (:meth:`~physplan_tracking.goals.PushGoal.clearing_distance`). A
candidate is *valid* when the object's footprint swept over that distance
stays inside the workspace and clear of every fixed obstacle and every other
movable object, and the robot's centre line behind it (the robot's disc swept
from the contact point over the same distance) is clear of them too; and
*reachable* when the visibility graph (fixed obstacles and every movable
object, the pushed one included, inflated by radius + margin) has a route
from the robot to the *pre-contact point*, the inflation margin behind the
contact point. The tracker pushes along the valid, reachable candidate with
the shortest push distance; distances within :data:`TIE` count as equal and
then the shorter approach wins, then the face's order.

**The contact point** is the robot's centre touching the face, on the line
through the object's centre along d. The approach route ends with the
straight step from the pre-contact point to it, so the robot arrives head-on
and (nearly) stopped: within :data:`ARRIVAL_GAP` of the contact point or
touching the face, slower than :data:`ARRIVAL_SPEED`. That travel touches
nothing, so it costs nothing in c_p.

**The push** then holds the push speed with μ·m·g feed-forward and brings the
object to rest just past the point where its footprint grown by the push
margin is clear, at the end of a control period
(:func:`~physplan_tracking.controller.push`); a robot still moving after that
is stopped (:func:`~physplan_tracking.controller.release`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from physplan.models import World

from physplan_tracking.carrier import Carrier
from physplan_tracking.controller import (
    Driver,
    Dynamics,
    Polyline,
    Settings,
    State,
    TrackingFailure,
    follow,
    push,
    release,
)
from physplan_tracking.goals import PushGoal
from physplan_tracking.move import obstacle_graph
from physplan_tracking.shapes import ConvexPolygon, Point, footprint, overlap

__all__ = ["TIE", "PushPlan", "plan_push", "track_push"]

TIE = 0.01
"""Push distances closer than this [m] are equal: the shorter approach decides."""
ARRIVAL_GAP = 0.01
"""The approach has arrived within this distance [m] of the contact point (or half of it from the face)."""
ARRIVAL_SPEED = 0.1
"""... and slower than this [m/s] (a robot that has just touched the face may rebound slightly)."""


@dataclass(frozen=True)
class PushPlan:
    """How the tracker pushes: along ``direction`` (unit) for ``distance`` [m] from ``contact`` (the
    robot's centre [m]), reached along ``approach`` (robot's centre waypoints [m]) planned with the
    inflation ``margin`` [m]."""

    direction: Point
    distance: float
    contact: Point
    approach: tuple[Point, ...]
    margin: float


@dataclass(frozen=True)
class _Candidate:
    direction: Point
    distance: float
    contact: Point


def _candidates(world: World, state: Sequence[float], obj: str, goal: PushGoal, push_margin: float) -> list[_Candidate]:
    """Every valid push along a face normal (the order of the footprint's edges), with its distance."""
    o = world.object_offset(obj)
    bx, by, yaw = state[o], state[o + 1], state[o + 2]
    body = goal.footprint(bx, by, yaw)
    grown = body.inflated(push_margin)
    radius = world.robot.shape.radius
    hard = [footprint(f.shape, f.pose.x, f.pose.y, f.pose.yaw) for f in world.fixed]
    for other in world.movable:
        if other.name != obj:
            k = world.object_offset(other.name)
            hard.append(footprint(other.shape, state[k], state[k + 1], state[k + 2]))
    robot_hard = [polygon.inflated(radius) for polygon in hard]
    b = world.bounds
    out: list[_Candidate] = []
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
        end = (contact[0] + distance * d[0], contact[1] + distance * d[1])
        if not (b.contains(*contact, margin=radius) and b.contains(*end, margin=radius)):
            continue
        if any(polygon.crossed_by(contact, end) or polygon.strictly_contains(contact) for polygon in robot_hard):
            continue
        out.append(_Candidate(d, distance, contact))
    return out


def plan_push(
    world: World,
    state: Sequence[float],
    obj: str,
    goal: PushGoal,
    *,
    margins: Sequence[float],
    push_margin: float,
) -> PushPlan | None:
    """The push the tracker makes (see the module docs), or None when no face is valid and reachable.

    Tried at each inflation margin of ``margins`` [m] in turn (:func:`~physplan_tracking.move.margins`);
    the first with a reachable candidate wins.
    """
    candidates = _candidates(world, state, obj, goal, push_margin)
    if not candidates:
        return None
    start = (float(state[0]), float(state[1]))
    everything = [body.name for body in world.movable]
    for m in margins:
        graph = obstacle_graph(world, state, everything, m)
        # The pre-contact point: the margin further out along the face normal, on the inflated boundary.
        pre = [(c.contact[0] - m * c.direction[0], c.contact[1] - m * c.direction[1]) for c in candidates]
        routes = graph.routes(start, pre)
        reachable = [(c, r) for c, r in zip(candidates, routes, strict=True) if r is not None]
        if not reachable:
            continue
        shortest = min(c.distance for c, _ in reachable)
        ties = [(c, r) for c, r in reachable if c.distance <= shortest + TIE]
        best, route = min(ties, key=lambda pair: pair[1].length)  # min keeps the first of equals
        return PushPlan(
            direction=best.direction,
            distance=best.distance,
            contact=best.contact,
            approach=(*route.points, best.contact),
            margin=m,
        )
    return None


def track_push(
    driver: Driver,
    world: World,
    *,
    obj: str,
    goal: PushGoal,
    plan: PushPlan,
    settings: Settings,
    sliding_force: float,
) -> None:
    """Travel to the contact point, push until the object is clear by the push margin, stop.

    :param sliding_force: μ·m·g of the object [N] (``World.sliding_force``).
    :raises TrackingFailure: when any phase fails.
    """
    robot = world.robot
    radius = robot.shape.radius
    dynamics = Dynamics(robot.mass, robot.drag)
    index = world.movable_index(obj)
    offset = world.object_offset(index)
    shape = world.movable[index].shape

    def body(x: float, y: float, yaw: float) -> ConvexPolygon:
        return footprint(shape, x, y, yaw)

    def arrived(state: State) -> bool:
        if math.hypot(state[2], state[3]) > ARRIVAL_SPEED:
            return False
        p = (state[0], state[1])
        if math.hypot(p[0] - plan.contact[0], p[1] - plan.contact[1]) <= ARRIVAL_GAP:
            return True
        return body(state[offset], state[offset + 1], state[offset + 2]).distance(p) <= radius + ARRIVAL_GAP / 2

    grown = settings.push_margin

    def remaining(state: State) -> float:
        placed = goal.footprint(state[offset], state[offset + 1], state[offset + 2], grown)
        return goal.clearing_distance(placed, plan.direction)

    follow(
        driver,
        Polyline(plan.approach),
        settings=settings,
        robot=dynamics,
        max_force=robot.max_force,
        done=arrived,
        what=f"the contact point of {obj}",
        clearance=Carrier(radius).clearance(world, plan.margin / 2),
    )
    push(
        driver,
        settings,
        direction=plan.direction,
        offset=offset,
        body=body,
        robot=dynamics,
        object_mass=world.movable[index].mass,
        sliding_force=sliding_force,
        radius=radius,
        max_force=robot.max_force,
        distance=plan.distance,
        remaining=remaining,
    )
    release(driver, dynamics, robot.max_force)
    if not goal.clear(*driver.state[offset : offset + 3]):
        raise TrackingFailure(f"{obj} was back in a critical region after the robot stopped")
