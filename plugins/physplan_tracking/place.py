"""A ``place`` under the tracker: carry the held object until its footprint lies in the region, stop at rest.

The core has already taken the object into the grip (it moves with the
robot at its grip offset); the kind lets go, lets physics settle and checks
the object at rest in the region afterwards. The tracker only carries:

**Route.** Planned for the compound body — the robot's disc and the held
object at its offset, which translate together — in the configuration space
of its translation (:class:`~physplan_tracking.carrier.Carrier`: every fixed
obstacle and every other object grown by the reflected hull of the compound,
then by the margin), to a stopping point ``goal_depth`` inside the set of
robot centres that put the object inside the region
(:meth:`~physplan_tracking.goals.PlaceGoal.stopping_points`; less deep where
that set is narrower). The controller keeps half the margin between the
whole compound and the fixed obstacles, the other objects and the bounds on
its predicted motion.

**Gently.** The robot and the lifted object accelerate together, so the grip
transmits m_o·a to the object; it holds √(F² − (m_o·g)²) in the plane (the
grip force F less the share the weight takes, a friction cone: what
:class:`~physplan.plugin.protocols.Grasping` gives). The carry uses the
combined mass m_r + m_o in the controller's model and caps its force so that,
with the drag at up to twice the nominal speed, the object never needs more
than :data:`GRIP_SHARE` of what the grip holds (never below the force that
holds the nominal speed against the drag). An object whose weight alone
exceeds F is not lifted at all: nothing the tracker does keeps it, it stays
behind and the action fails as ``slipped`` (the planner reports the broken
grip the moment it happens).

**Done** when the kind's goal distance is zero (every corner of the object's
footprint in the region) with the robot stopped, at the end of a period.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

from physplan.models import ControlProblem, Grip, World

from physplan_tracking.carrier import Carrier
from physplan_tracking.controller import STOP_SPEED, Driver, Dynamics, Polyline, Settings, State, follow
from physplan_tracking.goals import PlaceGoal
from physplan_tracking.move import Travel
from physplan_tracking.shapes import footprint

__all__ = ["GRIP_SHARE", "carry_dynamics", "carry_force", "place_done", "plan_place", "track_place"]

GRIP_SHARE = 0.5
"""The largest share of what the grip holds in the plane that a carry may ask of it."""


def lifted(world: World, grip: Grip) -> bool:
    """Whether the grip lifts its object: the object's weight m·g [N] is below the grip's force."""
    mass = world.movable[world.movable_index(grip.object)].mass
    return mass * world.gravity < grip.max_force


def carry_dynamics(world: World, held: Sequence[Grip]) -> Dynamics:
    """The robot's model while it carries ``held``: its mass plus every lifted object's, its floor drag."""
    robot = world.robot
    mass = robot.mass + sum(world.movable[world.movable_index(g.object)].mass for g in held if lifted(world, g))
    return Dynamics(mass, robot.drag)


def carry_force(world: World, held: Sequence[Grip], speed: float) -> float:
    """The largest force [N] a carry at nominal ``speed`` [m/s] applies (see the module docs: gently).

    For each lifted object of mass m_o in a grip of force F, the grip holds
    h = √(F² − (m_o·g)²) in the plane; the object's acceleration
    a = (f − c·v)/M (M the carried mass, c the drag) stays within
    GRIP_SHARE·h/m_o when |f| ≤ M·GRIP_SHARE·h/m_o − c·2·speed. The robot's own
    ``max_force`` bounds it too, and the force that holds ``speed`` against the
    drag (c·speed) is always allowed.
    """
    robot = world.robot
    model = carry_dynamics(world, held)
    cap = robot.max_force
    for grip in held:
        if not lifted(world, grip):
            continue  # not lifted: no force keeps it (the action slips whatever the tracker does)
        mass = world.movable[world.movable_index(grip.object)].mass
        holds = math.sqrt(grip.max_force**2 - (mass * world.gravity) ** 2)
        cap = min(cap, max(model.mass * GRIP_SHARE * holds / mass - robot.drag * 2 * speed, robot.drag * speed))
    return min(cap, robot.max_force)


def plan_place(
    world: World,
    state: Sequence[float],
    obj: str,
    goal: PlaceGoal,
    *,
    carrier: Carrier,
    held: Sequence[str],
    margins: Sequence[float],
    depth: float,
) -> Travel | None:
    """The shortest route for the robot's centre that brings the held ``obj`` ``depth`` [m] inside the region
    (see the module docs), or None.

    Tried at each of ``margins`` [m] and, for each, at the depth, half and a quarter of it (and 0);
    the first with a route wins.

    :param carrier: the compound body (the robot with everything it holds).
    :param held: the objects it holds (no obstacles: they move with it).
    """
    o = world.object_offset(obj)
    shape = world.movable[world.movable_index(obj)].shape
    relative = footprint(shape, state[o] - state[0], state[o + 1] - state[1], state[o + 2])
    others = [b.name for b in world.movable if b.name not in held]
    start = (float(state[0]), float(state[1]))
    for m in margins:
        graph = carrier.graph(world, state, others, m)
        for deep in (depth, depth / 2, depth / 4, 0.0) if depth > 0 else (0.0,):
            targets = goal.stopping_points(relative, deep, [start, *graph.nodes])
            route = graph.route(start, targets)
            if route is not None:
                return Travel(route, m)
    return None


def place_done(problem: ControlProblem) -> Callable[[State], bool]:
    """The done test of a place: the kind's goal distance zero (the object inside) and the robot stopped."""

    def done(state: State) -> bool:
        return math.hypot(state[2], state[3]) <= STOP_SPEED and problem.distance(state) <= 0.0

    return done


def track_place(
    driver: Driver,
    world: World,
    problem: ControlProblem,
    travel: Travel,
    settings: Settings,
    *,
    carrier: Carrier,
    held: Sequence[Grip],
    what: str,
) -> None:
    """Carry the held objects along ``travel``'s route and stop with the object inside the region.

    :param what: the region, for failure messages.
    :raises TrackingFailure: when the robot does not get there (see :func:`~physplan_tracking.controller.follow`).
    """
    follow(
        driver,
        Polyline(travel.route.points),
        settings=settings,
        robot=carry_dynamics(world, held),
        max_force=carry_force(world, held, settings.nominal_speed),
        done=place_done(problem),
        what=what,
        clearance=carrier.clearance(world, travel.margin / 2, driver.state, _others(world, held)),
    )


def _others(world: World, held: Sequence[Grip]) -> list[str]:
    """The movable objects the robot does not hold."""
    names = {g.object for g in held}
    return [b.name for b in world.movable if b.name not in names]
