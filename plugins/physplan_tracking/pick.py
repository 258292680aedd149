"""A ``pick`` under the tracker: free travel to the object, stopped with the robot's rim at its footprint.

The object is frozen during a pick (an obstacle the robot may touch); the
kind takes it into the grip afterwards, where the robot stands. The tracker
only drives: the same controller as a move, at the same nominal speed and
period, so the pick's ``drive_effort`` is on the move's scale.

**Where to stop.** Each face of the object's footprint offers a *contact
point*: the point of the face nearest to the object's centre (a box's face
midpoint), moved out along the face's normal by the robot's radius plus half
the kind's reach, so the rim stops that gap from the face (the robot holds
the object across the line through its centre). The reach — how far the rim
may stay from the footprint — is the kind's; the tracker reads it off the
kind's goal distance at the start (that distance is the rim's gap less the
reach, :func:`reach_of`), and is done when that goal distance is zero with
the robot stopped. A contact point must lie in the workspace with the disc
clear of the fixed obstacles and the other objects.

**Which face.** The one the robot comes from: the visibility graph (fixed
obstacles and every movable object, the picked one included, inflated by the
radius plus the margin) routes the robot to each face's *pre-contact point*,
the margin out along the normal, and the shortest route wins (the face's
order breaks ties); it ends with the straight step onto the contact point,
which must touch nothing but the picked object's side.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from physplan.models import ControlProblem, World

from physplan_tracking.carrier import Carrier
from physplan_tracking.controller import STOP_SPEED, Driver, Dynamics, Polyline, Settings, State, follow
from physplan_tracking.shapes import Point, footprint

__all__ = ["PickPlan", "pick_done", "plan_pick", "reach_of", "track_pick"]


@dataclass(frozen=True)
class PickPlan:
    """Where the robot's centre stops (``contact`` [m]), the route there (``approach``, waypoints [m], ending
    at ``contact``) and the inflation ``margin`` [m] it was planned with."""

    contact: Point
    approach: tuple[Point, ...]
    margin: float


def rim_gap(world: World, state: Sequence[float], obj: str) -> float:
    """How far [m] the robot's rim is from the object's footprint in ``state`` (negative: overlapping)."""
    o = world.object_offset(obj)
    shape = world.movable[world.movable_index(obj)].shape
    body = footprint(shape, state[o], state[o + 1], state[o + 2])
    return body.distance((state[0], state[1])) - world.robot.shape.radius


def reach_of(problem: ControlProblem, world: World, state: Sequence[float], obj: str) -> float:
    """The pick's reach [m], read off the kind's goal distance at ``state``: the rim's gap less that distance
    (the gap itself when the goal distance is already zero: the reach is at least that)."""
    gap = rim_gap(world, state, obj)
    return max(0.0, gap - max(0.0, float(problem.distance(state))))


def plan_pick(
    world: World, state: Sequence[float], obj: str, *, reach: float, margins: Sequence[float]
) -> PickPlan | None:
    """The contact point the robot stops at and the shortest route there (see the module docs), or None.

    :param reach: how far [m] the rim may stay from the footprint; the robot stops half of it away.
    :param margins: the inflation margins [m] to try in turn; the first with a reachable face wins.
    """
    o = world.object_offset(obj)
    shape = world.movable[world.movable_index(obj)].shape
    cx, cy, yaw = state[o], state[o + 1], state[o + 2]
    body = footprint(shape, cx, cy, yaw)
    radius = world.robot.shape.radius
    gap = reach / 2
    hard = [footprint(f.shape, f.pose.x, f.pose.y, f.pose.yaw) for f in world.fixed]
    for other in world.movable:
        if other.name != obj:
            k = world.object_offset(other.name)
            hard.append(footprint(other.shape, state[k], state[k + 1], state[k + 2]))
    robot_hard = [polygon.inflated(radius) for polygon in hard]
    faces: list[tuple[Point, Point]] = []  # (outward normal, contact point)
    n = len(body.vertices)
    for i, (nx, ny, _) in enumerate(body.planes):
        (ax, ay), (bx, by) = body.vertices[i], body.vertices[(i + 1) % n]
        ex, ey = bx - ax, by - ay
        t = max(0.0, min(1.0, ((cx - ax) * ex + (cy - ay) * ey) / (ex * ex + ey * ey)))
        contact = (ax + t * ex + nx * (radius + gap), ay + t * ey + ny * (radius + gap))
        if not world.bounds.contains(*contact, margin=radius):
            continue
        if any(polygon.strictly_contains(contact) for polygon in robot_hard):
            continue
        faces.append(((nx, ny), contact))
    if not faces:
        return None
    start = (float(state[0]), float(state[1]))
    everything = [b.name for b in world.movable]
    for m in margins:
        graph = Carrier(radius).graph(world, state, everything, m)
        pre = [(c[0] + (m - gap) * nx, c[1] + (m - gap) * ny) for (nx, ny), c in faces]
        routes = graph.routes(start, pre)
        best: tuple[float, PickPlan] | None = None
        for ((_, _), contact), before, route in zip(faces, pre, routes, strict=True):
            if route is None or any(polygon.crossed_by(before, contact) for polygon in robot_hard):
                continue
            length = route.length + math.hypot(contact[0] - before[0], contact[1] - before[1])
            if best is None or length < best[0] - 1e-9:
                best = (length, PickPlan(contact=contact, approach=(*route.points, contact), margin=m))
        if best is not None:
            return best[1]
    return None


def pick_done(problem: ControlProblem) -> Callable[[State], bool]:
    """The done test of a pick: the kind's goal distance zero (the rim within reach) and the robot stopped."""

    def done(state: State) -> bool:
        return math.hypot(state[2], state[3]) <= STOP_SPEED and problem.distance(state) <= 0.0

    return done


def track_pick(
    driver: Driver, world: World, problem: ControlProblem, plan: PickPlan, settings: Settings, *, what: str
) -> None:
    """Follow the approach and stop at the contact point, the rim within reach of the object.

    :param what: the object, for failure messages.
    :raises TrackingFailure: when the robot does not get there (see :func:`~physplan_tracking.controller.follow`).
    """
    robot = world.robot
    follow(
        driver,
        Polyline(plan.approach),
        settings=settings,
        robot=Dynamics(robot.mass, robot.drag),
        max_force=robot.max_force,
        done=pick_done(problem),
        what=f"the reach of {what}",
        clearance=Carrier(robot.shape.radius).clearance(world, plan.margin / 2),
    )
