"""Propagates per second of the bundled propagators against a raw loop of the same engine.

One *propagate* is what the motion planner asks for, hundreds of thousands of
times per plan: write a state (a list of floats, as the planner passes it),
apply one control for 0.1 s (6 physics sub-steps of 1/60 s), read the state
back. The world has N boxes (1, 3, 10, 30) on a grid, all dynamic, and the
robot touching the first one and pushing it, so every propagate has a contact.

The raw loop drives the *same bodies* (a second propagator's pymunk space or
pybullet client, built by ``reset``: the same floor-friction joints or motors,
with physplan's contact callbacks removed) with each engine's documented Python
API only: write every body's position and velocity, then for each sub-step set
the robot's force (control minus drag, as the model requires) and step the
engine, then read every body's position and velocity back. It has none of
physplan's work: input checks, force clipping, the robot's path length,
displacements, contact impulses, fixed-contact detection, the resets that make
a step independent of history (pymunk: joint and contact caches, position
corrections; pybullet: contact manifolds). The floor friction is part of the
model, not of physplan's work, so both loops have the same friction joints:
pymunk's pivot and gear joints need nothing per sub-step, while pybullet's
motors need their limits split along a sliding object's velocity at every
sub-step (the friction circle, see :func:`raw_pybullet_loop`). physplan's
pymunk propagator reaches below pymunk's API on its hot path (Chipmunk's C
functions through pymunk's cffi module, a few struct fields in place, batch
reads and writes of all bodies), which the raw loops do not: those savings pay
for part of the extra work.

For pymunk a second raw loop (``raw-C``) drives the same bodies through
Chipmunk's C functions (pymunk's cffi module) instead of pymunk's properties:
the fastest loop pymunk's interfaces allow, and the one physplan's overhead is
judged against.

Run: ``.venv/bin/python benchmarks/propagators.py [--quick]``. Rates are
propagates per second of process CPU time (the machine is shared, wall time is
noisy), the best of 15 short rounds (``--rounds``) in which the loops take turns
(in alternating order). Other work on a shared machine slows some rounds by tens
of percent, so an overhead is the median, over the rounds, of physplan's time
over the other loop's in the same round.
"""

from __future__ import annotations

import argparse
import math
import time
from collections.abc import Callable
from typing import Any

import numpy as np
from physplan.models import Bounds, Box, Disc, MovableObject, Pose2D, Robot, World
from physplan.plugin.manager import get_plugin_manager

STEP = 0.1
SUBSTEP = 1.0 / 60.0
FORCE = (40.0, 5.0)


def world_with_boxes(n: int) -> World:
    """The robot at the origin touching box 0; the other boxes on a grid away from it."""
    boxes = [
        MovableObject(
            name="box0", shape=Box(size_x=0.5, size_y=0.5), pose=Pose2D(x=0.45, y=0.0), mass=2.0, friction=0.4
        )
    ]
    for k in range(1, n):
        row, col = divmod(k - 1, 6)
        boxes.append(
            MovableObject(
                name=f"box{k}",
                shape=Box(size_x=0.5, size_y=0.5),
                pose=Pose2D(x=-6.0 + 1.5 * col, y=3.0 + 1.5 * row),
                mass=2.0,
                friction=0.4,
            )
        )
    robot = Robot(name="robot", shape=Disc(radius=0.2), pose=Pose2D(x=0.0, y=0.0), mass=10.0, max_force=40.0, drag=5.0)
    return World(bounds=Bounds(x_min=-10, x_max=10, y_min=-10, y_max=10), robot=robot, movable=tuple(boxes))


def physplan_loop(p: Any, state: np.ndarray) -> Callable[[int], None]:
    values = state.tolist()

    def run(count: int) -> None:
        for _ in range(count):
            p.set_state(values)
            p.step(FORCE, STEP)
            p.get_state()

    return run


def strip_callbacks(p: Any) -> None:
    """Remove every Python collision callback from a pymunk propagator's space."""
    for handler in p._space._handlers.values():
        handler.begin = handler.pre_solve = handler.post_solve = handler.separate = None


