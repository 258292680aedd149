"""A benchmark problem as a physplan :class:`~physplan.Scenario` in space: its scene, the arm, the kinds.

:func:`scene_scenario` turns a :class:`~physplan_tamp.problem.TampProblem`
into a scenario whose ``world`` is a :class:`~physplan.Scene`:

- **bodies** are named by the PDDL objects they map to (``d1`` for the XML's
  ``disc1``), other bodies keep their XML names; each has its mesh (convex
  meshes are simulated as they are, others through a convex decomposition),
  its pose, its grasp families (``<gc>``, PR2 convention), its placement
  regions (``<sssp>``); a moveable body weighs :data:`DENSITY` times its
  mesh's volume unless the file gives ``<mass>`` (physplan's addition to the
  format, as is ``<friction>``);
- **the arm** is the Franka Panda (:data:`ARM`), at the base pose the user
  sets (``--set panda.x=…``, ``y``, ``z``, ``yaw``), else the one the file
  gives a robot named ``panda``, else one found by :func:`find_base` (a search
  for a base from which the arm reaches every object and placement the goal
  names), said in :attr:`~physplan.Arm.base_source`;
- **the domain**'s actions get their kinds and roles from their effects
  (:mod:`physplan_tamp.kinds`); the problem's start state is the one derived
  from the scene (:mod:`physplan_tamp.facts`).

What-if overrides (``--set ENTITY.PROPERTY=VALUE``): a body's ``mass`` [kg]
and ``friction``; the arm's ``x``, ``y``, ``z`` [m], ``yaw`` [rad] (its base),
``maxForce`` [N] (the grip's force limit), ``payload`` [kg], ``opening`` [m].
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt
from physplan.errors import ScenarioError
from physplan.models import (
    Arm,
    Atom,
    Body,
    FrozenModel,
    GraspFamily,
    Gripper,
    Mesh,
    Override,
    Placement,
    Pose3D,
    Scenario,
    Scene,
)
from pydantic import Field

from physplan_tamp.contact import world_box
from physplan_tamp.kinds import with_kinds
from physplan_tamp.problem import TampProblem
from physplan_tamp.scene import GraspFamily as SceneGraspFamily
from physplan_tamp.scene import GraspType

__all__ = [
    "ARM",
    "BODY_PROPERTIES",
    "DENSITY",
    "FRICTION",
    "HOME",
    "PALM_CLEARANCE",
    "PALM_GAP",
    "ROBOT_PROPERTIES",
    "BaseChoice",
    "find_base",
    "scene_scenario",
]

ARM = "panda"
"""The arm's name in the scenario (what ``--set panda.x=...`` names)."""
HOME = (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785, 0.04, 0.04)
"""The Panda's start configuration: Franka's ready pose [rad], fingers open 40 mm each [m]."""
DENSITY = 800.0
"""Density [kg/m³] of a moveable body the file gives no mass (hard wood: a 5 cm cube weighs 0.1 kg)."""
FRICTION = 0.6
"""Friction coefficient of a body the file gives none."""
GRIP_FORCE = 100.0
"""The grip's force limit [N]: about what the Panda hand's fingers hold by friction (70 N each, μ 0.7)."""
PAYLOAD = 3.0
"""The Panda's rated payload [kg]."""
PALM_CLEARANCE = 0.02
"""How far [m] below an object's top a grasp from above holds it at most (as deep as the benchmark's top
grasps of its blocks): the Panda hand's palm comes down to 37 mm above its tool frame, so it keeps 17 mm over
the object, more than the 1 cm clearance the arm's paths keep."""
PALM_GAP = 0.012
"""The gap [m] a grasp from above of the file's (``top``) keeps between the Panda hand's palm (37 mm above
its tool frame) and the object's top, as the arm's own grasps from above do (more than the 1 cm the hand
keeps from what it grasps on the way in): the file's grip point moves down its approach to there when it
is higher. The benchmark's templates are the PR2 gripper's: Blocksworld's 80 mm blocks are held 20 mm below
their top, the palm 17 mm over it; now 25 mm below it, the hand and wrist 5 mm lower (Blocksworld's ceiling
over a tower of three)."""
_PALM_ABOVE_TOOL = 0.037
_FINGERTIP_BELOW_TOOL = 0.011
BODY_PROPERTIES = ("mass", "friction")
ROBOT_PROPERTIES = ("x", "y", "z", "yaw", "maxForce", "payload", "opening")

