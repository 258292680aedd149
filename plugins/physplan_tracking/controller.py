"""The tracking controller: constant forces per control period, driven through a propagator.

Every control is computed from the simulated state and the settings only —
no random numbers anywhere — so a solve is a pure function of the request
(and of the physics engine).

**The robot's model.** Between contacts the robot obeys ``m·dv/dt = f − c·v``
(its mass m [kg], floor drag c [N·s/m], the control force f [N] held constant
over a period T [s]), exactly as both bundled propagators simulate it. Over one
period that gives ``v(T) = A·v0 + B·f`` and ``x(T) = x0 + C·v0 + D·f``
(:meth:`Dynamics.response`): the feed-forward of drag and mass.

**Following a path** (:func:`follow`). At the start of every period the
robot's position is projected onto the path (arc length s, never backwards).
The *speed profile* allows the nominal speed, less before a corner (the
nominal speed times max(0.2, cos θ) at a turn of θ, with a deceleration of
one nominal speed per period), and towards the end the speed after which one
braking period ends exactly there (``u = (L − K·v0)/(G + K)`` for L still to
go, :meth:`Dynamics.gains`). The period's force is the one that brings the
robot, by the period's end, closest (least squares on the position and the
velocity·T) to the path point that far ahead, moving at that speed towards the
*look-ahead point* a further ``look_ahead`` metres along the path; in the last
period the position counts ten times more than the speed, so the robot does
not bump into the face it stops at. It saturates at the robot's
``max_force``. The end-of-period position is on the path, so lateral errors
are corrected every period; the profile keeps corners slow, so the curve
between two period ends cuts a corner by a few centimetres only — but by
more where several vertices lie close together (an inflated box corner, a
carried compound's configuration-space corner), since each vertex is slowed
for its own turn only.

**Clearance.** So each period's force is first played out on the model
(:func:`predicted_gap`), with a further period of the hardest stop the force
allows after it; when the body would come closer to a fixed obstacle or the
bounds (and, holding something, to another object) than half the route's
margin, the period aims lower: a slower speed, a stop at the next vertex,
braking, a stop in place (:func:`follow`). Where the nominal motion keeps its
clearance nothing changes.

**Pushing** (:func:`push`). Along the push direction the same law, with the
robot and the object as one mass while they touch and the object's sliding
force μ·m·g added as feed-forward, up to the push speed and then down so
that a uniform stop over one period ends 1 cm past the clearing point; that
last period decelerates the pair uniformly to rest there (Coulomb friction then
holds the object, which a linear model cannot express). Across the push, the
robot's own model holds it on the line through the object's centre, shifted
towards the side that turns a rotated object back. The push is done at the end
of the first period after which the object's footprint, grown by the push
margin, is clear of every critical region.

**Applications.** Each control period is one application (one force held
for one period), so an action's costs sum over its periods. The cost models
merge *equal* consecutive forces into one application, which would change a
push cost c_p = Σ F·d/Δt by the number merged (a saturated push can repeat
its force exactly): :meth:`Driver.apply` moves the second of two equal
consecutive forces by one unit in the last place of its x component, which is
no physical change.

Every action ends at the end of a control period, so every application lasts
one whole period; the only exception is :func:`release`, one-step brakes that
stop a robot still moving when an action starts.

Failures (a fixed obstacle touched, no progress, the budget or the time limit
spent) raise :class:`TrackingFailure`; a state that breaks one of the
problem's constraints (a held object out of its grip) raises
:class:`ConstraintBroken`; the planner turns them into a retry, a fallback or
a status, they never leave ``solve``.
"""

from __future__ import annotations

import functools
import itertools
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from physplan.errors import PhysicsError
from physplan.models import Constraint, MotionRequest, StepLog
from physplan.plugin.protocols import Propagator

from physplan_tracking.carrier import Clearance
from physplan_tracking.shapes import ConvexPolygon, Point

__all__ = [
    "ConstraintBroken",
    "Driver",
    "Dynamics",
    "Polyline",
    "Settings",
    "TrackingFailure",
    "follow",
    "predicted_gap",
    "push",
    "release",
]

Force = tuple[float, float]
State = list[float]