def raw_pymunk_loop(p: Any, state: np.ndarray) -> Callable[[int], None]:
    space = p._space
    robot = p._robot
    bodies = [p._bodies[i] for i in p._moving]
    values = state.tolist()
    rows = [values[4 + 6 * i : 10 + 6 * i] for i in p._moving]
    drag = p.world.robot.drag
    fx, fy = FORCE
    n = round(STEP / SUBSTEP)

    def run(count: int) -> None:
        for _ in range(count):
            robot.position = (values[0], values[1])
            robot.velocity = (values[2], values[3])
            for body, (x, y, a, vx, vy, w) in zip(bodies, rows, strict=True):
                body.position = (x, y)
                body.angle = a
                body.velocity = (vx, vy)
                body.angular_velocity = w
            for _ in range(n):
                v = robot.velocity
                robot.force = (fx - drag * v.x, fy - drag * v.y)
                space.step(SUBSTEP)
            q, u = robot.position, robot.velocity
            out = [q.x, q.y, u.x, u.y]
            for body in bodies:
                q, u = body.position, body.velocity
                out.extend((q.x, q.y, body.angle, u.x, u.y, body.angular_velocity))

    return run


def raw_pymunk_c_loop(p: Any, state: np.ndarray) -> Callable[[int], None]:
    """The raw pymunk loop on Chipmunk's C functions (pymunk's cffi module), as physplan's hot path."""
    from pymunk._chipmunk import lib

    space = p._space._space
    robot = p._robot._body
    bodies = [p._bodies[i]._body for i in p._moving]
    values = state.tolist()
    rows = [values[4 + 6 * i : 10 + 6 * i] for i in p._moving]
    drag = p.world.robot.drag
    fx, fy = FORCE
    n = round(STEP / SUBSTEP)
    set_position, set_velocity = lib.cpBodySetPosition, lib.cpBodySetVelocity
    set_angle, set_spin = lib.cpBodySetAngle, lib.cpBodySetAngularVelocity
    get_position, get_velocity = lib.cpBodyGetPosition, lib.cpBodyGetVelocity
    get_angle, get_spin = lib.cpBodyGetAngle, lib.cpBodyGetAngularVelocity
    set_force, step = lib.cpBodySetForce, lib.cpSpaceStep

    def run(count: int) -> None:
        for _ in range(count):
            set_position(robot, (values[0], values[1]))
            set_velocity(robot, (values[2], values[3]))
            for body, (x, y, a, vx, vy, w) in zip(bodies, rows, strict=True):
                set_position(body, (x, y))
                set_angle(body, a)
                set_velocity(body, (vx, vy))
                set_spin(body, w)
            for _ in range(n):
                v = get_velocity(robot)
                set_force(robot, (fx - drag * v.x, fy - drag * v.y))
                step(space, SUBSTEP)
            q, u = get_position(robot), get_velocity(robot)
            out = [q.x, q.y, u.x, u.y]
            for body in bodies:
                q, u = get_position(body), get_velocity(body)
                out.extend((q.x, q.y, get_angle(body), u.x, u.y, get_spin(body)))

    return run


def raw_pybullet_loop(p: Any, state: np.ndarray) -> Callable[[int], None]:
    """The raw pybullet loop, with the model's friction circle kept as physplan keeps it for a sliding object.

    Each object's floor friction is a pair of x and y velocity motors; the
    circle (at most F in all, against the motion) needs their limits split
    along the object's velocity at every sub-step, so the loop reads each
    sliding object's velocity after every sub-step and updates its motors when
    the split changes, as physplan does. Objects at rest keep F on each axis
    (the benchmark never touches them, so the raw loop never checks them).
    """
    import pybullet

    c = p._client
    robot = p._robot
    ids = p._ids
    values = state.tolist()
    rows = [(ids[i], values[4 + 6 * i : 10 + 6 * i]) for i in p._moving]
    sliding = [
        (ids[i], p._push_force[i], p._push_torque[i], p._mass[i], i)
        for i in p._moving
        if any(values[7 + 6 * i : 10 + 6 * i])
    ]
    drag = p.world.robot.drag
    fx, fy = FORCE
    n = round(STEP / SUBSTEP)
    reset, get, control = pybullet.resetJointState, pybullet.getJointStates, pybullet.setJointMotorControlArray
    torque, velocity, step = pybullet.TORQUE_CONTROL, pybullet.VELOCITY_CONTROL, pybullet.stepSimulation
    split = dict.fromkeys(range(len(ids)), (1.0, 1.0))  # the motors' limits as built: F on each axis

    def run(count: int) -> None:
        for _ in range(count):
            reset(robot, 0, values[0], values[2], physicsClientId=c)
            reset(robot, 1, values[1], values[3], physicsClientId=c)
            for body, (x, y, a, vx, vy, w) in rows:
                reset(body, 0, x, vx, physicsClientId=c)
                reset(body, 1, y, vy, physicsClientId=c)
                reset(body, 2, a, w, physicsClientId=c)
            speeds = {i: (values[7 + 6 * i], values[8 + 6 * i]) for *_, i in sliding}
            for _ in range(n):
                for body, force, spin, mass, i in sliding:
                    ux, uy = speeds[i]
                    speed = math.hypot(ux, uy)
                    new = (abs(ux) / speed, abs(uy) / speed) if speed * mass > force * SUBSTEP else (1.0, 1.0)
                    if new != split[i]:
                        split[i] = new
                        control(
                            body,
                            [0, 1, 2],
                            velocity,
                            targetVelocities=[0.0, 0.0, 0.0],
                            forces=[force * new[0], force * new[1], spin],
                            physicsClientId=c,
                        )
                (_, vx, *_), (_, vy, *_) = get(robot, (0, 1), physicsClientId=c)
                control(robot, (0, 1), torque, forces=(fx - drag * vx, fy - drag * vy), physicsClientId=c)
                step(physicsClientId=c)
                for body, *_rest, i in sliding:
                    (_, ux, *_), (_, uy, *_), _ = get(body, (0, 1, 2), physicsClientId=c)
                    speeds[i] = (ux, uy)
            (x, vx, *_), (y, vy, *_) = get(robot, (0, 1), physicsClientId=c)
            out = [x, y, vx, vy]
            for body, _ in rows:
                (x, vx, *_), (y, vy, *_), (a, w, *_) = get(body, (0, 1, 2), physicsClientId=c)
                out.extend((x, y, a, vx, vy, w))

    return run