# The Panda's reach, for the base search: its shoulder stands this high over the base, the wrist centre of a
# grasp from above this far over the tool frame, and the wrist stays this far from the shoulder.
_SHOULDER = 0.333
_WRIST_ABOVE_TOOL = 0.21
_REACH = (0.25, 0.70)
_COLUMN = 0.13  # half the base's footprint [m]: nothing may stand there
_COLUMN_HEIGHT = 0.45
_HOME_BOXES = (((-0.31, -0.135, 0.0), (0.09, 0.135, 0.76)), ((-0.05, -0.135, 0.47), (0.40, 0.135, 0.79)))
"""The boxes [m] in the base's frame (x forward) the Panda fills at :data:`HOME`, its column and its forearm
and hand over the base's front (its links' boxes, measured in pybullet): nothing may stand there, or the arm
starts inside it (Blocksworld's ceiling)."""
_PEDESTALS = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6)
"""How far [m] below the targets' median a pedestal may put the base, where no static body is under it."""


class BaseChoice(FrozenModel):
    """A base pose found by :func:`find_base`, and how well it reaches."""

    pose: Pose3D = Field(description="the base's pose")
    reached: int = Field(ge=0, description="how many of the targets it reaches")
    targets: int = Field(ge=0, description="how many targets there were")
    margin: float = Field(description="the least margin [m] of a reached target to the reach limits")

    def sentence(self) -> str:
        """One line for the scenario: where, and how well it reaches."""
        p = self.pose
        return (
            f"found by physplan's reach search: ({p.x:.2f}, {p.y:.2f}, {p.z:.2f}) m, yaw {math.degrees(p.yaw):.0f}°, "
            f"reaching {self.reached} of {self.targets} goal targets (least margin {self.margin * 100:.0f} cm)"
        )


def _pose(matrix: Sequence[Sequence[float]]) -> Pose3D:
    return Pose3D.from_matrix(matrix)


def _names(problem: TampProblem) -> dict[str, str]:
    """XML body name → the scenario's name for it (its PDDL object, else its own)."""
    names: dict[str, str] = {}
    for body in problem.scene.names:
        pddl = problem.mapping.pddl(body)
        names[body] = pddl if pddl is not None else body
    seen: dict[str, str] = {}
    for body, name in names.items():
        if name in seen:
            raise ScenarioError(
                f"bodies {seen[name]!r} and {body!r} would both be called {name!r} (a PDDL object names one)",
                source=problem.scene.source,
            )
        seen[name] = body
    return names


def _body(problem: TampProblem, xml: str, name: str) -> Body:
    obj = problem.scene.object(xml)
    mesh = problem.mesh(xml)
    low, high = mesh.bounds_min, mesh.bounds_max
    mass = 0.0
    if obj.moveable:
        volume = mesh.volume if mesh.watertight and mesh.volume > 0 else 0.5 * math.prod(mesh.extents)
        mass = obj.mass if obj.mass is not None else DENSITY * volume
    return Body(
        name=name,
        shape=Mesh(
            file=mesh.path,
            extents=mesh.extents,
            centre=((low[0] + high[0]) / 2, (low[1] + high[1]) / 2, (low[2] + high[2]) / 2),
            convex=mesh.convex,
        ),
        pose=_pose(obj.pose),
        mass=mass,
        friction=obj.friction if obj.friction is not None else FRICTION,
        grasps=_grasps(obj.grasps, mesh.vertices),
        placements=tuple(
            Placement(name=f"{name}-{i}", lower=r.minimum, upper=r.maximum) for i, r in enumerate(obj.regions, start=1)
        ),
    )


