"""A ``move`` under the tracker: the shortest route into the target region, followed and stopped in it.

Obstacles are the fixed obstacles and every movable object (a move freezes
them all), inflated by the robot's radius plus the inflation margin (for a
robot holding objects, the compound body's configuration-space obstacles:
:class:`~physplan_tracking.carrier.Carrier`). The route ends at a point at
least ``goal_depth`` metres inside the target region (less where the region is
narrower); the move is done when the robot's centre is in the region and the
robot has stopped (slower than :data:`~physplan_tracking.controller.STOP_SPEED`).
While it follows the route the controller keeps half the route's margin from
the fixed obstacles and the bounds on its predicted motion
(:func:`~physplan_tracking.controller.follow`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from physplan.models import World

from physplan_tracking.carrier import Carrier
from physplan_tracking.controller import STOP_SPEED, Driver, Dynamics, Polyline, Settings, State, follow
from physplan_tracking.goals import MoveGoal
from physplan_tracking.visibility import Route, VisibilityGraph

__all__ = ["Travel", "margins", "move_done", "obstacle_graph", "route_move", "track_move"]


@dataclass(frozen=True)
class Travel:
    """A route for the robot's centre and the inflation ``margin`` [m] it was planned with (the controller
    keeps half of it on its predicted motion; a retry after a touched wall doubles it)."""

    route: Route
    margin: float


def margins(margin: float) -> tuple[float, ...]:
    """The inflation margins [m] to try in turn: the option, then half and a quarter of it.

    A narrow gap (a 0.5 m slot beside a pushed box) may leave no route at the
    full margin; a smaller one is tried before giving up on the tracker.
    """
    return (margin,) if margin <= 0 else (margin, margin / 2, margin / 4)


def obstacle_graph(world: World, state: Sequence[float], movable: Sequence[str], margin: float) -> VisibilityGraph:
    """The bare robot's visibility graph: the fixed obstacles and the named movable objects (at their poses
    in ``state``), inflated by the robot's radius plus ``margin`` [m], in the workspace shrunk by as much."""
    return Carrier(world.robot.shape.radius).graph(world, state, movable, margin)


def route_move(
    world: World,
    state: Sequence[float],
    goal: MoveGoal,
    *,
    margins: Sequence[float],
    depth: float,
    carrier: Carrier | None = None,
    obstacles: Sequence[str] | None = None,
) -> Travel | None:
    """The shortest route from the robot to a point ``depth`` [m] inside the target region, or None.

    Tried at each of ``margins`` [m] and, for each, at the depth, half and a
    quarter of it (a region an obstacle half fills has free points only near
    its edges); the first with a route wins.

    :param carrier: the body driven (the bare robot by default).
    :param obstacles: the movable objects in the way (default: all of them).
    """
    body = carrier or Carrier(world.robot.shape.radius)
    names = [b.name for b in world.movable] if obstacles is None else list(obstacles)
    start = (float(state[0]), float(state[1]))
    for m in margins:
        graph = body.graph(world, state, names, m)
        for deep in (depth, depth / 2, depth / 4) if depth > 0 else (0.0,):
            targets = goal.stopping_points(deep, [start, *graph.nodes])
            route = graph.route(start, targets)
            if route is not None:
                return Travel(route, m)
    return None


def move_done(goal: MoveGoal) -> Callable[[State], bool]:
    """The done test of a move: the robot's centre in the region and the robot stopped."""

    def done(state: State) -> bool:
        return goal.reached(state[0], state[1]) and math.hypot(state[2], state[3]) <= STOP_SPEED

    return done


def track_move(
    driver: Driver,
    world: World,
    goal: MoveGoal,
    travel: Travel,
    settings: Settings,
    *,
    carrier: Carrier | None = None,
    dynamics: Dynamics | None = None,
    max_force: float | None = None,
    objects: Sequence[str] = (),
) -> None:
    """Follow ``travel``'s route and stop in the target region.

    :param carrier: the body driven (the bare robot by default).
    :param objects: the objects a robot holding something keeps clear of (the ones it does not hold).
    :param dynamics: its model (the robot's mass and drag by default).
    :param max_force: the largest force to use [N] (the robot's by default).
    :raises TrackingFailure: when the robot does not get there (see :func:`~physplan_tracking.controller.follow`).
    """
    robot = world.robot
    body = carrier or Carrier(robot.shape.radius)
    follow(
        driver,
        Polyline(travel.route.points),
        settings=settings,
        robot=dynamics or Dynamics(robot.mass, robot.drag),
        max_force=robot.max_force if max_force is None else max_force,
        done=move_done(goal),
        what=f"region {goal.region.name!r}",
        clearance=body.clearance(world, travel.margin / 2, driver.state, objects),
    )
