"""The core data models: frozen pydantic models with units in every field's description.

Each model is imported from its module on first use (PEP 562), so a command that
needs only the task-level models (``physplan plans``) does not build the report's.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from physplan._lazy import lazy_attributes

if TYPE_CHECKING:
    from physplan.models._base import Finite, FrozenModel
    from physplan.models.costs import CostBreakdown, CostComponent, CostSchema, PlanEvaluation, Ranking, Score
    from physplan.models.geometry import (
        Box,
        ConvexShape,
        Disc,
        Polygon,
        Pose2D,
        Shape,
        bounding_radius,
        convex_hull,
        convex_pieces,
        disc_polygon_clearance,
        footprint,
        is_convex,
        mean_radius,
        penetration_depth,
        point_polygon_distance,
        shape_at,
    )
    from physplan.models.kinds import CostTerm, KindSpec, MeasuredTerm, Role
    from physplan.models.options import OptionValue, RunOptions
    from physplan.models.outcomes import (
        ActionOutcome,
        ActionStatus,
        Application,
        MotionRequest,
        StepLog,
        Trajectory,
        merge_applications,
    )
    from physplan.models.plans import PlanLimits, PlanSet, PlanStatus, TaskPlan
    from physplan.models.problems import Attachment, ControlProblem, MotionProblem, Refusal
    from physplan.models.report import REPORT_SCHEMA_VERSION, ComponentInfo, Provenance, Report, ReportFile
    from physplan.models.scenario import Override, Scenario
    from physplan.models.tasks import (
        ActionSchema,
        Atom,
        Domain,
        GroundAction,
        Parameter,
        Predicate,
        Problem,
        RoleBinding,
        TypeDeclaration,
        TypedObject,
    )
    from physplan.models.world import (
        GRAVITY,
        OBJECT_STATE,
        ROBOT_STATE,
        Bounds,
        FixedObstacle,
        MovableObject,
        Path,
        Region,
        RegionKind,
        Robot,
        World,
    )

_LAZY: dict[str, str] = {
    **dict.fromkeys(
        (
            "Finite",
            "FrozenModel",
        ),
        "physplan.models._base",
    ),
    **dict.fromkeys(
        (
            "CostBreakdown",
            "CostComponent",
            "CostSchema",
            "PlanEvaluation",
            "Ranking",
            "Score",
        ),
        "physplan.models.costs",
    ),
    **dict.fromkeys(
        (
            "Box",
            "Disc",
            "Polygon",
            "Pose2D",
            "Shape",
            "ConvexShape",
            "bounding_radius",
            "convex_hull",
            "convex_pieces",
            "disc_polygon_clearance",
            "footprint",
            "is_convex",
            "mean_radius",
            "penetration_depth",
            "point_polygon_distance",
            "shape_at",
        ),
        "physplan.models.geometry",
    ),
    **dict.fromkeys(
        (
            "CostTerm",
            "KindSpec",
            "MeasuredTerm",
            "Role",
        ),
        "physplan.models.kinds",
    ),
    **dict.fromkeys(
        (
            "OptionValue",
            "RunOptions",
        ),
        "physplan.models.options",
    ),
    **dict.fromkeys(
        (
            "Attachment",
            "ControlProblem",
            "MotionProblem",
            "Refusal",
        ),
        "physplan.models.problems",
    ),
    **dict.fromkeys(
        (
            "ActionOutcome",
            "ActionStatus",
            "Application",
            "MotionRequest",
            "StepLog",
            "Trajectory",
            "merge_applications",
        ),
        "physplan.models.outcomes",
    ),
    **dict.fromkeys(
        (
            "PlanLimits",
            "PlanSet",
            "PlanStatus",
            "TaskPlan",
        ),
        "physplan.models.plans",
    ),
    **dict.fromkeys(
        (
            "REPORT_SCHEMA_VERSION",
            "ComponentInfo",
            "Provenance",
            "Report",
            "ReportFile",
        ),
        "physplan.models.report",
    ),
    **dict.fromkeys(
        (
            "Override",
            "Scenario",
        ),
        "physplan.models.scenario",
    ),
    **dict.fromkeys(
        (
            "ActionSchema",
            "Atom",
            "Domain",
            "GroundAction",
            "Parameter",
            "Predicate",
            "Problem",
            "RoleBinding",
            "TypeDeclaration",
            "TypedObject",
        ),
        "physplan.models.tasks",
    ),
    **dict.fromkeys(
        (
            "GRAVITY",
            "OBJECT_STATE",
            "ROBOT_STATE",
            "Bounds",
            "FixedObstacle",
            "MovableObject",
            "Path",
            "Region",
            "RegionKind",
            "Robot",
            "World",
        ),
        "physplan.models.world",
    ),
}


__getattr__, __dir__ = lazy_attributes(__name__, _LAZY, globals())

__all__ = [
    "GRAVITY",
    "OBJECT_STATE",
    "REPORT_SCHEMA_VERSION",
    "ROBOT_STATE",
    "ActionOutcome",
    "ActionSchema",
    "ActionStatus",
    "Application",
    "Atom",
    "Attachment",
    "Bounds",
    "Box",
    "ComponentInfo",
    "ControlProblem",
    "ConvexShape",
    "CostBreakdown",
    "CostComponent",
    "CostSchema",
    "CostTerm",
    "Disc",
    "Domain",
    "Finite",
    "FixedObstacle",
    "FrozenModel",
    "GroundAction",
    "KindSpec",
    "MeasuredTerm",
    "MotionProblem",
    "MotionRequest",
    "MovableObject",
    "OptionValue",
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
    "Provenance",
    "Ranking",
    "Refusal",
    "Region",
    "RegionKind",
    "Report",
    "ReportFile",
    "Robot",
    "Role",
    "RoleBinding",
    "RunOptions",
    "Scenario",
    "Score",
    "Shape",
    "StepLog",
    "TaskPlan",
    "Trajectory",
    "TypeDeclaration",
    "TypedObject",
    "World",
    "bounding_radius",
    "convex_hull",
    "convex_pieces",
    "disc_polygon_clearance",
    "footprint",
    "is_convex",
    "mean_radius",
    "merge_applications",
    "penetration_depth",
    "point_polygon_distance",
    "shape_at",
]
