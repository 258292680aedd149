"""Random starts for every move, push, pick and place of the bundled worlds: how often tracking fails.

Each case is one ground action of a task plan of a bundled scenario, in the
context the plan gives it (the objects where the actions before it left them,
what the robot holds), with the robot moved to a random free position at a
random velocity (up to 0.5 m/s; a held object moves with it at its grip
offset). A case is *feasible* when the tracker's own geometry finds a way at
zero margin (a route to the target, a face to push or pick, a route that
carries the object into the region); infeasible cases (a start in the room a
box still closes off) are not counted. Each feasible case is played out as the
core plays an action (:func:`physplan.physics.playout.play_action`: the kind
poses the problem and checks the outcome) with ``fallback=none``, so a
tracking failure — what would fall back to KPIECE1 — is a ``no-path`` outcome.

Only pick-or-push has picks and places in its plans, from one context each;
:func:`handling` adds, for two-rooms and three-routes with a gripper given to
the robot, a pick of every object where it starts and a place of every object
the grip can lift into every region of the world (the robot's random start
carries it from anywhere).

The tests run a few fixed-seed cases; ``python tests/plugins/physplan_tracking/test_fuzz.py`` runs the sweep
(``--starts N`` per action and context, ``--physics``, ``--seed``) and prints the fallback rates.
"""

from __future__ import annotations

import argparse
import collections
import math
import random
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import physplan
import pytest
from physplan.actions.requests import resolve_roles
from physplan.models import ActionOutcome, ActionStatus, Grip, GroundAction, MotionRequest, PlanarGripper, World
from physplan.physics.playout import play_action
from physplan_tracking.carrier import Carrier
from physplan_tracking.goals import MoveGoal, PlaceGoal, PushGoal
from physplan_tracking.move import route_move
from physplan_tracking.pick import plan_pick
from physplan_tracking.place import plan_place
from physplan_tracking.push import plan_push
from physplan_tracking.shapes import footprint, overlap

WORLDS: tuple[tuple[str, tuple[str, ...], int], ...] = (
    ("two-rooms", (), 0),
    ("balanced-rooms", (), 0),
    ("three-routes", (), 0),
    ("pick-or-push", ("crate.mass=1",), 1),
    ("pick-or-push", ("crate.mass=4",), 1),
)
"""(scenario, --set overrides, --extra-levels) of the worlds fuzzed."""
HANDLED = ("two-rooms", "three-routes")
"""The worlds whose objects are also picked and placed everywhere (:func:`handling`)."""
KINDS = ("move", "push", "pick", "place")
MAX_SPEED = 0.5
"""The fastest random start [m/s]."""
START_GAP = 0.02
"""The least gap [m] between the random start's robot (and what it holds) and any obstacle or object."""


@dataclass(frozen=True)
class Context:
    """An action of a plan and the state it starts from in that plan (objects placed, grips held)."""

    world: World
    label: str
    action: GroundAction
    kind: str
    roles: tuple[tuple[str, str], ...]
    state: tuple[float, ...]
    held: tuple[Grip, ...]


@dataclass(frozen=True)
class Result:
    """What one random start gave."""

    label: str
    kind: str
    physics: str
    feasible: bool
    status: ActionStatus | None = None
    retried: bool = False
    message: str = ""
    action: str = ""
    start: tuple[float, ...] = ()


def contexts(name: str, overrides: Sequence[str], extra_levels: int) -> Iterator[Context]:
    """Every distinct (action, start context) of the scenario's plans, played with ``track`` on pymunk."""
    scenario = physplan.load_scenario(name, overrides=list(overrides))
    report = physplan.run(scenario, seed=1, extra_levels=extra_levels)
    world = scenario.world
    assert isinstance(world, World)
    seen: set[tuple[str, tuple[float, ...]]] = set()
    label = " ".join([name, *overrides])
    for evaluation in report.evaluations:
        state: tuple[float, ...] = world.initial_state()
        held: tuple[Grip, ...] = ()
        for outcome in evaluation.outcomes:
            key = (str(outcome.action), tuple(round(v, 6) for v in state))
            if outcome.kind in KINDS and key not in seen:
                seen.add(key)
                _, roles = resolve_roles(scenario, outcome.action)
                yield Context(world, label, outcome.action, outcome.kind, roles, tuple(state), tuple(held))
            if outcome.status is not ActionStatus.SOLVED:
                break
            state, held = outcome.end_state, outcome.held


GRIP_FORCE = 60.0
"""The grip force [N] of the gripper given to the robots of worlds without one (pick-or-push's)."""


