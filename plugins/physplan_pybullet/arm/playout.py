"""Play joint paths out in physics and watch what happens.

The arm follows a path with its joint motors: Bullet's ``POSITION_CONTROL``
with a target position and velocity at every 240 Hz step and the motor
force capped at the URDF's effort limit, so a load the arm cannot carry
makes it sag and fall behind instead of following regardless. Each step logs
the time, joint positions q, velocities q̇ and the torques τ the motors
applied (``getJointState``'s applied motor torque), from which the
mechanical work of the joints Σ_steps Σ_joints |τ·q̇|·Δt follows: braking
counts as work too.

A path (straight lines between waypoints in joint space) is timed
rest-to-rest per segment with a trapezoidal speed profile within a fraction of
the URDF's velocity limits and an acceleration limit: the reference stops at
every waypoint, so it never leaves the checked segments (corners are not
rounded off); the arm follows it within the tracking error reported
(about 5 mrad in the tabletop scene).

While an object is held, every step compares its pose in the hand with the
pose at grasp time: a drift beyond the slip thresholds ends the motion as a
slip.
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
import numpy.typing as npt

from physplan_pybullet.arm.arm import ARM_JOINTS
from physplan_pybullet.arm.workcell import Workcell
from physplan_pybullet.engine import pybullet

__all__ = [
    "JointTrajectory",
    "MotionOutcome",
    "MotionSettings",
    "MotionStatus",
    "Recorder",
    "SettleOutcome",
    "follow",
    "move_fingers",
    "settle",
    "time_parameterize",
    "time_parameterize_through",
]


@dataclass(frozen=True)
class MotionSettings:
    """How paths are timed and followed, and what counts as a failure.

    :ivar speed_scale: fraction of the URDF velocity limits the timing may use (0, 1].
    :ivar acceleration: joint acceleration limit of the timing [rad/s²].
    :ivar tracking_tolerance: largest |q − q_ref| [rad] of any joint before the
        arm counts as not following its path.
    :ivar saturation: fraction of the effort limit at which a joint counts as saturated.
    :ivar slip_distance: drift of a held object in the hand [m] that counts as a slip.
    :ivar slip_angle: rotation of a held object in the hand [rad] that counts as a slip.
    :ivar hold_steps: most steps spent at a path's end waiting for the arm to catch up.
    :ivar arrival_tolerance: |q − q_goal| [rad] below which the arm has arrived.
    """

    speed_scale: float = 0.5
    acceleration: float = 2.0
    tracking_tolerance: float = 0.1
    saturation: float = 0.99
    slip_distance: float = 0.01
    slip_angle: float = math.radians(10.0)
    hold_steps: int = 120
    arrival_tolerance: float = 0.01


class MotionStatus(StrEnum):
    """How a motion in physics ended."""

    DONE = "done"
    SLIPPED = "slipped"
    NOT_FOLLOWING = "not-following"


@dataclass(frozen=True)
class JointTrajectory:
    """What the arm did, one row per physics step (arrays are read-only).

    :ivar times: [s] since the recording began (N).
    :ivar q: joint positions [rad] (N × 7).
    :ivar qd: joint velocities [rad/s] (N × 7).
    :ivar tau: applied motor torques [N·m] (N × 7).
    :ivar q_ref: the commanded positions [rad] (N × 7).
    :ivar dt: the physics step [s].
    :ivar marks: (first row, label) of each motion played: a straight joint-space segment of a path
        (rest to rest), a finger motion, a settling wait; in row order.
    """

    times: npt.NDArray[np.float64]
    q: npt.NDArray[np.float64]
    qd: npt.NDArray[np.float64]
    tau: npt.NDArray[np.float64]
    q_ref: npt.NDArray[np.float64]
    dt: float
    marks: tuple[tuple[int, str], ...] = ()

    @property
    def work(self) -> float:
        """Mechanical work of the joints Σ|τ·q̇|·Δt [J] (each joint's power taken positive)."""
        return float(np.abs(self.tau * self.qd).sum() * self.dt)

    @property
    def tracking_error(self) -> float:
        """Largest |q − q_ref| over all steps and joints [rad]."""
        return float(np.abs(self.q - self.q_ref).max()) if len(self.q) else 0.0

    @property
    def steps(self) -> int:
        """Number of physics steps recorded."""
        return len(self.times)


class Recorder:
    """Collects per-step joint logs across several motions (a whole pick or place) and the physics time.

    :param dt: the physics step [s].
    :param observer: called with the cell after every logged step (to sample more of the world than the arm).
    """

    def __init__(self, dt: float, observer: Callable[[Workcell], None] | None = None) -> None:
        self.dt = dt
        self.observer = observer
        self._q: list[Sequence[float]] = []
        self._qd: list[Sequence[float]] = []
        self._tau: list[Sequence[float]] = []
        self._ref: list[Sequence[float]] = []
        self._marks: list[tuple[int, str]] = []
        self.physics_time = 0.0
        """Process CPU time spent stepping and logging [s] (reported, never a limit)."""

    def mark(self, label: str) -> None:
        """A new motion (a path segment, a finger motion, a wait) begins with the next step logged."""
        row = len(self._q)
        if self._marks and self._marks[-1][0] == row:
            self._marks[-1] = (row, label)  # the one before played no step
        else:
            self._marks.append((row, label))

    def log(self, cell: Workcell, reference: Sequence[float]) -> tuple[list[float], list[float], list[float]]:
        """Record the arm's state after a step, commanded ``reference``; returns (q, q̇, τ)."""
        states = pybullet.getJointStates(cell.arm.uid, cell.arm.joints, physicsClientId=cell.scene.client)
        q = [s[0] for s in states]
        qd = [s[1] for s in states]
        tau = [s[3] for s in states]
        self._q.append(q)
        self._qd.append(qd)
        self._tau.append(tau)
        self._ref.append(reference)
        if self.observer is not None:
            self.observer(cell)
        return q, qd, tau

    @property
    def steps(self) -> int:
        """Steps recorded so far."""
        return len(self._q)

    def last_reference(self, cell: Workcell) -> list[float]:
        """The arm's last commanded positions [rad] (where it is now if nothing was recorded)."""
        return list(self._ref[-1]) if self._ref else list(cell.arm.configuration())

    def trajectory(self) -> JointTrajectory:
        """Everything recorded, as arrays."""
        n = len(self._q)
        arrays = [
            np.array(rows, dtype=np.float64).reshape(n, ARM_JOINTS)
            for rows in (self._q, self._qd, self._tau, self._ref)
        ]
        times = np.arange(1, n + 1, dtype=np.float64) * self.dt
        for a in (times, *arrays):
            a.flags.writeable = False
        marks = tuple(mark for mark in self._marks if mark[0] < n)
        return JointTrajectory(times, arrays[0], arrays[1], arrays[2], arrays[3], self.dt, marks)


def time_parameterize(
    waypoints: Sequence[Sequence[float]],
    velocity_limits: Sequence[float],
    acceleration: float,
    dt: float,
    rows: list[int] | None = None,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Positions and velocities at every step of ``dt`` [s] along straight segments between waypoints [rad].

    Each segment starts and ends at rest with a trapezoidal speed profile in
    which no joint exceeds its ``velocity_limits`` [rad/s] or ``acceleration``
    [rad/s²]. The last row is the last waypoint. ``rows``, when given, gets
    the number of rows of each segment that moves, in order.
    """
    rows_q: list[npt.NDArray[np.float64]] = []
    rows_qd: list[npt.NDArray[np.float64]] = []
    vmax = np.asarray(velocity_limits, dtype=np.float64)
    for a, b in itertools.pairwise(waypoints):
        qa, qb = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
        delta = qb - qa
        span = np.abs(delta)
        moving = span > 1e-12
        if not moving.any():
            continue
        # Along s ∈ [0, 1]: q = qa + s·delta, so joint i's limits bound ṡ and s̈ by vmax_i/|Δ_i| and a/|Δ_i|.
        sd = float(np.min(vmax[moving] / span[moving]))
        sdd = float(np.min(acceleration / span[moving]))
        if sd * sd / sdd >= 1.0:  # never reaches full speed: triangular profile
            ramp = math.sqrt(1.0 / sdd)
            sd = sdd * ramp
            total = 2.0 * ramp
        else:
            ramp = sd / sdd
            total = ramp + 1.0 / sd
        steps = max(1, math.ceil(total / dt))
        t = np.arange(1, steps + 1, dtype=np.float64) * (total / steps)
        s = np.where(
            t < ramp,
            0.5 * sdd * t * t,
            np.where(t > total - ramp, 1.0 - 0.5 * sdd * (total - t) ** 2, 0.5 * sdd * ramp * ramp + sd * (t - ramp)),
        )
        v = np.where(t < ramp, sdd * t, np.where(t > total - ramp, sdd * (total - t), sd))
        rows_q.append(qa + s[:, None] * delta)
        rows_qd.append(v[:, None] * delta)
        if rows is not None:
            rows.append(steps)
    if not rows_q:
        last = np.asarray(waypoints[-1], dtype=np.float64)[None, :]
        return last, np.zeros_like(last)
    return np.vstack(rows_q), np.vstack(rows_qd)


def time_parameterize_through(
    waypoints: Sequence[Sequence[float]],
    velocity_limits: Sequence[float],
    acceleration: float,
    dt: float,
    rows: list[int] | None = None,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Like :func:`time_parameterize`, but through the waypoints without stopping: one trapezoidal speed
    profile along the whole polyline (a tool's straight line found by inverse kinematics every few
    millimetres), no joint above its limits on any piece. ``rows`` gets one count."""
    points = np.asarray(waypoints, dtype=np.float64)
    deltas = np.diff(points, axis=0)
    vmax = np.asarray(velocity_limits, dtype=np.float64)
    # Path parameter u: the time each piece takes at full speed of its slowest joint.
    pieces = np.max(np.abs(deltas) / vmax, axis=1) if len(deltas) else np.zeros(0)
    if not len(pieces) or float(pieces.sum()) <= 1e-12:
        last = points[-1][None, :]
        return last, np.zeros_like(last)
    knots = np.concatenate([[0.0], np.cumsum(pieces)])
    length = float(knots[-1])
    keep = pieces > 1e-15
    slopes = deltas[keep] / pieces[keep, None]  # dq/du on each piece: |slope| ≤ vmax, so u̇ ≤ 1
    sd = 1.0
    sdd = float(np.min(acceleration / np.maximum(np.abs(slopes), 1e-12)))
    if sd * sd / sdd >= length:  # triangular profile
        ramp = math.sqrt(length / sdd)
        sd = sdd * ramp
        total = 2.0 * ramp
    else:
        ramp = sd / sdd
        total = ramp + length / sd
    steps = max(1, math.ceil(total / dt))
    t = np.arange(1, steps + 1, dtype=np.float64) * (total / steps)
    u = np.where(
        t < ramp,
        0.5 * sdd * t * t,
        np.where(t > total - ramp, length - 0.5 * sdd * (total - t) ** 2, 0.5 * sdd * ramp * ramp + sd * (t - ramp)),
    )
    u = np.clip(u, 0.0, length)
    speed = np.where(t < ramp, sdd * t, np.where(t > total - ramp, sdd * (total - t), sd))
    q = np.column_stack([np.interp(u, knots, points[:, j]) for j in range(points.shape[1])])
    piece = np.clip(np.searchsorted(knots, u, side="right") - 1, 0, len(deltas) - 1)
    rate = np.where(pieces[piece] > 1e-15, 1.0 / np.maximum(pieces[piece], 1e-15), 0.0)
    qd = deltas[piece] * (rate * speed)[:, None]
    q[-1] = points[-1]
    if rows is not None:
        rows.append(steps)
    return q, qd


@dataclass(frozen=True)
class MotionOutcome:
    """How one motion in physics went.

    :ivar status: done, slipped or not following.
    :ivar message: what happened, with figures.
    :ivar steps: physics steps taken.
    :ivar tracking_error: largest |q − q_ref| [rad] seen.
    :ivar saturated_steps: steps in which some joint's torque was at its effort limit.
    :ivar saturated_joint: the joint saturated most often ('' if none).
    :ivar peak_torque_ratio: largest |τ|/effort limit over joints and steps.
    """

    status: MotionStatus
    message: str = ""
    steps: int = 0
    tracking_error: float = 0.0
    saturated_steps: int = 0
    saturated_joint: str = ""
    peak_torque_ratio: float = 0.0


def follow(
    cell: Workcell,
    waypoints: Sequence[Sequence[float]],
    recorder: Recorder,
    settings: MotionSettings,
    *,
    speed_scale: float | None = None,
    label: str = "path",
    through: bool = False,
    stop: Callable[[], bool] | None = None,
) -> MotionOutcome:
    """Drive the arm along ``waypoints`` [rad] in physics, then hold the last one until it arrives.

    ``through``: one motion through every waypoint without stopping (:func:`time_parameterize_through`),
    else rest to rest between waypoints. ``stop``, called after every step, ends the motion there when it
    returns True (a guarded move: the lowering stops when the held object touches its support).

    Ends early when a held object slips in the hand or the arm falls more than
    ``tracking_tolerance`` behind its reference. Each segment is marked in the
    recorder with ``label`` (the wait for arrival belongs to the last one).
    """
    arm, scene = cell.arm, cell.scene
    c = scene.client
    scale = settings.speed_scale if speed_scale is None else speed_scale
    limits = [v * scale for v in arm.limits.velocity]
    counts: list[int] = []
    timing = time_parameterize_through if through and len(waypoints) > 2 else time_parameterize
    q_ref, qd_ref = timing(waypoints, limits, settings.acceleration, scene.timestep, counts)
    starts = set(itertools.accumulate([0, *counts[:-1]]))
    if not counts:
        recorder.mark(label)
    effort = np.array(arm.limits.effort)
    goal = np.asarray(waypoints[-1], dtype=np.float64)
    zero = [0.0] * ARM_JOINTS
    saturated = np.zeros(ARM_JOINTS, dtype=np.int64)
    saturated_steps = 0
    worst_error = 0.0
    peak = 0.0
    steps = 0
    began = time.process_time()
    total = len(q_ref) + settings.hold_steps
    for k in range(total):
        if k in starts:
            recorder.mark(label)
        holding = k >= len(q_ref)
        target = goal.tolist() if holding else q_ref[k].tolist()
        cell.command_arm(target, zero if holding else qd_ref[k].tolist())
        pybullet.stepSimulation(physicsClientId=c)
        scene.steps += 1
        steps += 1
        q, _, tau = recorder.log(cell, target)
        ratio = np.abs(np.array(tau)) / effort
        peak = max(peak, float(ratio.max()))
        over = ratio >= settings.saturation
        if over.any():
            saturated_steps += 1
            saturated += over
        error = float(np.abs(np.array(q) - np.array(target)).max())
        worst_error = max(worst_error, error)
        if stop is not None and not holding and stop():
            break
        if cell.held is not None:
            distance, angle = cell.drift()
            if distance > settings.slip_distance or angle > settings.slip_angle:
                recorder.physics_time += time.process_time() - began
                return MotionOutcome(
                    MotionStatus.SLIPPED,
                    f"{cell.held.body!r} slipped {distance * 1000:.0f} mm / {math.degrees(angle):.0f}° in the hand "
                    f"after {steps * scene.timestep:.2f} s of the motion",
                    steps,
                    worst_error,
                    saturated_steps,
                    _most(arm.limits.names, saturated),
                    peak,
                )
        if error > settings.tracking_tolerance:
            recorder.physics_time += time.process_time() - began
            joint = int(np.argmax(np.abs(np.array(q) - np.array(target))))
            return MotionOutcome(
                MotionStatus.NOT_FOLLOWING,
                f"{arm.limits.names[joint]} fell {error:.2f} rad behind its reference after "
                f"{steps * scene.timestep:.2f} s",
                steps,
                worst_error,
                saturated_steps,
                _most(arm.limits.names, saturated),
                peak,
            )
        if holding and float(np.abs(np.array(q) - goal).max()) < settings.arrival_tolerance:
            break
    recorder.physics_time += time.process_time() - began
    return MotionOutcome(
        MotionStatus.DONE,
        "",
        steps,
        worst_error,
        saturated_steps,
        _most(arm.limits.names, saturated),
        peak,
    )


def _most(names: Sequence[str], counts: npt.NDArray[np.int64]) -> str:
    return names[int(np.argmax(counts))] if counts.any() else ""


def move_fingers(
    cell: Workcell,
    opening: float,
    recorder: Recorder,
    *,
    force: float | None = None,
    max_steps: int = 240,
    still_steps: int = 12,
    label: str = "fingers",
) -> tuple[float, float]:
    """Drive both fingers towards ``opening`` [m each] (force [N] each: the cell's finger force),
    holding the arm at its last reference, until they arrive or stall; returns the finger openings reached [m]."""
    arm, scene = cell.arm, cell.scene
    c = scene.client
    recorder.mark(label)
    target = min(max(opening, 0.0), arm.finger_travel)
    hold = recorder.last_reference(cell)
    cell.command_fingers(target, force)
    began = time.process_time()
    last = arm.finger_positions()
    still = 0
    for _ in range(max_steps):
        cell.command_arm(hold)
        pybullet.stepSimulation(physicsClientId=c)
        scene.steps += 1
        recorder.log(cell, hold)
        now = arm.finger_positions()
        moved = max(abs(a - b) for a, b in zip(now, last, strict=True))
        last = now
        if all(abs(f - target) < 5e-4 for f in now):
            break
        still = still + 1 if moved < 1e-5 else 0
        if still >= still_steps:
            break
    recorder.physics_time += time.process_time() - began
    return last


@dataclass(frozen=True)
class SettleOutcome:
    """Whether the world came to rest.

    :ivar at_rest: every dynamic body slower than the thresholds for the required steps.
    :ivar steps: physics steps taken.
    :ivar fastest: the fastest body at the end ('' when none moves).
    :ivar speed: its linear speed [m/s].
    """

    at_rest: bool
    steps: int
    fastest: str = ""
    speed: float = 0.0


def settle(
    cell: Workcell,
    recorder: Recorder,
    *,
    max_steps: int = 720,
    linear: float = 5e-3,
    angular: float = 5e-2,
    quiet_steps: int = 24,
    window: int = 60,
    still: tuple[float, float] = (1e-3, math.radians(1.0)),
) -> SettleOutcome:
    """Step, the arm holding still, until every dynamic body moves slower than ``linear`` [m/s] and
    ``angular`` [rad/s] for ``quiet_steps`` steps in a row, or stays within ``still`` (1 mm, 1°) of where it
    was ``window`` steps before (a disc rocking on a peg's tip by a fraction of a degree), or ``max_steps``
    have passed."""
    scene = cell.scene
    c = scene.client
    recorder.mark("settle")
    hold = recorder.last_reference(cell)
    names = scene.dynamic_names
    quiet = 0
    fastest, speed = "", 0.0
    began = time.process_time()
    steps = 0
    marks = {name: scene.pose(name) for name in names}
    for _ in range(max_steps):
        cell.command_arm(hold)
        pybullet.stepSimulation(physicsClientId=c)
        scene.steps += 1
        steps += 1
        recorder.log(cell, hold)
        moving = False
        fastest, speed = "", 0.0
        for name in names:
            v, w = scene.velocity(name)
            lin, ang = math.hypot(*v), math.hypot(*w)
            if lin > speed:
                fastest, speed = name, lin
            if lin > linear or ang > angular:
                moving = True
        quiet = 0 if moving else quiet + 1
        steady = False
        if steps % window == 0:
            now = {name: scene.pose(name) for name in names}
            steady = all(d <= still[0] and a <= still[1] for d, a in (now[n].distance(marks[n]) for n in names))
            marks = now
        if quiet >= quiet_steps or steady:
            recorder.physics_time += time.process_time() - began
            return SettleOutcome(True, steps, fastest if speed > 0 else "", speed)
    recorder.physics_time += time.process_time() - began
    return SettleOutcome(False, steps, fastest, speed)