def seconds(run: Callable[[int], None], count: int) -> float:
    """CPU time [s] of ``count`` propagates."""
    start = time.process_time()
    run(count)
    return time.process_time() - start


def overhead(times: dict[str, list[float]], name: str) -> float:
    """physplan's time over loop ``name``'s, paired round by round: the median of the ratios, minus one."""
    return float(np.median([a / b for a, b in zip(times["physplan"], times[name], strict=True)])) - 1


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer propagates (a smoke run)")
    parser.add_argument("--engines", default="pymunk,pybullet")
    parser.add_argument("--boxes", default="1,3,10,30")
    parser.add_argument("--rounds", type=int, default=15, help="interleaved rounds of every loop")
    args = parser.parse_args()
    manager = get_plugin_manager()
    raw = {"pymunk": raw_pymunk_loop, "pybullet": raw_pybullet_loop}
    print(
        f"{'engine':9} {'boxes':>5} {'physplan/s':>11} {'raw/s':>9} {'overhead':>9} {'raw-C/s':>9} {'overhead':>9}"
        "  (0.1 s propagates, 1/60 s physics, CPU time)"
    )
    for engine in args.engines.split(","):
        for n in (int(b) for b in args.boxes.split(",")):
            world = world_with_boxes(n)
            p = manager.component("propagator", engine).create(substep=SUBSTEP)
            p.reset(world)
            p.step(FORCE, STEP)  # into contact
            state = p.get_state()
            count = max(20, int((20 if args.quick else 200) / math.sqrt(n) * (4 if engine == "pymunk" else 1)))
            # The raw loops get their own copy of the bodies, without physplan's
            # contact callbacks (pymunk would run them inside its step).
            q = manager.component("propagator", engine).create(substep=SUBSTEP)
            q.reset(world)
            if engine == "pymunk":
                strip_callbacks(q)
            loops = {"physplan": physplan_loop(p, state), "raw": raw[engine](q, state)}
            if engine == "pymunk":
                loops["raw-C"] = raw_pymunk_c_loop(q, state)
            for loop in loops.values():
                loop(5)
            times: dict[str, list[float]] = {name: [] for name in loops}
            for r in range(args.rounds):
                # Alternate the order, so that a slow spell of the machine hits every loop alike.
                for name, loop in list(loops.items())[:: 1 if r % 2 == 0 else -1]:
                    times[name].append(seconds(loop, count))
            rates = {name: count / min(spent) for name, spent in times.items()}
            line = f"{engine:9} {n:5d} {rates['physplan']:11.0f} {rates['raw']:9.0f} {overhead(times, 'raw'):9.1%}"
            if "raw-C" in rates:
                line += f" {rates['raw-C']:9.0f} {overhead(times, 'raw-C'):9.1%}"
            print(line)


if __name__ == "__main__":
    main()