def handling(name: str) -> Iterator[Context]:
    """Picks and places the scenario's plans do not have: the robot (given a gripper) picks every object where
    it starts, and places every object it can lift, held across its west face as a pick leaves it, into
    every region it fits in."""
    scenario = physplan.load_scenario(name)
    world = scenario.world
    assert isinstance(world, World)
    if world.robot.gripper is None:
        world = world.model_copy(
            update={"robot": world.robot.model_copy(update={"gripper": PlanarGripper(grip_force=GRIP_FORCE)})}
        )
    gripper = world.robot.gripper
    assert gripper is not None
    label = f"{name} (gripper)"
    radius = world.robot.shape.radius
    start = world.initial_state()
    for body in world.movable:
        roles = (("robot", world.robot.name), ("object", body.name))
        action = GroundAction.parse(f"(pick {world.robot.name} {body.name})")
        yield Context(world, label, action, "pick", roles, start, ())
        if body.mass * world.gravity >= gripper.grip_force:
            continue  # not lifted: every place slips
        reach = footprint(body.shape, 0.0, 0.0, body.pose.yaw).support((-1.0, 0.0)) + radius + 0.005
        grip = Grip(object=body.name, max_force=gripper.grip_force, offset=(reach, 0.0))
        for region in world.regions:
            roles_place = (("robot", world.robot.name), ("object", body.name), ("to", region.name))
            place = GroundAction.parse(f"(place {world.robot.name} {body.name} {region.name})")
            yield Context(world, label, place, "place", roles_place, start, (grip,))


def _clear(world: World, state: Sequence[float], held: Sequence[str]) -> bool:
    """Whether the robot and the held objects keep START_GAP from every fixed obstacle, every other object and
    the bounds."""
    radius = world.robot.shape.radius
    walls = [footprint(f.shape, f.pose.x, f.pose.y, f.pose.yaw) for f in world.fixed]
    others = []
    for body in world.movable:
        if body.name not in held:
            o = world.object_offset(body.name)
            others.append(footprint(body.shape, state[o], state[o + 1], state[o + 2]))
    if not world.bounds.contains(state[0], state[1], margin=radius + START_GAP):
        return False
    if any(p.distance((state[0], state[1])) < radius + START_GAP for p in walls + others):
        return False
    for name in held:
        o = world.object_offset(name)
        carried = footprint(world.movable[world.movable_index(name)].shape, state[o], state[o + 1], state[o + 2])
        grown = carried.inflated(START_GAP)
        if any(not world.bounds.contains(x, y) for x, y in grown.vertices):
            return False
        if any(overlap(grown, p) for p in walls + others):
            return False
    return True


def random_start(context: Context, rng: random.Random) -> tuple[float, ...]:
    """The context's state with the robot (and what it holds, at its grip offset) at a random free position,
    moving at a random velocity; objects not held keep their poses."""
    world = context.world
    b = world.bounds
    held = [g.object for g in context.held]
    for _ in range(10_000):
        values = list(context.state)
        x, y = rng.uniform(b.x_min, b.x_max), rng.uniform(b.y_min, b.y_max)
        speed, heading = rng.uniform(0.0, MAX_SPEED), rng.uniform(-math.pi, math.pi)
        vx, vy = speed * math.cos(heading), speed * math.sin(heading)
        values[0:4] = [x, y, vx, vy]
        for grip in context.held:
            o = world.object_offset(grip.object)
            values[o : o + 5] = [x + grip.offset[0], y + grip.offset[1], context.state[o + 2], vx, vy]
        if _clear(world, values, held):
            return tuple(values)
    raise AssertionError(f"no free start for {context.action} in {context.label}")


def feasible(request: MotionRequest) -> bool:
    """Whether the tracker's geometry finds a way at zero margin (see the module docs)."""
    world = request.world
    assert isinstance(world, World)
    state = request.state
    held = [g.object for g in request.held]
    if request.kind == "move":
        goal = MoveGoal(world.region(str(request.role("target"))))
        carrier = Carrier.of(world, state, held)
        others = [m.name for m in world.movable if m.name not in held]
        return route_move(world, state, goal, margins=(0.0,), depth=0.0, carrier=carrier, obstacles=others) is not None
    obj = str(request.role("object"))
    if request.kind == "push":
        goal_push = PushGoal(world, obj, request.roles_all("critical"))
        return plan_push(world, state, obj, goal_push, margins=(0.0,), push_margin=0.0) is not None
    if request.kind == "pick":
        return plan_pick(world, state, obj, reach=0.0, margins=(0.0,)) is not None
    goal_place = PlaceGoal(world, str(request.role("to")))
    carrier = Carrier.of(world, state, held)
    return plan_place(world, state, obj, goal_place, carrier=carrier, held=held, margins=(0.0,), depth=0.0) is not None