def _top_template(
    family: SceneGraspFamily, vertices: Sequence[Sequence[float]]
) -> tuple[tuple[float, float, float, float], ...] | None:
    """The gripper frame (PR2 convention) of a grasp from above at ``family``'s grip point, or None.

    A side family whose grip point lies on its rotation axis (a Hanoi disc's
    handle) is also reached along that axis: the gripper's x axis (approach)
    points down the axis, its y axis (closing) across it; turned about the
    axis as the family is, these are the grasps that lift a disc straight off
    its peg. The grip point moves down the axis until the palm keeps
    :data:`PALM_CLEARANCE` over the object's top (the Panda hand's geometry).
    """
    if family.type is not GraspType.SIDE:
        return None
    matrix = np.asarray(family.template, dtype=np.float64)
    axis = np.asarray(family.axis, dtype=np.float64)
    axis = axis / np.linalg.norm(axis)
    point = matrix[:3, 3]
    along = float(point @ axis)
    if np.linalg.norm(point - along * axis) > 1e-6:
        return None  # the grip point is off the axis: no grasp from above at it
    top = max(float(np.asarray(v) @ axis) for v in vertices)
    along = min(along, top - PALM_CLEARANCE)
    approach = -axis
    helper = np.array([0.0, 1.0, 0.0]) if abs(axis[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
    closing = -(helper - (helper @ axis) * axis)
    closing /= np.linalg.norm(closing)
    third = np.cross(approach, closing)
    rotation = np.column_stack([approach, closing, third])
    position = along * axis
    rows = [(float(rotation[r, 0]), float(rotation[r, 1]), float(rotation[r, 2]), float(position[r])) for r in range(3)]
    return (rows[0], rows[1], rows[2], (0.0, 0.0, 0.0, 1.0))


def _grasps(families: Sequence[SceneGraspFamily], vertices: Sequence[Sequence[float]]) -> tuple[GraspFamily, ...]:
    """The body's grasp families: the file's (``side1``, ``top1``...), after them a grasp from above
    (``above1``...) for every side family that has one (:func:`_top_template`), first."""
    given = [
        GraspFamily(
            name=f"{g.type.value}{i}",
            template=_deep_template(g, vertices) if g.type is GraspType.TOP else g.template,
            axis=g.axis,
            convention="pr2",
        )
        for i, g in enumerate(families, start=1)
    ]
    above = []
    for i, family in enumerate(families, start=1):
        template = _top_template(family, vertices)
        if template is not None:
            above.append(GraspFamily(name=f"above{i}", template=template, axis=family.axis, convention="pr2"))
    return (*above, *given)


def _deep_template(
    family: SceneGraspFamily, vertices: Sequence[Sequence[float]]
) -> tuple[tuple[float, float, float, float], ...]:
    """``family``'s template with its grip point moved along the gripper's approach (its x axis, PR2
    convention) until the palm keeps :data:`PALM_GAP` over the object, never higher than the file has it
    and never so deep that the fingertips come within 1 cm of the object's far end."""
    matrix = np.asarray(family.template, dtype=np.float64)
    approach = matrix[:3, 0] / np.linalg.norm(matrix[:3, 0])
    back = np.asarray(vertices, dtype=np.float64) @ -approach
    top, bottom = float(back.max()), float(back.min())
    point = matrix[:3, 3]
    height = float(point @ -approach)
    deepest = max(top + PALM_GAP - _PALM_ABOVE_TOOL, bottom + _FINGERTIP_BELOW_TOOL + 0.01)
    if deepest >= height:
        return family.template
    moved = point + (height - deepest) * approach
    rows = [(float(matrix[r, 0]), float(matrix[r, 1]), float(matrix[r, 2]), float(moved[r])) for r in range(3)]
    return (rows[0], rows[1], rows[2], (0.0, 0.0, 0.0, 1.0))


def _file_base(problem: TampProblem) -> Pose3D | None:
    for robot in problem.scene.robots:
        if robot.name.lower() in (ARM, "franka", "franka_panda", "fr3"):
            return _pose(robot.base_pose)
    return None


def _goal_targets(problem: TampProblem, names: dict[str, str]) -> list[tuple[float, float, float]]:
    """Points the hand must reach from above: the top of every body a goal atom moves, at its start, and
    the middle of every placement region of a body a goal atom puts something on."""
    by_name = {v: k for k, v in names.items()}
    poses = problem.start_poses()
    geometry = problem.geometry()
    atoms: list[Atom] = [a for alternative in problem.scenario.problem.goal for a in alternative]
    targets: list[tuple[float, float, float]] = []
    for atom in atoms:
        if not atom.args:
            continue
        moved = by_name.get(atom.args[0])
        if moved is not None and geometry[moved].moveable:
            box = world_box(geometry[moved], poses[moved])
            targets.append(((box[0] + box[3]) / 2, (box[1] + box[4]) / 2, box[5]))
        if len(atom.args) > 1:
            support = by_name.get(atom.args[1])
            if support is not None:
                matrix = poses[support]
                for region in problem.scene.object(support).regions:
                    local = np.array([*((a + b) / 2 for a, b in zip(region.minimum, region.maximum, strict=True)), 1])
                    point = matrix @ local
                    height = geometry[moved].height if moved is not None else 0.05
                    targets.append((float(point[0]), float(point[1]), float(point[2]) + height))
    return list(dict.fromkeys(targets))


def _home_blocked(boxes: npt.NDArray[np.float64], x: float, y: float, z: float, yaw: float) -> bool:
    """Whether a body's box meets the box the arm fills at home, for a base at (x, y, z) turned by ``yaw``
    (what the base stands on, below z + 5 mm, does not count)."""
    c, s = math.cos(yaw), math.sin(yaw)
    for (lx, ly, lz), (hx, hy, hz) in _HOME_BOXES:
        corners = np.array([(x + c * u - s * v, y + s * u + c * v) for u in (lx, hx) for v in (ly, hy)])
        low, high = corners.min(axis=0), corners.max(axis=0)
        hit = (
            (boxes[:, 0] < high[0])
            & (boxes[:, 3] > low[0])
            & (boxes[:, 1] < high[1])
            & (boxes[:, 4] > low[1])
            & (boxes[:, 5] > z + max(lz, 0.005))
            & (boxes[:, 2] < z + hz)
        )
        if hit.any():
            return True
    return False


def find_base(problem: TampProblem, names: dict[str, str], *, step: float = 0.05) -> BaseChoice:
    """A fixed base for the Panda from which it reaches, from above, every target the goal names.

    A grid search, every ``step`` [m] around the targets: the base stands on
    the top of the static body under it, or on a pedestal (:data:`_PEDESTALS`
    below the targets' median); its footprint and column, and the boxes the
    arm fills at home (:data:`_HOME_BOXES`), must be clear of every body; it
    faces the targets' centre. A target is reached when the wrist centre over
    it (a grasp from above) lies within the arm's reach of
    its shoulder and not over its base. The best base reaches the most
    targets, then with the widest least margin. An estimate of the arm's
    kinematics, not inverse kinematics: the play-out in physics says whether
    every grasp is reached.

    :raises ScenarioError: when the goal names no target.
    """
    targets = np.array(_goal_targets(problem, names), dtype=np.float64).reshape(-1, 3)
    if not len(targets):
        raise ScenarioError(
            "the goal names no body or placement to reach: give the arm's base", source=problem.scene.source
        )
    geometry = problem.geometry()
    poses = problem.start_poses()
    boxes = np.array([world_box(geometry[b], poses[b]) for b in problem.scene.names])
    static = np.array([not geometry[b].moveable for b in problem.scene.names])
    low, high = targets.min(axis=0) - 0.75, targets.max(axis=0) + 0.75
    xs = np.arange(low[0], high[0] + 1e-9, step)
    ys = np.arange(low[1], high[1] + 1e-9, step)
    median = float(np.median(targets[:, 2]))
    centre = targets[:, :2].mean(axis=0)
    wrists = targets + np.array([0.0, 0.0, _WRIST_ABOVE_TOOL])
    best: tuple[tuple[int, float], Pose3D] | None = None
    for x in xs:
        for y in ys:
            under = (boxes[:, 0] <= x) & (x <= boxes[:, 3]) & (boxes[:, 1] <= y) & (y <= boxes[:, 4]) & static
            heights = [float(boxes[k, 5]) for k in np.nonzero(under)[0]]
            if not heights:
                heights = [median - dz for dz in _PEDESTALS]
            yaw = math.atan2(centre[1] - y, centre[0] - x)
            for z in heights:
                column = (
                    (boxes[:, 0] < x + _COLUMN)
                    & (boxes[:, 3] > x - _COLUMN)
                    & (boxes[:, 1] < y + _COLUMN)
                    & (boxes[:, 4] > y - _COLUMN)
                    & (boxes[:, 5] > z + 0.005)
                    & (boxes[:, 2] < z + _COLUMN_HEIGHT)
                )
                if column.any() or _home_blocked(boxes, x, y, z, yaw):
                    continue
                shoulder = np.array([x, y, z + _SHOULDER])
                d = np.linalg.norm(wrists - shoulder, axis=1)
                r = np.linalg.norm(wrists[:, :2] - shoulder[:2], axis=1)
                margins = np.minimum.reduce([d - _REACH[0], _REACH[1] - d, r - 0.2])
                reached = margins >= 0
                score = (int(reached.sum()), float(margins[reached].min()) if reached.any() else -1.0)
                if best is None or score > best[0]:
                    best = (score, Pose3D.from_euler(float(x), float(y), float(z), yaw=yaw))
    if best is None:
        raise ScenarioError(
            "no base pose near the goal's targets is clear of the scene's bodies", source=problem.scene.source
        )
    (reached, margin), pose = best
    return BaseChoice(pose=pose, reached=reached, targets=len(targets), margin=margin)


def _apply(problem: TampProblem, names: dict[str, str], overrides: Sequence[Override]) -> dict[str, dict[str, float]]:
    """Entity (scenario name) → property → value of the overrides, checked against the scene."""
    by_xml = dict(names)
    known = set(names.values())
    out: dict[str, dict[str, float]] = {}
    source = problem.scene.source
    for override in overrides:
        entity = override.entity
        if entity in by_xml:
            entity = by_xml[entity]
        allowed: tuple[str, ...]
        if entity == ARM:
            allowed = ROBOT_PROPERTIES
        elif entity in known:
            allowed = BODY_PROPERTIES
        else:
            listing = ", ".join(sorted(known | {ARM}))
            raise ScenarioError(
                f"--set {override}: no body or arm called {override.entity!r}; there are {listing}",
                source=source,
                element=override.entity,
            )
        if override.prop not in allowed:
            raise ScenarioError(
                f"--set {override}: {override.entity!r} has no property {override.prop!r}; it has {', '.join(allowed)}",
                source=source,
                element=override.entity,
            )
        out.setdefault(entity, {})[override.prop] = override.value
    return out


def _with_body_overrides(body: Body, values: dict[str, float], source: str) -> Body:
    if not values:
        return body
    if "mass" in values and (values["mass"] <= 0 or not body.movable):
        what = "a static body's mass stays 0" if not body.movable else "a mass must be > 0 kg"
        raise ScenarioError(f"--set {body.name}.mass={values['mass']:g}: {what}", source=source, element=body.name)
    if "friction" in values and not 0 <= values["friction"] <= 10:
        raise ScenarioError(
            f"--set {body.name}.friction={values['friction']:g}: a friction coefficient is in [0, 10]",
            source=source,
            element=body.name,
        )
    return body.model_copy(update=values)


def scene_scenario(
    problem: TampProblem, overrides: Sequence[Override] = (), *, scenario_id: str | None = None
) -> Scenario:
    """The scenario in space of ``problem`` (see the module docstring), with ``overrides`` applied.

    :raises ScenarioError: for an override naming no body or property, or a value out of range.
    """
    names = _names(problem)
    source = problem.scene.source
    values = _apply(problem, names, overrides)
    bodies = tuple(
        _with_body_overrides(_body(problem, xml, name), values.get(name, {}), source) for xml, name in names.items()
    )
    arm_values = values.get(ARM, {})
    given = {k: arm_values[k] for k in ("x", "y", "z", "yaw") if k in arm_values}
    file_base = _file_base(problem)
    if given:
        start = file_base or Pose3D(x=0.0, y=0.0)
        base = Pose3D.from_euler(
            given.get("x", start.x), given.get("y", start.y), given.get("z", start.z), yaw=given.get("yaw", start.yaw)
        )
        how = "set by the user (--set)"
    elif file_base is not None:
        base, how = file_base, f"given in {problem.scene.file_name}"
    else:
        choice = find_base(problem, names)
        base, how = choice.pose, choice.sentence()
    for prop, low, high, unit in (
        ("maxForce", 0.0, math.inf, "N"),
        ("payload", 0.0, math.inf, "kg"),
        ("opening", 0.0, 0.1, "m"),
    ):
        if prop in arm_values and not low < arm_values[prop] <= high:
            bound = f"in (0, {high:g}] {unit}" if math.isfinite(high) else f"> 0 {unit}"
            raise ScenarioError(f"--set {ARM}.{prop}={arm_values[prop]:g}: must be {bound}", source=source, element=ARM)
    gripper = Gripper(max_force=arm_values.get("maxForce", GRIP_FORCE), opening=arm_values.get("opening", 0.05))
    arm = Arm(
        name=ARM,
        base=base,
        home=HOME,
        gripper=gripper,
        payload=arm_values.get("payload", PAYLOAD),
        base_source=how,
    )
    scene = Scene(robot=arm, bodies=bodies)
    domain, notes = with_kinds(problem.scenario.domain)
    corrections = problem.corrections
    fixed = f"; corrected: {' '.join(corrections)}" if corrections else "; the PDDL needed no correction"
    untaken = [note for note in notes if note.endswith("task level only")]
    description = (
        f"TAMP benchmark problem {problem.name}: {len(scene.movable)} moveable of {len(bodies)} bodies, "
        f"the Panda's base {how}{fixed}" + (f"; {'; '.join(untaken)}" if untaken else "")
    )
    return problem.scenario.model_copy(
        update={
            "id": scenario_id or problem.name,
            "source": source,
            "knowledge": "tamp",
            "world": scene,
            "domain": domain,
            "description": description,
            "overrides": tuple(overrides),
        }
    )
