"""The core data models: frozen pydantic models with units in every field's description."""

from physplan.models._base import Finite, FrozenModel
from physplan.models.geometry import Box, Disc, Polygon, Pose2D, Shape, convex_pieces, footprint, is_convex, mean_radius
from physplan.models.outcomes import ActionOutcome, ActionStatus, Application, MotionRequest, StepLog, Trajectory
from physplan.models.plans import PlanLimits, PlanSet, PlanStatus, TaskPlan
from physplan.models.report import ComponentInfo, PlanEvaluation, Ranking, Report
from physplan.models.scenario import Override, Scenario
from physplan.models.tasks import (
    ActionSchema,
    Atom,
    Domain,
    GroundAction,
    MotionKind,
    Parameter,
    Predicate,
    Problem,
    RoleBinding,
    TypeDeclaration,
    TypedObject,
)
from physplan.models.world import GRAVITY, Bounds, FixedObstacle, MovableObject, Path, Region, RegionKind, Robot, World

__all__ = [
    "GRAVITY",
    "ActionOutcome",
    "ActionSchema",
    "ActionStatus",
    "Application",
    "Atom",
    "Bounds",
    "Box",
    "ComponentInfo",
    "Disc",
    "Domain",
    "Finite",
    "FixedObstacle",
    "FrozenModel",
    "GroundAction",
    "MotionKind",
    "MotionRequest",
    "MovableObject",
    "Override",
    "Parameter",
    "Path",
    "PlanEvaluation",
    "PlanLimits",
    "PlanSet",
    "PlanStatus",
    "Polygon",
    "Pose2D",
    "Predicate",
    "Problem",
    "Ranking",
    "Region",
    "RegionKind",
    "Report",
    "Robot",
    "RoleBinding",
    "Scenario",
    "Shape",
    "StepLog",
    "TaskPlan",
    "Trajectory",
    "TypeDeclaration",
    "TypedObject",
    "World",
    "convex_pieces",
    "footprint",
    "is_convex",
    "mean_radius",
]
