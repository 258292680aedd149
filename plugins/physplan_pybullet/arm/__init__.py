"""Pick and place with a Franka Panda in pybullet: scenes, the arm, grasps, OMPL paths, play-out in physics.

A library with no dependency on physplan's world models: build a
:class:`Scene` from :class:`BodySpec` s, load a :class:`PandaArm` into it,
wrap both in a :class:`Workcell`, then call :func:`pick` and :func:`place`.
Every path is played out at 240 Hz with the arm's joint motors, and each
:class:`Result` carries the joint trajectory, its mechanical work and where
the time went. SI units throughout.
"""

from __future__ import annotations

from physplan_pybullet.arm.arm import HOME, IkSolution, JointLimits, PandaArm, panda_urdf
from physplan_pybullet.arm.collisions import Attachment, CollisionChecker
from physplan_pybullet.arm.grasps import PANDA_FROM_PR2, Grasp, GraspFamily, sample_grasps, top_grasps
from physplan_pybullet.arm.meshes import DecompositionSettings, convex_decomposition
from physplan_pybullet.arm.paths import PLANNERS, PathBudget, PathResult, PathStatus, plan_path
from physplan_pybullet.arm.playout import JointTrajectory, MotionSettings
from physplan_pybullet.arm.poses import Pose, quaternion_about
from physplan_pybullet.arm.scene import BodySpec, Box, Compound, Cylinder, Mesh, Part, Scene, SceneState, Sphere
from physplan_pybullet.arm.tasks import (
    Budget,
    Counts,
    Region,
    Result,
    Status,
    Surface,
    TaskSettings,
    Timing,
    pick,
    place,
)
from physplan_pybullet.arm.workcell import Held, Workcell, WorkcellState

__all__ = [
    "HOME",
    "PANDA_FROM_PR2",
    "PLANNERS",
    "Attachment",
    "BodySpec",
    "Box",
    "Budget",
    "CollisionChecker",
    "Compound",
    "Counts",
    "Cylinder",
    "DecompositionSettings",
    "Grasp",
    "GraspFamily",
    "Held",
    "IkSolution",
    "JointLimits",
    "JointTrajectory",
    "Mesh",
    "MotionSettings",
    "PandaArm",
    "Part",
    "PathBudget",
    "PathResult",
    "PathStatus",
    "Pose",
    "Region",
    "Result",
    "Scene",
    "SceneState",
    "Sphere",
    "Status",
    "Surface",
    "TaskSettings",
    "Timing",
    "Workcell",
    "WorkcellState",
    "convex_decomposition",
    "panda_urdf",
    "pick",
    "place",
    "plan_path",
    "quaternion_about",
    "sample_grasps",
    "top_grasps",
]
