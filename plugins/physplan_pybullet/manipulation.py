"""Motion planners for an arm in a scene (family ``manipulation``): the engine's pick and place, played out in physics.

:class:`ArmPlanner` solves a :class:`~physplan.ManipulationProblem` on the
propagator's own simulation (:class:`~physplan_pybullet.spatial.SpatialPhysics`):
grasp candidates from the problem's grasp families (or top grasps of the
object's shape), inverse kinematics with restarts, collision-free joint paths
with an OMPL geometric planner (RRTConnect or BITstar), re-checked at 0.01 rad
and shortcut, then **every path played out in physics** with the arm's joint
motors, within the URDF's effort limits, the grasp a constraint whose force
limit is the gripper's (:mod:`physplan_pybullet.arm.tasks`).

What the outcome holds:

- ``applications``: one per motion of the joint motors, in order: each
  straight segment of a joint path (the transit or transfer, the approach,
  the lift, the lowering, the retreat: a segment is played rest to rest),
  each finger motion (open, close, release) and each wait (settling). Each has
  its duration, the mean |τ| and the path length Σ|Δq| of every arm joint, the
  joints' mechanical work Σ|τ·q̇|·Δt, the tool frame's path length, each
  dynamic body's displacement and the impulse the arm gave it (contact normal
  forces and the grip), what the hand carried and how far that rose.
- ``trajectory``: the scene's state every :attr:`ArmPlanner.sample_every`
  physics steps (and at the end of every application), the controls being the
  joint targets the motors drove towards (the arm's path reference, the
  fingers' target opening).
- ``propagations``: the physics steps played (240 Hz).
- a failure's ``message``: why, with the figures (a payload too heavy names
  the grip's force limit, the joints' torque limits and the arm's rated payload).

The seed of the request drives every random choice (grasps, IK restarts, the
planner), the request's budget caps the collision checks of each path search:
the same request gives the same outcome.
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt
from physplan.models import (
    ActionOutcome,
    ActionStatus,
    Application,
    ManipulationProblem,
    MotionProblem,
    MotionRequest,
    Pose3D,
    Scene,
    Trajectory,
)
from physplan.models import GraspFamily as CoreGraspFamily
from physplan.plugin.protocols import Propagator

from physplan_pybullet.arm.arm import ARM_JOINTS
from physplan_pybullet.arm.grasps import GraspFamily
from physplan_pybullet.arm.paths import PathBudget
from physplan_pybullet.arm.playout import JointTrajectory
from physplan_pybullet.arm.poses import Pose
from physplan_pybullet.arm.tasks import Budget, Region, Result, Status, Surface, pick, place
from physplan_pybullet.arm.workcell import Workcell
from physplan_pybullet.engine import pybullet, stepping_timed
from physplan_pybullet.spatial import SpatialPhysics

__all__ = ["FINGER_REACH", "GRASP_ANGLES", "POINT_TOLERANCE", "STATUSES", "ArmPlanner", "placement_target"]

GRASP_ANGLES = (0.0, 90.0, 180.0, 270.0, 45.0, 135.0, 225.0, 315.0)
"""The angles [°] a continuous grasp family is tried at, faces first (each angle's width measured on the body)."""
FINGER_REACH = (-0.037, 0.011)
"""From the palm to the fingertips [m] along the Panda tool frame's z axis: what lies there is between the
fingers (a grasp's width is measured over it)."""
POINT_TOLERANCE = 0.01
"""How far [m] a placed object's centre may end from a placement that is a single point (the top of a block)."""

STATUSES: dict[Status, ActionStatus] = {
    Status.SOLVED: ActionStatus.SOLVED,
    Status.NO_GRASP: ActionStatus.NO_PATH,
    Status.NO_PLACEMENT: ActionStatus.NO_PATH,
    Status.NO_IK: ActionStatus.NO_PATH,
    Status.NO_PATH: ActionStatus.NO_PATH,
    Status.MISSED_GRASP: ActionStatus.MISSED,
    Status.NOT_FOLLOWING: ActionStatus.NO_PATH,
    Status.SLIPPED: ActionStatus.SLIPPED,
    Status.TOO_HEAVY: ActionStatus.TOO_HEAVY,
    Status.DROPPED: ActionStatus.UNSTABLE,
    Status.TOPPLED: ActionStatus.UNSTABLE,
    Status.MISSED: ActionStatus.MISSED,
    Status.NOT_SETTLED: ActionStatus.UNSTABLE,
}
"""How each ending of the engine's pick and place reads as an action status."""


@dataclass
class _Log:
    """What the physics did at every step of a pick or place, beyond the arm's joints (the engine logs those)."""

    physics: SpatialPhysics
    states: list[npt.NDArray[np.float64]] = field(default_factory=list)
    tool: list[tuple[float, float, float]] = field(default_factory=list)
    impulses: list[list[float]] = field(default_factory=list)
    carried: list[str] = field(default_factory=list)
    lift: list[float] = field(default_factory=list)
    fingers: list[float] = field(default_factory=list)

    def __call__(self, cell: Workcell) -> None:
        physics, arm, engine = self.physics, cell.arm, cell.scene
        c = engine.client
        self.states.append(physics.get_state())
        self.tool.append(arm.tool_pose().position)
        names = physics.scene.movable
        index = {engine.body_id(b.name): i for i, b in enumerate(names)}
        dt = engine.timestep
        impulses = [0.0] * len(names)
        for point in pybullet.getContactPoints(bodyA=arm.uid, physicsClientId=c):
            if point[2] in index and point[8] <= 1e-3:
                impulses[index[point[2]]] += abs(point[9]) * dt
        held = cell.held
        if held is not None:
            force = pybullet.getConstraintState(held.constraint, physicsClientId=c)
            impulses[index[engine.body_id(held.body)]] += math.sqrt(sum(float(f) ** 2 for f in force[:3])) * dt
            self.carried.append(held.body)
            self.lift.append(engine.com_pose(held.body).position[2])
        else:
            self.carried.append("")
            self.lift.append(math.nan)
        self.impulses.append(impulses)
        self.fingers.append(cell.finger_target)


def placement_target(scene: Scene, problem: ManipulationProblem, physics: SpatialPhysics) -> Region | Surface:
    """The engine's target of a place: a region of space for an area, a surface's extent for a placement.

    A placement region is where the object's origin may go, in the surface's
    frame; the engine's targets bound its centre of mass, so the region is
    moved by the object's centre of mass (upright, as it started) and put in
    world coordinates; a region that is a point gets :data:`POINT_TOLERANCE` around it, and the object goes
    exactly there (:attr:`~physplan_pybullet.arm.tasks.Surface.point`: a disc's socket over its peg).
    """
    engine = physics.cell.scene
    body = scene.body(problem.object)
    upright = Pose(orientation=body.pose.quaternion)
    com = (upright @ engine.com_offset(problem.object)).position
    if problem.area is not None:
        low, high = [], []
        for lo, hi, c in zip(problem.area.lower, problem.area.upper, com, strict=True):
            pad = POINT_TOLERANCE if hi - lo < 2 * POINT_TOLERANCE else 0.0
            low.append(lo + c - pad)
            high.append(hi + c + pad)
        return Region((low[0], low[1], low[2]), (high[0], high[1], high[2]))
    assert problem.surface is not None
    assert problem.placement is not None
    surface = scene.body(problem.surface)
    # Where the surface is now: a disc or a block that was moved carries its placement with it.
    frame = engine.pose(surface.name) if surface.movable else Pose(surface.pose.position, surface.pose.quaternion)
    placement = problem.placement
    corners = [
        frame.apply((x, y, z))
        for x in (placement.lower[0], placement.upper[0])
        for y in (placement.lower[1], placement.upper[1])
        for z in (placement.lower[2], placement.upper[2])
    ]
    xs = [p[0] + com[0] for p in corners]
    ys = [p[1] + com[1] for p in corners]
    x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
    point = None
    if placement.lower == placement.upper:
        at = frame.apply(placement.lower)
        point = (at[0] + com[0], at[1] + com[1], at[2] + com[2])
    if x1 - x0 < 2 * POINT_TOLERANCE:
        x0, x1 = (x0 + x1) / 2 - POINT_TOLERANCE, (x0 + x1) / 2 + POINT_TOLERANCE
    if y1 - y0 < 2 * POINT_TOLERANCE:
        y0, y1 = (y0 + y1) / 2 - POINT_TOLERANCE, (y0 + y1) / 2 + POINT_TOLERANCE
    return Surface(problem.surface, (x0, x1, y0, y1), point)


def grasp_families(
    problem: ManipulationProblem, physics: SpatialPhysics, families: Sequence[CoreGraspFamily]
) -> list[GraspFamily]:
    """The engine's grasps of the problem's families: each tried at :data:`GRASP_ANGLES`, its width between
    the fingers measured on the body at each angle (over the part within :data:`FINGER_REACH`); angles too
    wide for the fingers are left out."""
    cell = physics.cell
    engine = cell.scene
    opening = 2.0 * cell.arm.finger_travel - 0.008
    out = []
    for family in families:
        template = Pose.of(
            [row[3] for row in family.template[:3]],
            _quaternion([[float(v) for v in row[:3]] for row in family.template[:3]]),
        )
        base = GraspFamily(template, axis=family.axis, convention=family.convention, name=family.name)
        for degrees in GRASP_ANGLES:
            angle = math.radians(degrees)
            width = engine.grip_width(problem.object, base.grasp(angle).tool_in_object, FINGER_REACH)
            if width <= opening:
                out.append(
                    GraspFamily(
                        template,
                        axis=family.axis,
                        convention=family.convention,
                        angles=(angle,),
                        width=width,
                        name=family.name,
                    )
                )
    return out


def _quaternion(rows: list[list[float]]) -> tuple[float, float, float, float]:
    return Pose3D.from_matrix([[*rows[0], 0.0], [*rows[1], 0.0], [*rows[2], 0.0]]).quaternion


class ArmPlanner:
    """Pick and place for the pybullet propagator's arm, every path played out in physics.

    :param planner: the OMPL geometric planner of the joint paths: ``rrtconnect`` or ``bitstar``.
    :param candidates: grasps (pick) or placements (place) tried before giving up.
    :param ik_restarts: random restarts of each inverse-kinematics call after its seeded first attempt.
    :param simplify_checks: collision checks the shortcutting of each path may make.
    :param sample_every: physics steps between two states of the outcome's trajectory.
    """

    def __init__(
        self,
        *,
        planner: str = "rrtconnect",
        candidates: int = 8,
        ik_restarts: int = 8,
        simplify_checks: int = 4000,
        sample_every: int = 12,
    ) -> None:
        self.planner = planner
        self.candidates = int(candidates)
        self.ik_restarts = int(ik_restarts)
        self.simplify_checks = int(simplify_checks)
        self.sample_every = max(1, int(sample_every))

    def _refused(
        self, request: MotionRequest, message: str, status: ActionStatus = ActionStatus.INVALID
    ) -> ActionOutcome:
        return ActionOutcome(
            action=request.action, kind=request.kind, status=status, end_state=request.state, message=message
        )

    def solve(self, request: MotionRequest, problem: MotionProblem, propagator: Propagator) -> ActionOutcome:
        """Pick or place as ``problem`` asks, on the propagator's scene; never raises for a failure in physics.

        The arm's play-outs step Bullet directly: that stepping is counted as
        the core's physics time (:func:`~physplan_pybullet.engine.stepping_timed`).
        """
        with stepping_timed():
            return self._solve(request, problem, propagator)

    def _solve(self, request: MotionRequest, problem: MotionProblem, propagator: Propagator) -> ActionOutcome:
        from physplan_pybullet.propagator import PybulletPropagator

        if not isinstance(problem, ManipulationProblem):
            return self._refused(request, f"the arm planners solve manipulation problems, not {problem.family!r}")
        scene = request.world
        if not isinstance(scene, Scene) or not isinstance(propagator, PybulletPropagator):
            return self._refused(request, "the arm planners need a scene simulated by the pybullet propagator")
        physics = propagator.spatial
        cell = physics.cell
        budget = Budget(
            candidates=self.candidates,
            ik_restarts=self.ik_restarts,
            path=PathBudget(planner_checks=request.budget, simplify_checks=self.simplify_checks),
            planner=self.planner,
        )
        began = time.perf_counter()
        start = physics.get_state()
        physics.mark_stepped()
        log = _Log(physics)
        results: list[Result] = []
        if problem.operation in ("pick", "transfer"):
            if cell.held is not None:
                return self._refused(request, f"the hand already holds {cell.held.body!r}")
            families = grasp_families(problem, physics, problem.grasps) if problem.grasps else None
            if families == []:
                return self._refused(
                    request,
                    f"no grasp of {problem.object!r} fits between the fingers at any of the angles tried",
                    ActionStatus.NO_PATH,
                )
            results.append(pick(cell, problem.object, families, seed=request.seed, budget=budget, observer=log))
        if problem.operation in ("place", "transfer") and (not results or results[0].solved):
            if cell.held is None or cell.held.body != problem.object:
                return self._refused(request, f"the hand does not hold {problem.object!r}")
            target = placement_target(scene, problem, physics)
            results.append(place(cell, problem.object, target, seed=request.seed, budget=budget, observer=log))
        physics.mark_stepped()
        result = results[-1]
        status = STATUSES[result.status]
        message = ""
        if status is not ActionStatus.SOLVED:
            message = self._why(scene, problem, result)
            if problem.operation == "transfer":
                message = f"{'the pick' if len(results) == 1 else 'the place'}: {message}"
        joints = _joined([r.trajectory for r in results])
        return ActionOutcome(
            action=request.action,
            kind=request.kind,
            status=status,
            trajectory=_trajectory(joints, log, start, self.sample_every),
            applications=_applications(joints, log, start, scene),
            end_state=tuple(float(v) for v in physics.get_state()),
            propagations=sum(r.counts.physics_steps for r in results),
            planning_time=time.perf_counter() - began,
            object=problem.object,
            message=message,
        )

    @staticmethod
    def _why(scene: Scene, problem: ManipulationProblem, result: Result) -> str:
        text = result.message
        mass = scene.body(problem.object).mass
        if result.status is Status.TOO_HEAVY and mass > scene.robot.payload:
            text += f"; {mass:g} kg is beyond the arm's rated payload of {scene.robot.payload:g} kg"
        return text


def _joined(parts: Sequence[JointTrajectory]) -> JointTrajectory:
    """The joint trajectories of consecutive tasks (a transfer's pick and place) as one."""
    if len(parts) == 1:
        return parts[0]
    offsets = list(itertools.accumulate([0, *(p.steps for p in parts[:-1])]))
    marks = tuple(
        (row + offset, label) for part, offset in zip(parts, offsets, strict=True) for row, label in part.marks
    )
    dt = parts[0].dt
    n = sum(p.steps for p in parts)
    return JointTrajectory(
        np.arange(1, n + 1, dtype=np.float64) * dt,
        np.vstack([p.q for p in parts]),
        np.vstack([p.qd for p in parts]),
        np.vstack([p.tau for p in parts]),
        np.vstack([p.q_ref for p in parts]),
        dt,
        marks,
    )


def _applications(
    trajectory: JointTrajectory, log: _Log, start: npt.NDArray[np.float64], scene: Scene
) -> tuple[Application, ...]:
    """One application per motion the recorder marked (see the module docstring)."""
    n = trajectory.steps
    if n == 0:
        return ()
    dt = trajectory.dt
    bounds = sorted({0, *(row for row, _ in trajectory.marks), n})
    q0 = start[:ARM_JOINTS]
    q = np.vstack([q0, trajectory.q])
    tool = np.array(log.tool)
    positions = [np.array([s[scene.object_slice(b.name)][:3] for s in log.states]) for b in scene.movable]
    begin = [start[scene.object_slice(b.name)][:3] for b in scene.movable]
    impulses = np.array(log.impulses).reshape(n, len(scene.movable))
    lift = np.array(log.lift)
    apps = []
    for a, b in itertools.pairwise(bounds):
        if b <= a:
            continue
        tau = np.abs(trajectory.tau[a:b])
        travel = np.abs(np.diff(q[a : b + 1], axis=0)).sum(axis=0)
        work = float(np.abs(trajectory.tau[a:b] * trajectory.qd[a:b]).sum() * dt)
        previous = tool[a - 1] if a > 0 else tool[0]
        path = np.vstack([previous, tool[a:b]])
        distance = float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())
        displacements = []
        for body, track in enumerate(positions):
            before = track[a - 1] if a > 0 else begin[body]
            displacements.append(float(np.linalg.norm(track[b - 1] - before)))
        carried = tuple(dict.fromkeys(name for name in log.carried[a:b] if name))
        rise = 0.0
        if carried:
            z = lift[max(0, a - 1) : b]
            steps = np.diff(z)
            rise = float(np.nansum(np.clip(steps, 0.0, None)))
        apps.append(
            Application(
                force=(0.0, 0.0),
                duration=(b - a) * dt,
                robot_distance=distance,
                displacements=tuple(displacements),
                impulses=tuple(float(v) for v in impulses[a:b].sum(axis=0)),
                torques=tuple(float(v) for v in tau.mean(axis=0)),
                joint_travel=tuple(float(v) for v in travel),
                work=work,
                carried=carried,
                lift=rise,
            )
        )
    return tuple(apps)


def _trajectory(trajectory: JointTrajectory, log: _Log, start: npt.NDArray[np.float64], every: int) -> Trajectory:
    """The scene's state every ``every`` steps and at the end of every application; controls: the targets."""
    n = trajectory.steps
    if n == 0:
        return Trajectory(states=(tuple(float(v) for v in start),))
    rows = sorted({*range(every - 1, n, every), *(row - 1 for row, _ in trajectory.marks if row > 0), n - 1})
    states = [tuple(float(v) for v in start)]
    controls = []
    durations = []
    previous = -1
    for row in rows:
        states.append(tuple(float(v) for v in log.states[row]))
        finger = log.fingers[row]
        controls.append((*(float(v) for v in trajectory.q_ref[row]), finger, finger))
        durations.append((row - previous) * trajectory.dt)
        previous = row
    return Trajectory(states=tuple(states), controls=tuple(controls), durations=tuple(durations))