def play(context: Context, state: tuple[float, ...], physics: str) -> tuple[bool, ActionOutcome | None]:
    """(feasible, the outcome of tracking it without fallback) for one random start."""
    request = MotionRequest(
        world=context.world,
        state=state,
        action=context.action,
        kind=context.kind,
        roles=context.roles,
        held=context.held,
    )
    if not feasible(request):
        return False, None
    outcome = play_action(
        physplan.component("action", context.kind).create(),
        request,
        physics=physplan.component("propagator", physics),
        motion=physplan.component("motion", "track"),
        motion_options={"fallback": "none"},
    )
    return True, outcome


def sweep(
    starts: int,
    engines: Sequence[str],
    seed: int = 1,
    worlds: Sequence[tuple[str, tuple[str, ...], int]] = WORLDS,
    handled: Sequence[str] = HANDLED,
) -> list[Result]:
    """``starts`` random starts per (action, context) of every world, on every engine that can play the kind."""
    results: list[Result] = []
    every: list[Context] = []
    for name, overrides, extra in worlds:
        every += contexts(name, overrides, extra)
    for name in handled:
        every += handling(name)
    for context in every:
        for physics in engines:
            needs = physplan.component("action", context.kind).create().spec.needs
            capabilities = physplan.component("propagator", physics).capabilities
            if not all(n in capabilities or (n == "planar" and "2d" in capabilities) for n in needs):
                continue
            rng = random.Random(f"{seed}:{context.label}:{context.action}:{context.state}:{physics}")
            for _ in range(starts):
                start = random_start(context, rng)
                ok, outcome = play(context, start, physics)
                if outcome is None:
                    results.append(Result(context.label, context.kind, physics, ok))
                    continue
                results.append(
                    Result(
                        context.label,
                        context.kind,
                        physics,
                        ok,
                        outcome.status,
                        retried="after: touched" in outcome.message,
                        message=outcome.message,
                        action=str(context.action),
                        start=start,
                    )
                )
    return results


def print_rates(results: Sequence[Result]) -> None:
    """Per world, kind and engine: feasible starts, tracked, of them after a retry, failed (would fall back)."""
    groups: dict[tuple[str, str, str], list[Result]] = collections.defaultdict(list)
    for r in results:
        groups[(r.label, r.kind, r.physics)].append(r)
    print(
        f"{'world':28} {'kind':6} {'engine':9} {'feasible':>8} {'tracked':>8} {'retried':>8} {'fallback':>8} {'other':>6}"
    )
    totals: dict[str, collections.Counter[str]] = collections.defaultdict(collections.Counter)
    for (label, kind, physics), group in sorted(groups.items()):
        ok = [r for r in group if r.feasible]
        solved = sum(r.status is ActionStatus.SOLVED for r in ok)
        retried = sum(r.retried and r.status is ActionStatus.SOLVED for r in ok)
        failed = sum(r.status is ActionStatus.NO_PATH for r in ok)
        other = len(ok) - solved - failed
        print(f"{label:28} {kind:6} {physics:9} {len(ok):>8} {solved:>8} {retried:>8} {failed:>8} {other:>6}")
        for key, value in (("feasible", len(ok)), ("failed", failed), ("retried", retried), ("other", other)):
            totals[f"{kind} {physics}"][key] += value
    print()
    for key, counts in sorted(totals.items()):
        rate = counts["failed"] / counts["feasible"] if counts["feasible"] else 0.0
        print(
            f"{key:16} fallback rate {counts['failed']}/{counts['feasible']} = {100 * rate:.1f} %, retried {counts['retried']}, other {counts['other']}"
        )
    for r in results:
        if r.feasible and r.status is not ActionStatus.SOLVED:
            print(f"  {r.label} {r.action} {r.physics}: {r.status and r.status.value}: {r.message[:200]}")
            print(f"    start {[round(v, 4) for v in r.start]}")


# -- tests (a few fixed-seed starts) -------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize("physics", ["pymunk", "pybullet"])
def test_random_picks_and_places_track_without_fallback(physics: str) -> None:
    results = sweep(3, [physics], worlds=(("pick-or-push", ("crate.mass=1",), 1),), handled=())
    tracked = [r for r in results if r.feasible]
    assert {r.kind for r in tracked} >= {"move", "push", "pick", "place"}
    assert all(r.status is ActionStatus.SOLVED for r in tracked), [
        r.message for r in tracked if r.status is not ActionStatus.SOLVED
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--starts", type=int, default=10)
    parser.add_argument("--physics", action="append", default=None)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    print_rates(sweep(args.starts, args.physics or ["pymunk", "pybullet"], args.seed))


if __name__ == "__main__":
    main()