CORNER_FACTOR = 0.2
"""Slowest corner speed as a fraction of the nominal speed (a turn of 90° or more)."""
STOP_SPEED = 0.05
"""The robot counts as stopped below this speed [m/s]."""
CONTACT_GAP = 0.01
"""The robot counts as touching the pushed object within this gap [m]."""
YAW_GAIN = 0.5
"""Sideways shift of the pushing point per radian the object has turned [m/rad]."""
STALL_PERIODS = 4
"""Periods without progress after which tracking gives up."""
FINAL_VELOCITY_WEIGHT = 0.1
"""Weight of the velocity error in a path's last period (1 elsewhere)."""
PUSH_OVERSHOOT = 0.01
"""How far beyond the clearing point a push aims [m]."""
SLOWER = (0.5, 0.25, 0.0)
"""Fractions of the profile's speed tried, in turn, for a period whose nominal motion would cut into the
clearance; before the last (0: brake to rest on the path), stopping at the path's next vertex is tried, and
after it stopping on the path where the robot is (:func:`follow`)."""
CLEARANCE_SLACK = 1e-4
"""How much [m] a predicted motion may lose against the clearance it must keep (rounding, not physics)."""


class TrackingFailure(Exception):
    """Tracking cannot go on (internal: :class:`~physplan_tracking.planner.TrackingPlanner` catches it).

    :param reason: a sentence for the outcome's message.
    :param timed_out: True when the request's wall-clock time limit ran out (a ``timeout`` status).
    :param touched: True when a body touched a fixed obstacle (the planner retries with a larger margin).
    """

    def __init__(self, reason: str, *, timed_out: bool = False, touched: bool = False) -> None:
        super().__init__(reason)
        self.reason = reason
        self.timed_out = timed_out
        self.touched = touched


class ConstraintBroken(TrackingFailure):
    """A state broke one of the problem's constraints (a held object slipped out of the grip): physics, not
    a tracking error, so the planner reports it with the constraint's status instead of falling back.

    :param constraint: the constraint broken.
    :param index: the index of the first state that broke it, in the driver's states.
    """

    def __init__(self, constraint: Constraint, index: int) -> None:
        super().__init__(f"{constraint.name} (state {index})")
        self.constraint = constraint
        self.index = index


@dataclass(frozen=True)
class Settings:
    """What the controller needs from the options and the request (SI units).

    :param nominal_speed: cruising speed of free travel [m/s].
    :param push_speed: speed of a push [m/s].
    :param period_steps: propagation steps per control period.
    :param step: propagation step [s].
    :param look_ahead: how far beyond the period's target point the velocity aims [m].
    :param push_margin: how far the pushed footprint must clear the critical regions [m].
    """

    nominal_speed: float
    push_speed: float
    period_steps: int
    step: float
    look_ahead: float
    push_margin: float

    @property
    def period(self) -> float:
        """The control period [s]."""
        return self.period_steps * self.step


@dataclass(frozen=True)
class Dynamics:
    """A body obeying ``m·dv/dt = f − c·v`` on each axis: mass [kg], linear drag [N·s/m]."""

    mass: float
    drag: float

    def response(self, period: float) -> tuple[float, float, float, float]:
        """(A, B, C, D) with ``v(T) = A·v0 + B·f`` [m/s] and ``x(T) = x0 + C·v0 + D·f`` [m] for a
        constant force f [N] held for ``period`` T [s]."""
        m, c, t = self.mass, self.drag, period
        k = c * t / m
        if k < 1e-6:  # no drag to speak of: the series limit avoids cancellation
            return 1.0, t / m, t, t * t / (2 * m)
        lost = -math.expm1(-k)  # 1 − e^(−cT/m)
        return 1.0 - lost, lost / c, m * lost / c, (m / (c * c)) * (k - lost)

    def gains(self, period: float) -> tuple[float, float]:
        """(K, G) [s]: a period that ends at speed u from speed v0 covers ``K·v0 + G·u`` [m] (so ``K·v0``
        is where braking to rest in one period ends)."""
        a, b, c, d = self.response(period)
        return c - d * a / b, d / b

    def force(self, period: float, start: Point, goal: Point, *, velocity_weight: float = 1.0) -> float:
        """The constant force [N] that brings one axis from ``start`` = (position [m], velocity [m/s]),
        after ``period`` [s], closest to ``goal`` = (position, velocity): least squares on the position
        error and ``velocity_weight`` times the velocity error times the period."""
        (x0, v0), (x_goal, v_goal) = start, goal
        a, b, c, d = self.response(period)
        w = velocity_weight * period * period
        return (d * (x_goal - x0 - c * v0) + w * b * (v_goal - a * v0)) / (d * d + w * b * b)


