"""A ``move`` under the tracker: the shortest route into the target region, followed and stopped in it.

Obstacles are the fixed obstacles and every movable object (a move freezes
them all), inflated by the robot's radius plus the inflation margin. The route
ends at a point at least ``goal_depth`` metres inside the target region (less
where the region is narrower); the move is done when the robot's centre is in
the region and the robot has stopped (slower than
:data:`~physplan_tracking.controller.STOP_SPEED`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

from physplan.models import World

from physplan_tracking.controller import STOP_SPEED, Driver, Dynamics, Polyline, Settings, State, follow
from physplan_tracking.goals import MoveGoal
from physplan_tracking.shapes import ConvexPolygon, footprint
from physplan_tracking.visibility import Route, VisibilityGraph

__all__ = ["margins", "move_done", "obstacle_graph", "route_move", "track_move"]


def margins(margin: float) -> tuple[float, ...]:
    """The inflation margins [m] to try in turn: the option, then half and a quarter of it.

    A narrow gap (a 0.5 m slot beside a pushed box) may leave no route at the
    full margin; a smaller one is tried before giving up on the tracker.
    """
    return (margin,) if margin <= 0 else (margin, margin / 2, margin / 4)


def obstacle_graph(world: World, state: Sequence[float], movable: Sequence[str], delta: float) -> VisibilityGraph:
    """The visibility graph of the fixed obstacles and the named movable objects (at their poses in
    ``state``), inflated by ``delta`` [m], in the workspace shrunk by ``delta``."""
    polygons: list[ConvexPolygon] = [
        footprint(body.shape, body.pose.x, body.pose.y, body.pose.yaw).inflated(delta) for body in world.fixed
    ]
    for name in movable:
        o = world.object_offset(name)
        shape = world.movable[world.movable_index(name)].shape
        polygons.append(footprint(shape, state[o], state[o + 1], state[o + 2]).inflated(delta))
    b = world.bounds
    box = (b.x_min + delta, b.y_min + delta, b.x_max - delta, b.y_max - delta)
    if box[0] > box[2] or box[1] > box[3]:
        box = ((b.x_min + b.x_max) / 2, (b.y_min + b.y_max) / 2, (b.x_min + b.x_max) / 2, (b.y_min + b.y_max) / 2)
    return VisibilityGraph(polygons, box)


def route_move(world: World, state: Sequence[float], goal: MoveGoal, *, margin: float, depth: float) -> Route | None:
    """The shortest route from the robot to a point ``depth`` [m] inside the target region, or None.

    Tried at each of :func:`margins` and, for each, at the depth, half and a
    quarter of it (a region an obstacle half fills has free points only near
    its edges); the first with a route wins.
    """
    radius = world.robot.shape.radius
    everything = [body.name for body in world.movable]
    start = (float(state[0]), float(state[1]))
    for m in margins(margin):
        graph = obstacle_graph(world, state, everything, radius + m)
        for deep in (depth, depth / 2, depth / 4) if depth > 0 else (0.0,):
            targets = goal.stopping_points(deep, [start, *graph.nodes])
            route = graph.route(start, targets)
            if route is not None:
                return route
    return None


def move_done(goal: MoveGoal) -> Callable[[State], bool]:
    """The done test of a move: the robot's centre in the region and the robot stopped."""

    def done(state: State) -> bool:
        return goal.reached(state[0], state[1]) and math.hypot(state[2], state[3]) <= STOP_SPEED

    return done


def track_move(driver: Driver, world: World, goal: MoveGoal, route: Route, settings: Settings) -> None:
    """Follow ``route`` and stop in the target region.

    :raises TrackingFailure: when the robot does not get there (see :func:`~physplan_tracking.controller.follow`).
    """
    robot = world.robot
    done = move_done(goal)
    follow(
        driver,
        Polyline(route.points),
        settings=settings,
        robot=Dynamics(robot.mass, robot.drag),
        max_force=robot.max_force,
        done=done,
        what=f"region {goal.region.name!r}",
    )
