"""Pick and place, planned with IK and OMPL, then played out in physics.

:func:`pick` — for grasp candidates drawn from the seed: IK for the
pre-grasp, grasp and lift poses, a transit path to the pre-grasp; then in
physics: transit, approach, close the fingers (both must touch the object),
attach it to the hand with a constraint whose force limit is the grip's,
lift, and check that the object rose with the hand without slipping.

:func:`place` — for placements drawn from the seed inside the target: IK for
the pre-place, place and retreat poses, a transfer path carrying the object;
then in physics: transfer, lower, open the fingers, release, retreat,
settle, and check that the object rests inside the target, upright.

Planning runs inside a snapshot of the world (collision queries teleport the
arm), which is restored before anything is played out, so the physics never
sees the queries. A failure before play-out (no grasp fits, no IK solution,
no path) leaves the world as it was; a failure in physics (slip, drop, the
arm unable to follow) leaves it as physics left it.

Both return a :class:`Result`; they raise only for requests that make no
sense (picking while holding or picking a static body, placing what is not
held). Candidates are tried in order and the first one whose IK and paths
are all found is played out: there is no second attempt after a failure in
physics.
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from enum import StrEnum
from typing import ClassVar

import numpy as np
from physplan.errors import PlanningError

from physplan_pybullet.arm.arm import IkSolution
from physplan_pybullet.arm.collisions import Attachment, CollisionChecker
from physplan_pybullet.arm.grasps import Grasp, GraspFamily, sample_grasps, top_grasps
from physplan_pybullet.arm.paths import PathBudget, PathResult, PathStatus, first_collision, plan_path, segment_states
from physplan_pybullet.arm.playout import (
    JointTrajectory,
    MotionOutcome,
    MotionSettings,
    MotionStatus,
    Recorder,
    follow,
    move_fingers,
    settle,
)
from physplan_pybullet.arm.poses import Pose, Vector, quaternion_about
from physplan_pybullet.arm.workcell import Workcell
from physplan_pybullet.engine import pybullet

__all__ = [
    "Budget",
    "Counts",
    "Region",
    "Result",
    "Status",
    "Surface",
    "TaskSettings",
    "Timing",
    "pick",
    "place",
]

_FINGER_PAD = 0.004
"""A finger's inner face lies this far [m] inside its joint position (measured on the URDF's meshes)."""


class Status(StrEnum):
    """How a pick or place ended."""

    SOLVED = "solved"
    NO_GRASP = "no-grasp"
    """No grasp of the family fits between the fingers."""
    NO_PLACEMENT = "no-placement"
    """No spot in the target has a support under the object."""
    NO_IK = "no-ik"
    NO_PATH = "no-path"
    MISSED_GRASP = "missed-grasp"
    """The fingers closed without both touching the object."""
    NOT_FOLLOWING = "not-following"
    """The arm fell behind its path in physics (blocked, or overloaded within the grip's limit)."""
    SLIPPED = "slipped"
    TOO_HEAVY = "too-heavy"
    """Physics failed and the payload exceeds the grip's force limit or a joint's effort limit."""
    DROPPED = "dropped"
    TOPPLED = "toppled"
    MISSED = "missed"
    """The object came to rest upright but outside the target."""
    NOT_SETTLED = "not-settled"


@dataclass(frozen=True)
class Region:
    """An axis-aligned box in world coordinates [m]; a placed object's centre of mass must end inside it."""

    low: Vector
    high: Vector

    def __post_init__(self) -> None:
        if not all(lo < hi for lo, hi in zip(self.low, self.high, strict=True)):
            raise PlanningError(f"region low {self.low!r} must be below high {self.high!r} on every axis [m]")

    def contains(self, point: Sequence[float]) -> bool:
        """Whether ``point`` [m] lies inside (boundary included)."""
        return all(lo <= p <= hi for p, lo, hi in zip(point, self.low, self.high, strict=True))


@dataclass(frozen=True)
class Surface:
    """The top of a scene body; a placed object must rest on it with its centre of mass above ``extent``.

    :ivar body: the supporting body's name.
    :ivar extent: (x_min, x_max, y_min, y_max) [m] in world coordinates; None: the body's bounding box.
    :ivar point: where the object's centre of mass goes [m], world coordinates, when the placement is a
        single point (a disc on a peg: its socket goes over the peg, which a ray from above cannot tell);
        None: sampled inside ``extent``, resting on what a ray down finds.
    """

    body: str
    extent: tuple[float, float, float, float] | None = None
    point: Vector | None = None


@dataclass(frozen=True)
class Budget:
    """What one pick or place may spend (counts, never seconds).

    :ivar candidates: grasps (pick) or placements (place) tried before giving up.
    :ivar ik_restarts: random restarts per IK call after its seeded first attempt.
    :ivar path: the budget of each path query.
    :ivar planner: OMPL planner of the path queries (``rrtconnect`` or ``bitstar``).
    """

    candidates: int = 8
    ik_restarts: int = 8
    path: PathBudget = field(default_factory=PathBudget)
    planner: str = "rrtconnect"


@dataclass(frozen=True)
class TaskSettings:
    """Geometry and tolerances of pick and place.

    :ivar margin: clearance [m] every planned configuration keeps from obstacles.
    :ivar lift: how high [m] a pick lifts the object.
    :ivar lower: how high [m] above its resting place the object arrives before it is lowered (half or a
        quarter of it where the scene leaves no room, the retreat likewise; where no height does, it comes
        in sideways at the place's height: a tower under a low ceiling).
    :ivar drop: gap [m] between the object and its support when it is released.
    :ivar place_clearance: room [m] kept around the object's footprint when placements are sampled,
        where the target is wide enough (the fingers stick out beyond the object).
    :ivar finger_room: how far [m] each finger opens beyond the object's side for approach and release
        (less than full travel, so the fingers fit between neighbours and walls).
    :ivar approach_speed: fraction of the velocity limits for the approach, lift, lower and retreat.
    :ivar upright_tolerance: tilt [rad] of the object's up axis beyond which it counts as toppled.
    :ivar coarse_resolution: OMPL's checking resolution [rad].
    :ivar fine_resolution: the re-check resolution of every path [rad].
    :ivar settle_steps: most physics steps waiting for the world to come to rest (5 s: a disc released on
        its peg rocks at 0.07 rad/s for 3 s before it is still).
    :ivar line_step: how far apart [m] the tool's straight lines (approach, lift, lowering, retreat) are
        solved by inverse kinematics.
    :ivar line_jump: the most [rad] a joint may turn between two points of a straight line beyond its share
        of the whole (more is a jump to another arm posture).
    :ivar regrasps: how many times a pick whose fingers closed on nothing backs out and plans again from
        where the object is then.
    :ivar align_below: sideways offset [m] of a held object over its spot below which a place lowers it
        as planned; above it, the lowering is moved by the offset first.
    :ivar align_within: the largest offset [m] a place corrects (a larger one lowers as planned).
    :ivar motion: how paths are timed and followed.
    """

    margin: float = 0.01
    lift: float = 0.10
    lower: float = 0.08
    drop: float = 0.005
    place_clearance: float = 0.035
    finger_room: float = 0.015
    approach_speed: float = 0.2
    upright_tolerance: float = math.radians(10.0)
    coarse_resolution: float = 0.05
    fine_resolution: float = 0.01
    settle_steps: int = 1200
    regrasps: int = 1
    line_step: float = 0.005
    line_jump: float = 0.05
    align_below: float = 0.0015
    align_within: float = 0.02
    motion: MotionSettings = field(default_factory=MotionSettings)


@dataclass(frozen=True)
class Counts:
    """Work done by one pick or place.

    :ivar candidates: grasps or placements tried.
    :ivar ik_calls: inverse-kinematics calls.
    :ivar ik_attempts: IK starts over all calls.
    :ivar path_queries: path queries (straight lines included).
    :ivar planner_calls: OMPL solve calls.
    :ivar collision_checks: configurations collision-checked, over all checkers.
    :ivar physics_steps: physics steps played.
    """

    candidates: int = 0
    ik_calls: int = 0
    ik_attempts: int = 0
    path_queries: int = 0
    planner_calls: int = 0
    collision_checks: int = 0
    physics_steps: int = 0


@dataclass(frozen=True)
class Timing:
    """Where the time went [s], measured, never a limit.

    Process CPU time (``time.process_time``), which a busy machine does not
    inflate the way it inflates wall time; :attr:`wall` is the call's wall time.

    :ivar ik: inverse kinematics (its collision checks included).
    :ivar planning: path planning: straight-line checks, OMPL and the fine re-checks.
    :ivar simplification: shortcutting paths.
    :ivar physics: stepping the simulation and logging it.
    :ivar total: the whole call (also the approach and lift line checks, grasp sampling, snapshots).
    :ivar wall: the whole call's wall time.
    """

    ik: float = 0.0
    planning: float = 0.0
    simplification: float = 0.0
    physics: float = 0.0
    total: float = 0.0
    wall: float = 0.0


@dataclass(frozen=True)
class Result:
    """The outcome of a pick or place.

    :ivar status: solved, or the first failure.
    :ivar message: what happened, with figures.
    :ivar trajectory: the joint trajectory played in physics (empty when nothing was played).
    :ivar work: mechanical work of the joints Σ|τ·q̇|·Δt [J] over :attr:`trajectory`.
    :ivar lift_work: m·g·Δz of the object [J] (Δz: its centre of mass, end minus start; negative when lowered).
    :ivar object_pose: the object's link-frame pose at the end.
    :ivar grasp: the grasp used (pick) or held (place).
    :ivar placement: the planned resting pose of the object (place).
    :ivar path: the planned transit (pick) or transfer (place) waypoints [rad], empty when none was found;
        approach, lift, lowering and retreat are straight lines checked on their own.
    :ivar counts: what was spent.
    :ivar timing: where the time went.
    """

    status: Status
    message: str
    trajectory: JointTrajectory
    work: float
    lift_work: float
    object_pose: Pose
    grasp: Grasp | None
    placement: Pose | None
    path: tuple[tuple[float, ...], ...]
    counts: Counts
    timing: Timing

    @property
    def solved(self) -> bool:
        """Whether the task succeeded."""
        return self.status is Status.SOLVED


class _Run:
    """One task call: the cell, the object, the recorder of its play-out, its counters and clocks."""

    def __init__(self, cell: Workcell, body: str, observer: Callable[[Workcell], None] | None = None) -> None:
        self.cell = cell
        self.body = body
        self.recorder = Recorder(cell.scene.timestep, observer)
        self.start_com_z = cell.scene.com_pose(body).position[2]
        self.began = time.process_time()
        self.began_wall = time.perf_counter()
        self.planned: tuple[tuple[float, ...], ...] = ()
        self.candidates = 0
        self.ik_calls = 0
        self.ik_attempts = 0
        self.path_queries = 0
        self.planner_calls = 0
        self.ik_time = 0.0
        self.planning_time = 0.0
        self.simplification_time = 0.0
        self.checkers: list[CollisionChecker] = []

    def checker(self, checker: CollisionChecker) -> CollisionChecker:
        self.checkers.append(checker)
        return checker

    def ik(self, solution: IkSolution, began: float) -> IkSolution:
        self.ik_calls += 1
        self.ik_attempts += solution.attempts
        self.ik_time += time.process_time() - began
        return solution

    def path(self, result: PathResult) -> PathResult:
        self.path_queries += 1
        self.planner_calls += result.planner_calls
        self.planning_time += result.planning_time
        self.simplification_time += result.simplification_time
        return result

    def finish(
        self,
        status: Status,
        message: str,
        *,
        grasp: Grasp | None = None,
        placement: Pose | None = None,
    ) -> Result:
        cell, body, recorder = self.cell, self.body, self.recorder
        trajectory = recorder.trajectory()
        end_com_z = cell.scene.com_pose(body).position[2]
        lift_work = cell.scene.mass(body) * cell.scene.gravity * (end_com_z - self.start_com_z)
        return Result(
            status=status,
            message=message,
            trajectory=trajectory,
            work=trajectory.work,
            lift_work=lift_work,
            object_pose=cell.scene.pose(body),
            grasp=grasp,
            placement=placement,
            path=self.planned,
            counts=Counts(
                candidates=self.candidates,
                ik_calls=self.ik_calls,
                ik_attempts=self.ik_attempts,
                path_queries=self.path_queries,
                planner_calls=self.planner_calls,
                collision_checks=sum(c.checks for c in self.checkers),
                physics_steps=trajectory.steps,
            ),
            timing=Timing(
                ik=self.ik_time,
                planning=self.planning_time,
                simplification=self.simplification_time,
                physics=recorder.physics_time,
                total=time.process_time() - self.began,
                wall=time.perf_counter() - self.began_wall,
            ),
        )


@dataclass(frozen=True)
class _Plan:
    """The configurations and paths of one pick or place, found before anything is played out."""

    transit: tuple[tuple[float, ...], ...]
    near: tuple[float, ...]  # pre-grasp / pre-place
    at: tuple[float, ...]  # grasp / place
    away: tuple[float, ...]  # lift / retreat
    grasp: Grasp
    placement: Pose | None = None
    supports: tuple[str, ...] = ()
    opening: float = 0.0  # finger opening [m] for the approach (pick) or after release (place)
    inward: tuple[tuple[float, ...], ...] = ()  # near → at along the tool's straight line
    outward: tuple[tuple[float, ...], ...] = ()  # at → away along the tool's straight line
    rise: float = 0.0  # how high [m] over the placement the pre-place is (place)
    side: tuple[float, float] = (0.0, 0.0)  # how far [m] beside the placement it is, in x and y (place)


class _Failures:
    """The furthest a candidate got, to name the failure when all of them fail."""

    _RANK: ClassVar[dict[Status, int]] = {Status.NO_IK: 0, Status.NO_PATH: 1}

    def __init__(self) -> None:
        self.status = Status.NO_IK
        self.reasons: list[str] = []

    def add(self, status: Status, reason: str) -> None:
        if self._RANK[status] > self._RANK[self.status]:
            self.status = status
        self.reasons.append(reason)

    def message(self, what: str, tried: int) -> str:
        shown = "; ".join(dict.fromkeys(self.reasons[:4]))
        return f"none of {tried} {what} worked: {shown}" if shown else f"no {what} to try"


def _support_bodies(cell: Workcell, body: str, within: float = 2e-3) -> tuple[str, ...]:
    """Scene bodies within ``within`` [m] of ``body`` now (what it rests on or leans against).

    Measured by distance, not by Bullet's contact points, which exist only after a step.
    """
    scene = cell.scene
    uid = scene.body_id(body)
    names = [
        name
        for name in scene.names
        if name != body and pybullet.getClosestPoints(uid, scene.body_id(name), within, physicsClientId=scene.client)
    ]
    return tuple(names)


def _tool_line(
    cell: Workcell, a: Sequence[float], b: Sequence[float], rng: np.random.Generator, settings: TaskSettings
) -> tuple[tuple[float, ...], ...] | None:
    """Joint waypoints from ``a`` to ``b`` whose tool frame keeps to the straight line between its poses at
    ``a`` and ``b``: inverse kinematics every :attr:`TaskSettings.line_step`, each from the one before
    (a lift goes straight up the peg, a lowering straight down over it). None where a point has no
    solution close to the one before. Moves the arm: call inside a snapshot."""
    arm = cell.arm
    arm.set_configuration(a)
    pa = arm.tool_pose()
    arm.set_configuration(b)
    pb = arm.tool_pose()
    count = max(1, math.ceil(math.dist(pa.position, pb.position) / settings.line_step))
    qa, qb = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    turn = (
        np.asarray(pb.orientation)
        if float(np.dot(pa.orientation, pb.orientation)) >= 0
        else -np.asarray(pb.orientation)
    )
    line: list[tuple[float, ...]] = [tuple(float(v) for v in a)]
    q = line[0]
    for k in range(1, count):
        f = k / count
        position = [pa.position[i] + f * (pb.position[i] - pa.position[i]) for i in range(3)]
        orientation = ((1 - f) * np.asarray(pa.orientation) + f * turn).tolist()
        solution = arm.inverse_kinematics(Pose.of(position, orientation), rng, start=q, restarts=0)
        if solution.q is None:
            return None
        jump = float(np.abs(np.asarray(solution.q) - np.asarray(q)).max())
        if jump > settings.line_jump + float(np.abs(qb - qa).max()) / count:
            return None
        q = solution.q
        line.append(q)
    # The end too must follow on (an IK solution of another arm posture is no straight line to it).
    if float(np.abs(qb - np.asarray(q)).max()) > settings.line_jump + float(np.abs(qb - qa).max()) / count:
        return None
    line.append(tuple(float(v) for v in b))
    return tuple(line)


def _line_ok(  # noqa: PLR0917  (the cell, the checker, the ends, the draws, the settings)
    cell: Workcell,
    checker: CollisionChecker,
    a: Sequence[float],
    b: Sequence[float],
    rng: np.random.Generator,
    settings: TaskSettings,
) -> tuple[tuple[tuple[float, ...], ...], str]:
    """The tool's straight line a→b as joint waypoints (:func:`_tool_line`) and '' when it is free at the
    fine resolution; () and why not otherwise."""
    line = _tool_line(cell, a, b, rng, settings)
    if line is None:
        return (), "no inverse kinematics keeps the tool on the straight line"
    if first_collision(checker, line, settings.fine_resolution) is not None:
        reasons = (
            checker.collision(q)
            for p, r in itertools.pairwise(line)
            for q in segment_states(p, r, settings.fine_resolution).tolist()
        )
        return (), f"the straight line collides ({next((r for r in reasons if r), 'between checks')})"
    return line, ""


def _ik(
    run: _Run,
    target: Pose,
    *,
    rng: np.random.Generator,
    start: Sequence[float],
    restarts: int,
    checker: CollisionChecker,
) -> IkSolution:
    began = time.process_time()
    solution = run.cell.arm.inverse_kinematics(target, rng, start=start, restarts=restarts, accept=checker.collision)
    return run.ik(solution, began)


def pick(
    cell: Workcell,
    body: str,
    grasp_family: GraspFamily | Sequence[GraspFamily] | None = None,
    seed: int = 0,
    budget: Budget | None = None,
    *,
    settings: TaskSettings | None = None,
    observer: Callable[[Workcell], None] | None = None,
) -> Result:
    """Pick ``body`` up with a grasp of ``grasp_family`` (top grasps of its shape when None).

    The seed drives every random choice (grasps, IK restarts, planners): the
    same call on the same world gives the same result. ``observer`` is called
    with the cell after every physics step played out.

    :raises PlanningError: when the hand already holds something or ``body`` is static.
    """
    budget = budget or Budget()
    settings = settings or TaskSettings()
    if cell.held is not None:
        raise PlanningError(f"cannot pick {body!r}: the hand already holds {cell.held.body!r}")
    scene, arm = cell.scene, cell.arm
    if scene.spec(body).is_static:
        raise PlanningError(f"cannot pick {body!r}: it is static (mass 0)")
    run = _Run(cell, body, observer)
    rng = np.random.default_rng(seed)
    start_pose = scene.pose(body)
    opening = 2.0 * (arm.finger_travel - _FINGER_PAD)
    if grasp_family is None:
        try:
            families: Sequence[GraspFamily] = top_grasps(scene.spec(body).shape, max_width=opening)
        except PlanningError as exc:
            return run.finish(Status.NO_GRASP, str(exc))
    else:
        families = [grasp_family] if isinstance(grasp_family, GraspFamily) else list(grasp_family)
    families = [f for f in families if f.width is None or f.width <= opening]
    if not families:
        return run.finish(
            Status.NO_GRASP, f"no grasp of {body!r} fits between the fingers (they open {opening * 1000:.0f} mm)"
        )
    candidates = sample_grasps(families, rng, budget.candidates)

    recorder, motion = run.recorder, settings.motion
    for attempt in range(1 + settings.regrasps):
        snapshot = cell.save()
        try:
            plan, failures = _plan_pick(
                run, object_pose=start_pose, candidates=candidates, rng=rng, budget=budget, settings=settings
            )
            payload = _payload(cell, body, plan.away, plan.grasp) if plan is not None else None
        finally:
            cell.restore(snapshot)
            scene.forget(snapshot.scene)
        if plan is None:
            return run.finish(failures.status, failures.message("grasps", run.candidates))

        grasp = plan.grasp
        run.planned = (*run.planned, *plan.transit)
        if max(abs(f - plan.opening) for f in arm.finger_positions()) > 1e-3:
            move_fingers(cell, plan.opening, recorder, label="open")
        outcome = follow(cell, plan.transit, recorder, motion, label="transit")
        if outcome.status is not MotionStatus.DONE:
            return run.finish(Status.NOT_FOLLOWING, f"transit: {outcome.message}", grasp=grasp)
        outcome = follow(
            cell, plan.inward, recorder, motion, speed_scale=settings.approach_speed, label="approach", through=True
        )
        if outcome.status is not MotionStatus.DONE:
            return run.finish(Status.NOT_FOLLOWING, f"approach: {outcome.message}", grasp=grasp)
        reached = move_fingers(cell, 0.0, recorder, label="close")
        touching = {point[4] for point in scene.contacts(body, arm.uid) if point[8] < 1e-3}
        if set(arm.finger_links) <= touching:
            break
        missed = f"the fingers closed to {2 * min(reached) * 1000:.0f} mm without both touching {body!r}"
        if attempt == settings.regrasps:
            return run.finish(Status.MISSED_GRASP, missed, grasp=grasp)
        # The object moved while the hand came down (a disc rattling in its stack): open, back out along the
        # approach and plan again from where the object is now.
        move_fingers(cell, plan.opening, recorder, label="open")
        back = tuple(reversed(plan.inward))
        outcome = follow(cell, back, recorder, motion, speed_scale=settings.approach_speed, label="back", through=True)
        if outcome.status is not MotionStatus.DONE:
            return run.finish(Status.MISSED_GRASP, f"{missed}; backing out: {outcome.message}", grasp=grasp)
        start_pose = scene.pose(body)
    assert plan is not None  # the loop ends with a grasp or returns
    cell.attach(body, grasp, up=_up_in_object(start_pose), picked_from=start_pose)
    _hold_fingers(cell)
    z_before = scene.pose(body).position[2]
    outcome = follow(
        cell, plan.outward, recorder, motion, speed_scale=settings.approach_speed, label="lift", through=True
    )
    if outcome.status is not MotionStatus.DONE:
        return _failed_carry(run, outcome, payload, "lift", grasp=grasp)
    risen = scene.pose(body).position[2] - z_before
    distance, angle = cell.drift()
    if risen < 0.8 * settings.lift or distance > motion.slip_distance or angle > motion.slip_angle:
        outcome = MotionOutcome(
            MotionStatus.SLIPPED,
            f"{body!r} rose {risen * 1000:.0f} mm of {settings.lift * 1000:.0f} mm and drifted "
            f"{distance * 1000:.0f} mm / {math.degrees(angle):.0f}° in the hand",
        )
        return _failed_carry(run, outcome, payload, "lift", grasp=grasp)
    return run.finish(
        Status.SOLVED,
        f"picked {body!r} with {grasp.family} grasp at {math.degrees(grasp.angle):.0f}°; lifted {risen * 1000:.0f} mm",
        grasp=grasp,
    )


def _up_in_object(pose: Pose) -> Vector:
    """The world's up direction in the frame of an object at ``pose``."""
    return pose.inverse().rotate((0.0, 0.0, 1.0))


def _hold_fingers(cell: Workcell) -> None:
    """Keep the fingers where they are (they no longer touch the held object, which they would close through)."""
    cell.command_fingers(max(cell.arm.finger_positions()))


def _plan_pick(
    run: _Run,
    *,
    object_pose: Pose,
    candidates: Sequence[Grasp],
    rng: np.random.Generator,
    budget: Budget,
    settings: TaskSettings,
) -> tuple[_Plan | None, _Failures]:
    cell, body = run.cell, run.body
    arm = cell.arm
    failures = _Failures()
    start = arm.configuration()
    # What the object touches or comes within the clearance margin of where it sits (its support, a
    # peg in its socket, the disc under that): the lift, straight up, may pass them closer than the margin.
    supports = _support_bodies(cell, body, within=settings.margin + 1e-3)
    checkers: dict[float, tuple[CollisionChecker, CollisionChecker]] = {}
    for grasp in candidates:
        run.candidates += 1
        label = f"{grasp.family} {math.degrees(grasp.angle):.0f}°"
        opening = _opening(cell, grasp, settings)
        open_fingers = (opening, opening)
        if opening not in checkers:
            checkers[opening] = (
                run.checker(CollisionChecker(arm, margin=settings.margin, fingers=open_fingers)),
                run.checker(CollisionChecker(arm, margin=settings.margin, touch=(body,), fingers=open_fingers)),
            )
        transit, approach = checkers[opening]
        lifting = run.checker(
            CollisionChecker(
                arm,
                margin=settings.margin,
                attached=Attachment(body, grasp.object_in_tool),
                attached_ignore=supports,
                fingers=open_fingers,
            )
        )
        tool = grasp.tool_pose(object_pose)
        near = _ik(
            run, grasp.pregrasp_pose(object_pose), rng=rng, start=start, restarts=budget.ik_restarts, checker=transit
        )
        if near.q is None:
            failures.add(Status.NO_IK, f"{label}: pre-grasp {near.reason}")
            continue
        at = _ik(run, tool, rng=rng, start=near.q, restarts=2, checker=approach)
        if at.q is None:
            failures.add(Status.NO_IK, f"{label}: grasp {at.reason}")
            continue
        inward, why = _line_ok(cell, approach, near.q, at.q, rng, settings)
        if why:
            failures.add(Status.NO_IK, f"{label}: {why}")
            continue
        lifted = tool.translated((0.0, 0.0, settings.lift))
        away = _ik(run, lifted, rng=rng, start=at.q, restarts=2, checker=lifting)
        if away.q is None:
            failures.add(Status.NO_IK, f"{label}: lift {away.reason}")
            continue
        outward, why = _line_ok(cell, lifting, at.q, away.q, rng, settings)
        if why:
            failures.add(Status.NO_IK, f"{label}: lift: {why}")
            continue
        path = run.path(
            plan_path(
                transit,
                start,
                near.q,
                arm.limits,
                rng,
                planner=budget.planner,
                budget=budget.path,
                coarse_resolution=settings.coarse_resolution,
                fine_resolution=settings.fine_resolution,
            )
        )
        if path.status is not PathStatus.SOLVED:
            failures.add(Status.NO_PATH, f"{label}: transit {path.message}")
            continue
        plan = _Plan(path.waypoints, near.q, at.q, away.q, grasp, supports=supports, opening=opening)
        return replace(plan, inward=inward, outward=outward), failures
    return None, failures


def _opening(cell: Workcell, grasp: Grasp, settings: TaskSettings) -> float:
    """How far each finger opens [m] to approach or release an object held with ``grasp``."""
    travel = cell.arm.finger_travel
    if grasp.width is None:
        return travel
    return min(travel, grasp.width / 2.0 + _FINGER_PAD + settings.finger_room)


@dataclass(frozen=True)
class _Payload:
    """What carrying the object demands, against the arm's and the grip's limits."""

    mass: float
    weight: float
    grip_limit: float
    torques: tuple[float, ...]
    limits: tuple[float, ...]
    names: tuple[str, ...]

    @property
    def too_heavy(self) -> bool:
        return self.weight > self.grip_limit or any(
            abs(t) > lim for t, lim in zip(self.torques, self.limits, strict=True)
        )

    def describe(self) -> str:
        parts = []
        if self.weight > self.grip_limit:
            parts.append(f"its weight {self.weight:.0f} N exceeds the grip's force limit of {self.grip_limit:.0f} N")
        ratios = [abs(t) / lim for t, lim in zip(self.torques, self.limits, strict=True)]
        over = [k for k in np.argsort(ratios)[::-1].tolist() if ratios[k] > 1.0]
        if over:
            needs = ", ".join(
                f"{abs(self.torques[k]):.1f} N·m at {self.names[k]} (effort limit {self.limits[k]:.0f} N·m)"
                for k in over
            )
            parts.append(f"holding it at the lift pose needs {needs}")
        else:
            k = int(np.argmax(ratios))
            parts.append(
                f"holding it at the lift pose needs {abs(self.torques[k]):.1f} N·m at {self.names[k]}, "
                f"within its effort limit of {self.limits[k]:.0f} N·m"
            )
        return f"payload {self.mass:g} kg: " + "; ".join(parts)


def _payload(cell: Workcell, body: str, q: Sequence[float], grasp: Grasp) -> _Payload:
    """Gravity torques of the arm holding ``body`` (with ``grasp``) still at ``q``; call inside a snapshot."""
    arm, scene = cell.arm, cell.scene
    arm.set_configuration(q)
    com = (arm.tool_pose() @ grasp.object_in_tool @ scene.com_offset(body)).position
    mass = scene.mass(body)
    torques = arm.gravity_torques(q, mass, com)
    return _Payload(
        mass=mass,
        weight=mass * scene.gravity,
        grip_limit=cell.grip_force_limit,
        torques=tuple(float(t) for t in torques),
        limits=arm.limits.effort,
        names=arm.limits.names,
    )


def _failed_carry(  # noqa: PLR0917  (what failed, why, and where)
    run: _Run,
    outcome: MotionOutcome,
    payload: _Payload | None,
    phase: str,
    grasp: Grasp | None = None,
    placement: Pose | None = None,
) -> Result:
    """The result of a carry that failed in physics: let go, let things settle, say why."""
    run.cell.detach()
    settle(run.cell, run.recorder, max_steps=240)
    saturation = ""
    if outcome.saturated_steps:
        saturation = (
            f"; {outcome.saturated_joint} at its torque limit in {outcome.saturated_steps} steps "
            f"(peak {outcome.peak_torque_ratio:.0%} of a limit)"
        )
    physics = f"{phase}: {outcome.message}{saturation}"
    if payload is not None and payload.too_heavy:
        status = Status.TOO_HEAVY
        message = f"{payload.describe()}; in physics, {physics}"
    else:
        status = Status.SLIPPED if outcome.status is MotionStatus.SLIPPED else Status.NOT_FOLLOWING
        message = physics if payload is None else f"{physics} ({payload.describe()})"
    return run.finish(status, message, grasp=grasp, placement=placement)


def place(
    cell: Workcell,
    body: str,
    target: Region | Surface,
    seed: int = 0,
    budget: Budget | None = None,
    *,
    settings: TaskSettings | None = None,
    observer: Callable[[Workcell], None] | None = None,
) -> Result:
    """Put the held ``body`` down inside ``target``, upright as it stood when picked, turned about the vertical.

    ``observer`` is called with the cell after every physics step played out.

    :raises PlanningError: when the hand does not hold ``body``.
    """
    budget = budget or Budget()
    settings = settings or TaskSettings()
    held = cell.held
    if held is None or held.body != body:
        holding = f"holds {held.body!r}" if held is not None else "is empty"
        raise PlanningError(f"cannot place {body!r}: the hand {holding}")
    run = _Run(cell, body, observer)
    rng = np.random.default_rng(seed)
    grasp = held.grasp

    snapshot = cell.save()
    try:
        plan, failures, empty = _plan_place(run, target=target, rng=rng, budget=budget, settings=settings)
        payload = _payload(cell, body, plan.near, grasp) if plan is not None else None
    finally:
        cell.restore(snapshot)
        cell.scene.forget(snapshot.scene)
    if plan is None:
        if empty:
            return run.finish(Status.NO_PLACEMENT, empty, grasp=grasp)
        return run.finish(failures.status, failures.message("placements", run.candidates), grasp=grasp)

    recorder, motion, placement = run.recorder, settings.motion, plan.placement
    run.planned = plan.transit
    outcome = follow(cell, plan.transit, recorder, motion, label="transfer")
    if outcome.status is not MotionStatus.DONE:
        return _failed_carry(run, outcome, payload, "transfer", grasp=grasp, placement=placement)
    lowering = _aligned(cell, body, plan, rng, settings)
    if lowering[0] != plan.near:
        outcome = follow(
            cell, [plan.near, lowering[0]], recorder, motion, speed_scale=settings.approach_speed, label="align"
        )
        if outcome.status is not MotionStatus.DONE:
            return _failed_carry(run, outcome, payload, "aligning", grasp=grasp, placement=placement)
    outcome = follow(
        cell,
        lowering,
        recorder,
        motion,
        speed_scale=settings.approach_speed,
        label="lower",
        through=True,
        stop=lambda: _touches_support(cell, body),
    )
    if outcome.status is not MotionStatus.DONE:
        return _failed_carry(run, outcome, payload, "lowering", grasp=grasp, placement=placement)
    # Open a little while the constraint still holds the object (the fingers pass through it),
    # so that no finger presses into it when collisions come back.
    move_fingers(cell, max(cell.arm.finger_positions()) + 0.003, recorder, max_steps=24, label="loosen")
    cell.detach()
    move_fingers(cell, plan.opening, recorder, label="release")
    outward = plan.outward
    now = np.asarray(cell.arm.configuration())
    if float(np.abs(now - np.asarray(lowering[-1])).max()) > 0.01:
        # The lowering stopped on contact, above its end: back up the same line (checked with the object
        # in the hand, so free without it).
        nearest = int(np.argmin([float(np.abs(now - np.asarray(q)).max()) for q in lowering]))
        outward = (tuple(float(v) for v in now), *reversed(lowering[: nearest + 1]))
    outcome = follow(
        cell, outward, recorder, motion, speed_scale=settings.approach_speed, label="retreat", through=True
    )
    if outcome.status is not MotionStatus.DONE:
        return run.finish(Status.NOT_FOLLOWING, f"retreat: {outcome.message}", grasp=grasp, placement=placement)
    rest = settle(cell, recorder, max_steps=settings.settle_steps)
    status, message = _check_placed(cell, body, target=target, up=held.up, plan=plan, settings=settings)
    if not rest.at_rest and status is Status.SOLVED:
        status = Status.NOT_SETTLED
        message = f"{rest.fastest!r} still moves at {rest.speed:.3f} m/s after {rest.steps} steps"
    return run.finish(status, message, grasp=grasp, placement=placement)


def _touches_support(cell: Workcell, body: str) -> bool:
    """Whether the held ``body`` touches anything but the arm (where the lowering stops: a disc whose
    socket meets the handle below it a few millimetres early is let go there, not pressed on)."""
    scene = cell.scene
    arm_uid = cell.arm.uid
    return any(
        point[2] != arm_uid and point[8] <= 1e-3
        for point in pybullet.getContactPoints(bodyA=scene.body_id(body), physicsClientId=scene.client)
    )


def _aligned(
    cell: Workcell, body: str, plan: _Plan, rng: np.random.Generator, settings: TaskSettings
) -> tuple[tuple[float, ...], ...]:
    """The lowering's waypoints moved sideways by how far the held object, at rest over its spot after the
    transfer, is from where the plan has it (its drift in the hand, the arm's tracking error under the
    load): a disc's socket has 10 mm of play over the handle below it. The plan's own when the object is
    within :attr:`TaskSettings.align_below` of it, or more than :attr:`TaskSettings.align_within` away, or
    no inverse kinematics keeps the moved line straight.

    The arm's joints are put back exactly as they were (positions and speeds): physics is not disturbed.
    """
    assert plan.placement is not None
    scene, arm = cell.scene, cell.arm
    c = scene.client
    above = plan.placement.translated((*plan.side, plan.rise))
    now = scene.pose(body).position
    dx, dy = above.position[0] - now[0], above.position[1] - now[1]
    if not settings.align_below <= math.hypot(dx, dy) <= settings.align_within:
        return plan.inward
    saved = [(s[0], s[1]) for s in pybullet.getJointStates(arm.uid, arm.movable, physicsClientId=c)]
    try:
        arm.set_configuration(plan.near)
        near = arm.inverse_kinematics(arm.tool_pose().translated((dx, dy, 0.0)), rng, start=plan.near, restarts=0)
        arm.set_configuration(plan.at)
        at = arm.inverse_kinematics(arm.tool_pose().translated((dx, dy, 0.0)), rng, start=plan.at, restarts=0)
        line = _tool_line(cell, near.q, at.q, rng, settings) if near.q is not None and at.q is not None else None
    finally:
        for joint, (q, qd) in zip(arm.movable, saved, strict=True):
            pybullet.resetJointState(arm.uid, joint, q, qd, physicsClientId=c)
    return line if line is not None else plan.inward


def _check_placed(
    cell: Workcell,
    body: str,
    *,
    target: Region | Surface,
    up: Vector,
    plan: _Plan,
    settings: TaskSettings,
) -> tuple[Status, str]:
    scene = cell.scene
    pose = scene.pose(body)
    com = scene.com_pose(body).position
    tilt = math.acos(max(-1.0, min(1.0, pose.rotate(up)[2])))
    placed = plan.placement
    assert placed is not None
    expected_com = (placed @ scene.com_offset(body)).position
    if com[2] < expected_com[2] - 0.05:
        return Status.DROPPED, (
            f"{body!r} ended {(expected_com[2] - com[2]) * 1000:.0f} mm below where it was put down"
        )
    if tilt > settings.upright_tolerance:
        return Status.TOPPLED, f"{body!r} ended tilted {math.degrees(tilt):.0f}° from upright"
    if isinstance(target, Region):
        if not target.contains(com):
            return Status.MISSED, f"{body!r} came to rest at {_fmt(com)}, outside the target region"
        where = "inside the target region"
    else:
        extent = _surface_extent(cell, target)
        on = any(scene.name_of(p[2]) == target.body or scene.name_of(p[1]) == target.body for p in scene.contacts(body))
        inside = extent[0] <= com[0] <= extent[1] and extent[2] <= com[1] <= extent[3]
        if not (on and inside):
            return Status.MISSED, f"{body!r} came to rest at {_fmt(com)}, not on {target.body!r} within its extent"
        where = f"on {target.body!r}"
    drift = math.dist(com[:2], expected_com[:2])
    return Status.SOLVED, (
        f"{body!r} at rest {where} at {_fmt(com)}, {drift * 1000:.0f} mm from the planned spot, "
        f"tilted {math.degrees(tilt):.1f}°"
    )


def _fmt(point: Sequence[float]) -> str:
    return "(" + ", ".join(f"{v:.3f}" for v in point) + ") m"


def _surface_extent(cell: Workcell, surface: Surface) -> tuple[float, float, float, float]:
    if surface.extent is not None:
        return surface.extent
    low, high = cell.scene.aabb(surface.body)
    return (low[0], high[0], low[1], high[1])


def _plan_place(
    run: _Run,
    *,
    target: Region | Surface,
    rng: np.random.Generator,
    budget: Budget,
    settings: TaskSettings,
) -> tuple[_Plan | None, _Failures, str]:
    """Placements and the motions to reach them; the third value says why no spot had a support ('' if some had)."""
    cell, body = run.cell, run.body
    arm, scene = cell.arm, cell.scene
    held = cell.held
    assert held is not None
    failures = _Failures()
    start = arm.configuration()
    fingers = arm.finger_positions()
    opening = _opening(cell, held.grasp, settings)
    open_fingers = (opening, opening)
    carried = Attachment(body, held.object_in_tool)
    tool_in_object = held.object_in_tool.inverse()
    transfer = run.checker(CollisionChecker(arm, margin=settings.margin, attached=carried, fingers=fingers))
    upright = held.picked_from.orientation
    skip = {arm.uid, scene.body_id(body)}
    spots = 0
    unsupported = 0
    for _ in range(budget.candidates):
        run.candidates += 1
        yaw = float(rng.uniform(-math.pi, math.pi))
        orientation = (Pose(orientation=quaternion_about((0.0, 0.0, 1.0), yaw)) @ Pose(orientation=upright)).orientation
        spot = _spot(cell, body, target=target, orientation=orientation, rng=rng, skip=skip, settings=settings)
        if spot is None:
            unsupported += 1
            continue
        spots += 1
        placement, supports = spot
        label = f"({placement.position[0]:.3f}, {placement.position[1]:.3f}) m, yaw {math.degrees(yaw):.0f}°"
        lowering = run.checker(
            CollisionChecker(arm, margin=settings.margin, attached=carried, attached_ignore=supports, fingers=fingers)
        )
        tool = placement @ tool_in_object
        # The pre-place stands as high over the spot as the scene lets it (a low ceiling over a tower, a
        # joint near its limit on the way down); where no height works, it stands beside the spot, the
        # object slid in sideways just over its support's top (a tower under a ceiling).
        why = ""
        side = (0.0, 0.0)
        for shift in _pre_places(cell, body, placement, tool, settings):
            side = (shift[0], shift[1])
            rise = shift[2]
            above = tool.translated(shift)
            near = _ik(run, above, rng=rng, start=start, restarts=budget.ik_restarts, checker=transfer)
            if near.q is None:
                why = f"pre-place {near.reason}"
                continue
            at = _ik(run, tool, rng=rng, start=near.q, restarts=2, checker=lowering)
            if at.q is None:
                why = f"place {at.reason}"
                continue
            inward, reason = _line_ok(cell, lowering, near.q, at.q, rng, settings)
            why = f"lowering: {reason}" if reason else ""
            if not why:
                break
        if why or near.q is None or at.q is None:
            failures.add(Status.NO_IK, f"{label}: {why}")
            continue
        # The retreat leaves the object where it was put down (not in the hand, where it is now), as far
        # back as the scene lets it; after a sideways approach, back out the way the object came in.
        before = scene.pose(body)
        scene.set_pose(body, placement)
        try:
            # Straight back along the tool's axis the hand only leaves the object it let go: it may start
            # closer to it than the margin (where the object sat in the hand).
            retreat = run.checker(CollisionChecker(arm, margin=settings.margin, ignore=(body,), fingers=open_fingers))
            if side != (0.0, 0.0):
                away = near
            else:
                for back in (held.grasp.approach, held.grasp.approach / 2, held.grasp.approach / 4):
                    away = _ik(run, tool @ Pose((0.0, 0.0, -back)), rng=rng, start=at.q, restarts=2, checker=retreat)
                    if away.q is not None:
                        break
            outward, why = _line_ok(cell, retreat, at.q, away.q, rng, settings) if away.q is not None else ((), "")
        finally:
            scene.set_pose(body, before)
        if away.q is None:
            failures.add(Status.NO_IK, f"{label}: retreat {away.reason}")
            continue
        if why:
            failures.add(Status.NO_IK, f"{label}: retreat: {why}")
            continue
        path = run.path(
            plan_path(
                transfer,
                start,
                near.q,
                arm.limits,
                rng,
                planner=budget.planner,
                budget=budget.path,
                coarse_resolution=settings.coarse_resolution,
                fine_resolution=settings.fine_resolution,
            )
        )
        if path.status is not PathStatus.SOLVED:
            failures.add(Status.NO_PATH, f"{label}: transfer {path.message}")
            continue
        plan = _Plan(path.waypoints, near.q, at.q, away.q, held.grasp, placement, supports, opening)
        return replace(plan, inward=inward, outward=outward, rise=rise, side=side), failures, ""
    empty = "" if spots else f"none of {unsupported} sampled spots in the target has a support under {body!r}"
    return None, failures, empty


def _pre_places(cell: Workcell, body: str, placement: Pose, tool: Pose, settings: TaskSettings) -> list[Vector]:
    """Where [m, world] the tool's pre-place stands relative to the place, in the order tried: over it at
    :attr:`TaskSettings.lower`, half and a quarter of it; then beside it, along the tool's horizontal x
    axis (the fingers' faces slide along the object, not into it) either way, ``body``'s width along it
    and twice the margin away, at the place's height (which is :attr:`TaskSettings.drop` over the
    support): the object slides in over a narrow support (a block of a tower) under what leaves no room
    over it."""
    over: list[Vector] = [(0.0, 0.0, settings.lower / k) for k in (1, 2, 4)]
    x = tool.rotate((1.0, 0.0, 0.0))
    length = math.hypot(x[0], x[1])
    if length < 0.5:  # the tool's x axis is not horizontal (the hand not pointing down): no sideways slide
        return over
    ux, uy = x[0] / length, x[1] / length
    axis = placement.inverse().rotate((ux, uy, 0.0))
    away = cell.scene.extent(body, axis) + 2.0 * settings.margin
    return [*over, *((sign * away * ux, sign * away * uy, 0.0) for sign in (1.0, -1.0))]


def _spot(
    cell: Workcell,
    body: str,
    *,
    target: Region | Surface,
    orientation: Sequence[float],
    rng: np.random.Generator,
    skip: set[int],
    settings: TaskSettings,
) -> tuple[Pose, tuple[str, ...]] | None:
    """A resting pose for ``body`` in ``target`` with this orientation, ``drop`` above its support, and the supports."""
    scene = cell.scene
    com = Pose(orientation=tuple(orientation)) @ scene.com_offset(body)  # type: ignore[arg-type]
    if isinstance(target, Surface) and target.point is not None:
        return _at_point(cell, body, target, target.point, orientation, com.position, settings)
    x0, x1, y0, y1 = scene.footprint(body, orientation)
    room = settings.place_clearance
    if isinstance(target, Region):
        (ax, ay, az), (bx, by, bz) = target.low, target.high
        top, bottom = bz, az - 0.01
    else:
        ax, bx, ay, by = _surface_extent(cell, target)
        low, high = scene.aabb(target.body)
        top, bottom = high[2] + 0.5, low[2] - 0.01
    # The centre of mass must end inside the target; the footprint, where it fits, too.
    cx0, cx1 = ax - com.position[0], bx - com.position[0]
    cy0, cy1 = ay - com.position[1], by - com.position[1]
    lo_x, hi_x = _room(cx0, cx1, x0, x1, room)
    lo_y, hi_y = _room(cy0, cy1, y0, y1, room)
    x = float(rng.uniform(lo_x, hi_x))
    y = float(rng.uniform(lo_y, hi_y))
    shrink = 0.9  # rays just inside the footprint's edge
    probes = [(x, y)] + [(x + shrink * u, y + shrink * v) for u in (x0, x1) for v in (y0, y1)]
    heights = []
    supports = set()
    for px, py in probes:
        hit = scene.ray_down(px, py, top, bottom, skip)
        if hit is None:
            continue
        name = scene.name_of(hit[1])
        if name is None:
            continue
        if isinstance(target, Surface) and name != target.body:
            return None
        heights.append(hit[0])
        supports.add(name)
    if not heights:
        return None
    z = max(heights) + scene.depth_below(body, orientation)
    return Pose((x, y, z + settings.drop), tuple(orientation)), tuple(sorted(supports))  # type: ignore[arg-type]


def _at_point(  # noqa: PLR0917  (the object, where and how it goes)
    cell: Workcell,
    body: str,
    target: Surface,
    point: Vector,
    orientation: Sequence[float],
    com: Vector,
    settings: TaskSettings,
) -> tuple[Pose, tuple[str, ...]]:
    """The resting pose of ``body`` with its centre of mass at ``point`` (``drop`` above it), and what it
    comes within the margin of there (the surface, a peg in its socket): the lowering may pass those closer.

    Teleports ``body``; call inside a snapshot (it is put back)."""
    scene = cell.scene
    pose = Pose(
        (point[0] - com[0], point[1] - com[1], point[2] - com[2] + settings.drop),
        tuple(orientation),  # type: ignore[arg-type]
    )
    before = scene.pose(body)
    scene.set_pose(body, pose)
    try:
        near = _support_bodies(cell, body, within=settings.margin + settings.drop + 1e-3)
    finally:
        scene.set_pose(body, before)
    return pose, tuple(sorted({target.body, *near} - {body}))


def _room(low: float, high: float, below: float, above: float, room: float) -> tuple[float, float]:
    """Where an origin may go in [low, high] so that [origin + below, origin + above] stays inside with ``room``
    to spare; less room, then none, where that does not fit (the centre of mass still must)."""
    for spare in (room, 0.0):
        lo, hi = low - below + spare, high - above - spare
        if hi > lo:
            return lo, hi
    return low, high