def clip(force: Force, limit: float) -> Force:
    """``force`` scaled down to magnitude ``limit`` [N] if it is larger."""
    fx, fy = force
    norm = math.hypot(fx, fy)
    if norm > limit:
        return fx * limit / norm, fy * limit / norm
    return fx, fy


class Driver:
    """Steps the propagator from the request's state and records everything an outcome needs.

    The propagator is never set back during tracking: states follow each other
    as the physics produced them. Frozen objects' velocities are recorded as
    zero (they do not move), as every physplan motion planner records them.

    :param propagator: reset with the world and already frozen for the action.
    :param request: the motion request (its budget, step size and time limit).
    :param start: the state to start from (the request's, frozen velocities zeroed).
    :param frozen: state offsets of the frozen objects.
    :param budget: the propagations this driver may spend (default: the request's budget).
    :param deadline: the ``time.perf_counter()`` value at which tracking gives up (default: the request's
        time limit from now, if it has one).
    :param constraints: conditions every state must keep (the problem's: held objects in the grip), checked
        after every step.
    """

    def __init__(
        self,
        propagator: Propagator,
        request: MotionRequest,
        start: State,
        frozen: Sequence[int],
        *,
        budget: int | None = None,
        deadline: float | None = None,
        constraints: Sequence[Constraint] = (),
    ) -> None:
        self.propagator = propagator
        self.world = request.world
        self.budget = request.budget if budget is None else budget
        self.step = request.step_size
        if deadline is None and request.time_limit is not None:
            deadline = time.perf_counter() + request.time_limit
        self.deadline = deadline
        self.frozen = tuple(frozen)
        self.constraints = tuple(constraints)
        self.used = 0
        """Propagator steps taken so far."""
        self.states: list[State] = [list(start)]
        self.controls: list[Force] = []
        self.logs: list[StepLog] = []
        propagator.set_state(start)

    @property
    def state(self) -> State:
        """The current state vector."""
        return self.states[-1]

    def robot(self) -> tuple[Point, Point]:
        """The robot's position (x, y) [m] and velocity (vx, vy) [m/s]."""
        s = self.states[-1]
        return (s[0], s[1]), (s[2], s[3])

    def apply(self, force: Force, steps: int) -> None:
        """Apply ``force`` [N] for ``steps`` propagation steps, recording each.

        :raises ConstraintBroken: when a state breaks one of the constraints.
        :raises TrackingFailure: when a fixed obstacle is touched, the engine fails, or the budget or the
            time limit is spent.
        """
        if self.controls and self.controls[-1] == force:
            # Two equal consecutive forces would merge into one application: keep the periods apart.
            force = (math.nextafter(force[0], 0.0 if force[0] else 1.0), force[1])
        for _ in range(steps):
            if self.used >= self.budget:
                raise TrackingFailure(f"the propagation budget of {self.budget} ran out while tracking")
            if self.deadline is not None and time.perf_counter() >= self.deadline:
                raise TrackingFailure("the time limit ran out while tracking", timed_out=True)
            try:
                log = self.propagator.step(force, self.step)
            except PhysicsError as exc:
                self.used += 1
                raise TrackingFailure(f"the physics failed: {exc}") from None
            self.used += 1
            state = [float(v) for v in self.propagator.get_state()]
            if not all(math.isfinite(v) for v in state):
                raise TrackingFailure("the physics returned a non-finite state")
            for offset in self.frozen:
                state[offset + 3] = state[offset + 4] = state[offset + 5] = 0.0
            self.states.append(state)
            self.controls.append(force)
            self.logs.append(log)
            for constraint in self.constraints:
                if not constraint.valid(state):
                    raise ConstraintBroken(constraint, len(self.states) - 1)
            if log.touched_fixed:
                x, y = state[0], state[1]
                raise TrackingFailure(f"touched a fixed obstacle with the robot at ({x:.3f}, {y:.3f}) m", touched=True)


class Polyline:
    """A path for the robot's centre, by arc length.

    :param points: its vertices [m]; consecutive duplicates are dropped.
    """

    def __init__(self, points: Sequence[Point]) -> None:
        kept: list[Point] = []
        for p in points:
            if not kept or math.hypot(p[0] - kept[-1][0], p[1] - kept[-1][1]) > 1e-9:
                kept.append((float(p[0]), float(p[1])))
        self.points: tuple[Point, ...] = tuple(kept)
        arcs = [0.0]
        for a, b in itertools.pairwise(kept):
            arcs.append(arcs[-1] + math.hypot(b[0] - a[0], b[1] - a[1]))
        self.arcs = tuple(arcs)
        self.length = arcs[-1]

    def point(self, s: float) -> Point:
        """The point at arc length ``s`` [m] (clamped to the path)."""
        pts, arcs = self.points, self.arcs
        if s <= 0 or len(pts) == 1:
            return pts[0]
        if s >= self.length:
            return pts[-1]
        k = max(i for i in range(len(arcs) - 1) if arcs[i] <= s)
        a, b = pts[k], pts[k + 1]
        t = (s - arcs[k]) / (arcs[k + 1] - arcs[k])
        return (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))

    def tangent(self, s: float) -> Point:
        """The unit direction of the path at arc length ``s``; (0, 0) for a single point."""
        pts, arcs = self.points, self.arcs
        if len(pts) == 1:
            return (0.0, 0.0)
        k = min(max(i for i in range(len(arcs) - 1) if arcs[i] <= max(s, 0.0)), len(pts) - 2)
        a, b = pts[k], pts[k + 1]
        length = arcs[k + 1] - arcs[k]
        return ((b[0] - a[0]) / length, (b[1] - a[1]) / length)

    def project(self, p: Point, after: float, window: float) -> float:
        """The arc length of the point of the path nearest to ``p`` among arc lengths in
        [``after``, ``after + window``] [m] (so progress never runs backwards or jumps ahead)."""
        pts, arcs = self.points, self.arcs
        if len(pts) == 1:
            return 0.0
        best_s, best_d = after, math.inf
        for k in range(len(pts) - 1):
            if arcs[k + 1] < after or arcs[k] > after + window:
                continue
            a, b = pts[k], pts[k + 1]
            ex, ey = b[0] - a[0], b[1] - a[1]
            seg = arcs[k + 1] - arcs[k]
            t = ((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / (seg * seg)
            s = min(max(arcs[k] + t * seg, after), after + window, arcs[k + 1])
            s = max(s, arcs[k])
            q = self.point(s)
            d = math.hypot(p[0] - q[0], p[1] - q[1])
            if d < best_d - 1e-12:
                best_s, best_d = s, d
        return best_s

    def next_vertex(self, s: float) -> float | None:
        """The arc length [m] of the first interior vertex beyond ``s`` [m]; None past the last one."""
        for at in self.arcs[1:-1]:
            if at > s + 1e-9:
                return at
        return None

    def corners(self, speed: float) -> list[tuple[float, float]]:
        """(arc length [m], speed limit [m/s]) at each interior vertex: ``speed``·max(0.2, cos θ) for a turn θ."""
        out: list[tuple[float, float]] = []
        pts = self.points
        for k in range(1, len(pts) - 1):
            (ax, ay), (bx, by), (cx, cy) = pts[k - 1], pts[k], pts[k + 1]
            ux, uy, wx, wy = bx - ax, by - ay, cx - bx, cy - by
            cos_turn = (ux * wx + uy * wy) / (math.hypot(ux, uy) * math.hypot(wx, wy))
            out.append((self.arcs[k], speed * max(CORNER_FACTOR, cos_turn)))
        return out


def _speed_profile(path: Polyline, speed: float, deceleration: float) -> Callable[[float], float]:
    """The allowed speed [m/s] at arc length s: ``speed``, slower before corners, zero at the end."""
    limits = [*path.corners(speed), (path.length, 0.0)]

    def allowed(s: float) -> float:
        best = speed
        for at, limit in limits:
            if at >= s:
                best = min(best, math.sqrt(limit * limit + 2 * deceleration * (at - s)))
        return best

    return allowed


def follow(
    driver: Driver,
    path: Polyline,
    *,
    settings: Settings,
    robot: Dynamics,
    max_force: float,
    done: Callable[[State], bool],
    what: str,
    clearance: Clearance | None = None,
) -> None:
    """Drive the robot along ``path`` at the nominal speed and stop at its end, until ``done(state)``
    holds at the end of a control period (so every application lasts one whole period).

    The end-of-period speed u is the profile's, and near the end of the path
    the one after which braking to rest in one period ends exactly there:
    ``u = (L − K·v0)/(G + K)`` for L still to go (:meth:`Dynamics.gains`).
    The profile decelerates at one nominal speed per period, or at
    ``max_force`` over the mass when that is less (a force capped to keep a
    grip cannot brake harder).

    With a ``clearance``, each period's force is first played out on the
    robot's model (:func:`predicted_gap`, every half propagation step, and
    over a further period of the hardest stop the force limit allows): when
    the body would come closer to a fixed obstacle or the bounds than
    ``clearance.required`` (or than it is now, if that is closer), the period
    aims at a lower speed instead — u times 1/2, 1/4 (:data:`SLOWER`), then
    stopping at the path's next vertex (from rest that is a straight run along
    the path's own segment, so tight corners are rounded vertex by vertex),
    then braking to rest on the path, then stopping on the path where the
    robot is — and the first that keeps the clearance is applied (the one that
    keeps the most when none does). A force that keeps it is applied
    unchanged, so the check changes nothing where the nominal motion is clear.
    A stop does not end the motion: the next period starts from rest.

    :param what: what the path leads to, for failure messages.
    :raises TrackingFailure: when the robot stops making progress, or stops at the path's end without
        ``done`` holding, or tracking outlasts three times the nominal time plus ten periods.
    """
    period = settings.period
    speed = settings.nominal_speed
    # Brake at one nominal speed per period, or less when the force limit cannot (a gentle carry's cap).
    allowed = _speed_profile(path, speed, min(speed / period, max_force / robot.mass))
    window = max(0.5, 2 * speed * period)
    limit = 3 * math.ceil(path.length / (speed * period)) + 10
    samples = 2 * settings.period_steps
    responses = [robot.response(period * j / samples) for j in range(1, samples + 1)] if clearance else []
    s = 0.0
    best = 0.0
    stalled = 0
    settled = 0
    for _ in range(limit):
        if done(driver.state):
            return
        p, v = driver.robot()
        s = path.project(p, s, window)
        tangent = path.tangent(s)
        along = v[0] * tangent[0] + v[1] * tangent[1]

        aim = functools.partial(
            _aim,
            path=path,
            settings=settings,
            robot=robot,
            allowed=allowed,
            max_force=max_force,
            position=p,
            velocity=v,
            s=s,
            along=along,
        )
        force = aim(1.0)
        if clearance is not None:
            needed = min(clearance.required, clearance.gap(p)) - CLEARANCE_SLACK
            kept = predicted_gap(clearance, responses, p, v, force, max_force=max_force)
            if kept < needed:
                safest = (kept, force)
                vertex = path.next_vertex(s)
                at_vertex = () if vertex is None else (aim(1.0, stop_at=vertex),)
                for candidate in itertools.chain(
                    (aim(scale) for scale in SLOWER[:-1]), at_vertex, (aim(SLOWER[-1]), aim(0.0, stop_at=s))
                ):
                    kept = predicted_gap(clearance, responses, p, v, candidate, max_force=max_force)
                    if kept >= needed:
                        safest = (kept, candidate)
                        break
                    if kept > safest[0]:
                        safest = (kept, candidate)
                force = safest[1]
        driver.apply(force, settings.period_steps)
        if s > best + 0.01:
            best, stalled = s, 0
        else:
            stalled += 1
        if done(driver.state):
            return
        p, v = driver.robot()
        at_end = s >= path.length - 0.01 and math.hypot(v[0], v[1]) <= STOP_SPEED
        settled = settled + 1 if at_end else 0
        if settled >= 3:
            raise TrackingFailure(f"stopped at the end of its path without reaching {what}")
        if stalled >= STALL_PERIODS and s < path.length - 0.01:
            raise TrackingFailure(
                f"made no progress towards {what} for {stalled} periods at ({p[0]:.3f}, {p[1]:.3f}) m"
            )
    if done(driver.state):
        return
    raise TrackingFailure(f"did not reach {what} within {limit} control periods")


def _aim(
    scale: float,
    *,
    path: Polyline,
    settings: Settings,
    robot: Dynamics,
    allowed: Callable[[float], float],
    max_force: float,
    position: Point,
    velocity: Point,
    s: float,
    along: float,
    stop_at: float | None = None,
) -> Force:
    """A period's force [N] in :func:`follow`: towards the path point the profile's speed (times ``scale``)
    reaches by the period's end, from ``position`` [m] at ``velocity`` [m/s], projected at arc length ``s``
    [m] with ``along`` [m/s] of the velocity along the path; with ``stop_at`` (an arc length [m]), to rest at
    that point of the path instead, if it comes first."""
    period = settings.period
    stop_gain, speed_gain = robot.gains(period)
    left = path.length - s
    if left <= stop_gain * along + 1e-9:
        u, advance = 0.0, left
    else:
        u = min(allowed(s), max(0.0, (left - stop_gain * along) / (speed_gain + stop_gain)))
        for _ in range(3):  # the corner limits ahead depend on how far the period goes
            advance = stop_gain * along + speed_gain * u
            u = min(u, allowed(min(s + advance, path.length)))
        u *= scale
        advance = min(stop_gain * along + speed_gain * u, left)
    if stop_at is not None and s + advance > stop_at:
        u, advance = 0.0, stop_at - s
    target_s = s + advance
    goal = path.point(target_s)
    if u <= 0.0:
        aimed: Point = (0.0, 0.0)
    else:
        ahead = path.point(min(target_s + settings.look_ahead, path.length))
        dx, dy = ahead[0] - goal[0], ahead[1] - goal[1]
        norm = math.hypot(dx, dy)
        direction = (dx / norm, dy / norm) if norm > 1e-9 else path.tangent(target_s)
        aimed = (u * direction[0], u * direction[1])
    # The last period favours where the robot stops over how still it is: an overshoot would
    # bump into what the path ends at (a pushed face); a small speed left is braked next period.
    weight = FINAL_VELOCITY_WEIGHT if u <= 0.0 else 1.0
    return clip(
        (
            robot.force(period, (position[0], velocity[0]), (goal[0], aimed[0]), velocity_weight=weight),
            robot.force(period, (position[1], velocity[1]), (goal[1], aimed[1]), velocity_weight=weight),
        ),
        max_force,
    )


def predicted_gap(
    clearance: Clearance,
    responses: Sequence[tuple[float, float, float, float]],
    p: Point,
    v: Point,
    force: Force,
    *,
    max_force: float,
) -> float:
    """The least clearance [m] along the motion the robot's model predicts from position ``p`` [m] and
    velocity ``v`` [m/s] under the constant ``force`` [N] for one period, then for one more period under
    the force that stops it at the end of that period, capped at ``max_force`` [N] (so a period that leaves
    the robot too fast to stop before a wall counts as touching it), at the times whose
    :meth:`Dynamics.response` values ``responses`` holds (the last at the period's end)."""
    fx, fy = force
    worst = math.inf
    gap = clearance.gap
    for _, _, c, d in responses:
        worst = min(worst, gap((p[0] + c * v[0] + d * fx, p[1] + c * v[1] + d * fy)))
    a, b, c, d = responses[-1]
    x, y = p[0] + c * v[0] + d * fx, p[1] + c * v[1] + d * fy
    ux, uy = a * v[0] + b * fx, a * v[1] + b * fy
    bx, by = clip((-a * ux / b, -a * uy / b), max_force)
    for _, _, c, d in responses:
        worst = min(worst, gap((x + c * ux + d * bx, y + c * uy + d * by)))
    return worst


def push(
    driver: Driver,
    settings: Settings,
    *,
    direction: Point,
    offset: int,
    body: Callable[[float, float, float], ConvexPolygon],
    remaining: Callable[[State], float],
    robot: Dynamics,
    object_mass: float,
    sliding_force: float,
    radius: float,
    max_force: float,
    distance: float,
) -> None:
    """Push the object at state offset ``offset`` along the unit ``direction`` until ``remaining(state)``
    (how far it still has to go [m]) is zero at the end of a control period.

    :param body: the object's footprint at a pose (x, y, yaw).
    :param object_mass: its mass [kg]; ``sliding_force``: μ·m·g [N], the feed-forward while touching.
    :param radius: the robot's radius [m]; ``max_force`` its largest force [N].
    :param distance: how far the push should take the object [m] (it bounds the periods allowed).
    :raises TrackingFailure: when the object stops moving, the robot slips off its face, or the push
        outlasts three times the nominal time plus ten periods.
    """
    period = settings.period
    speed = settings.push_speed
    dx, dy = direction
    nx, ny = -dy, dx
    pair = Dynamics(robot.mass + object_mass, robot.drag)
    start = driver.state
    yaw0 = start[offset + 2]
    reach = body(start[offset], start[offset + 1], yaw0)
    half_width = (reach.support((nx, ny)) + reach.support((-nx, -ny))) / 2
    limit = 3 * math.ceil(distance / (speed * period)) + 10
    history: list[Point] = []
    for _ in range(limit):
        state = driver.state
        left = remaining(state)
        if left <= 0:
            return
        (px, py), (vx, vy) = driver.robot()
        bx, by, yaw = state[offset], state[offset + 1], state[offset + 2]
        bvx, bvy = state[offset + 3], state[offset + 4]
        history.append((bx, by))
        if len(history) > STALL_PERIODS:
            ox, oy = history[-1 - STALL_PERIODS]
            if math.hypot(bx - ox, by - oy) < 0.005:
                raise TrackingFailure(f"the pushed object stopped moving at ({bx:.3f}, {by:.3f}) m")
        lateral = (px - bx) * nx + (py - by) * ny
        if abs(lateral) > half_width + radius:
            raise TrackingFailure("the robot slipped off the face it pushes")
        touching = body(bx, by, yaw).distance((px, py)) <= radius + CONTACT_GAP
        model = pair if touching else robot
        along = px * dx + py * dy
        v_along = vx * dx + vy * dy
        # Aim a little beyond the clearing point, so rounding does not leave the object a hair short.
        goal = left + PUSH_OVERSHOOT
        v0 = max(0.0, v_along)
        if touching and v0 > 1e-3 and goal <= v0 * period / 2:
            # The last period: decelerate uniformly to rest exactly at the goal. Coulomb friction then
            # holds the object (the force left is below μ·m·g), which a linear model cannot express.
            rate = v0 * v0 / (2 * goal)
            f_along = max(0.0, sliding_force + robot.drag * v0 / 2 - pair.mass * rate)
        else:
            stop_gain, speed_gain = model.gains(period)
            # Reach the speed u from which a uniform stop over one period (u·T/2) ends at the goal.
            u = min(speed, max(0.0, (goal - stop_gain * v0) / (speed_gain + period / 2)))
            advance = stop_gain * v0 + speed_gain * u
            f_along = model.force(period, (along, v_along), (along + advance, u)) + (sliding_force if touching else 0.0)
        # Across the push: stay on the line through the object's centre, shifted to turn it back.
        turned = math.remainder(yaw - yaw0, 2 * math.pi)
        shift = max(-0.4 * half_width, min(0.4 * half_width, YAW_GAIN * turned))
        b_side = bx * nx + by * ny
        v_side = bvx * nx + bvy * ny
        f_side = robot.force(period, (px * nx + py * ny, vx * nx + vy * ny), (b_side + shift + v_side * period, v_side))
        driver.apply(clip((f_along * dx + f_side * nx, f_along * dy + f_side * ny), max_force), settings.period_steps)
    raise TrackingFailure(f"the push did not clear the critical regions within {limit} control periods")


def release(driver: Driver, robot: Dynamics, max_force: float, max_steps: int = 30) -> None:
    """Stop the robot: each propagation step, the force that brings it to rest by the step's end
    (saturating), until it is slower than :data:`STOP_SPEED`."""
    step = driver.step
    a, b, _, _ = robot.response(step)
    for _ in range(max_steps):
        _, (vx, vy) = driver.robot()
        if math.hypot(vx, vy) <= STOP_SPEED:
            return
        driver.apply(clip((-a * vx / b, -a * vy / b), max_force), 1)
