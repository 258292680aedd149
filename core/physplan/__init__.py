"""physplan: physics-based task and motion planning, as a plugin framework.

The public API::

    import physplan
    scenario = physplan.load_scenario("two-rooms")
    plans = physplan.plan_all(scenario)
    report = physplan.run(scenario, physics="pymunk", seed=1)
    report = physplan.run(scenario, physplan.RunOptions(seed=2, mu=0.8))
    physplan.component("propagator", "pymunk").create()     # a Propagator
    physplan.components("propagator")
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any, Literal, overload

from physplan._lazy import lazy_attributes
from physplan.errors import (
    CapabilityError,
    ComponentError,
    ComponentNotFound,
    DomainError,
    NotAvailableError,
    PhysicsError,
    PhysplanError,
    PlanningError,
    PluginError,
    PluginLoadError,
    ReportError,
    ScenarioError,
    ScenarioValidationError,
)
from physplan.hookspecs import hookimpl

if TYPE_CHECKING:
    __version__: str

    from physplan.catalog import bundled_scenarios, load_scenario
    from physplan.execution import ProgressEvent, execute_plan
    from physplan.models import (
        ActionOutcome,
        ActionSchema,
        ActionStatus,
        Application,
        Atom,
        Bounds,
        Box,
        CostBreakdown,
        CostComponent,
        CostSchema,
        Disc,
        Domain,
        FixedObstacle,
        GroundAction,
        MotionKind,
        MotionRequest,
        MovableObject,
        Override,
        Path,
        PlanEvaluation,
        PlanLimits,
        PlanSet,
        PlanStatus,
        Polygon,
        Pose2D,
        Problem,
        Provenance,
        Ranking,
        Region,
        RegionKind,
        Report,
        Robot,
        RunOptions,
        Scenario,
        Score,
        StepLog,
        TaskPlan,
        Trajectory,
        World,
    )
    from physplan.pipeline import reprice, run
    from physplan.planning import plan_all
    from physplan.plugins import get_plugin_manager as get_plugin_manager
    from physplan.protocols import CostModel, Executor, KnowledgeSource, MotionPlanner, Propagator, TaskPlanner
    from physplan.registry import KINDS, Capability, Component, ComponentKind, Registry
    from physplan.selection import select

# The rest of the public API is imported on first use (PEP 562), so that a command
# that only plans (``physplan plans``) never loads the physics and plotting stack.
_LAZY: dict[str, str] = {
    "__version__": "physplan._version",
    "bundled_scenarios": "physplan.catalog",
    "load_scenario": "physplan.catalog",
    "ProgressEvent": "physplan.execution",
    "execute_plan": "physplan.execution",
    "reprice": "physplan.pipeline",
    "run": "physplan.pipeline",
    "plan_all": "physplan.planning",
    "get_plugin_manager": "physplan.plugins",
    "KINDS": "physplan.registry",
    "Capability": "physplan.registry",
    "Component": "physplan.registry",
    "ComponentKind": "physplan.registry",
    "Registry": "physplan.registry",
    "select": "physplan.selection",
    **dict.fromkeys(
        (
            "ActionOutcome",
            "ActionSchema",
            "ActionStatus",
            "Application",
            "Atom",
            "Bounds",
            "Box",
            "CostBreakdown",
            "CostComponent",
            "CostSchema",
            "Disc",
            "Domain",
            "FixedObstacle",
            "GroundAction",
            "MotionKind",
            "MotionRequest",
            "MovableObject",
            "Override",
            "Path",
            "PlanEvaluation",
            "PlanLimits",
            "PlanSet",
            "PlanStatus",
            "Polygon",
            "Pose2D",
            "Problem",
            "Provenance",
            "Ranking",
            "Region",
            "RegionKind",
            "Report",
            "Robot",
            "RunOptions",
            "Scenario",
            "Score",
            "StepLog",
            "TaskPlan",
            "Trajectory",
            "World",
        ),
        "physplan.models",
    ),
}


__getattr__, __dir__ = lazy_attributes(__name__, _LAZY, globals())


def components(kind: ComponentKind) -> dict[str, Callable[..., Any]]:
    """Name → factory of every installed component of ``kind``.

    :param kind: one of ``knowledge``, ``planner``, ``propagator``, ``motion``, ``cost``, ``executor``.
    :raises ValueError: for an unknown kind.
    """
    from physplan.plugins import get_plugin_manager
    from physplan.registry import KINDS

    if kind not in KINDS:
        raise ValueError(f"unknown component kind {kind!r}; kinds: {', '.join(KINDS)}")
    return {c.name: c.factory for c in get_plugin_manager().registry(kind)}


@overload
def component(kind: Literal["knowledge"], name: str) -> Component[KnowledgeSource]: ...
@overload
def component(kind: Literal["planner"], name: str) -> Component[TaskPlanner]: ...
@overload
def component(kind: Literal["propagator"], name: str) -> Component[Propagator]: ...
@overload
def component(kind: Literal["motion"], name: str) -> Component[MotionPlanner]: ...
@overload
def component(kind: Literal["cost"], name: str) -> Component[CostModel]: ...
@overload
def component(kind: Literal["executor"], name: str) -> Component[Executor]: ...
def component(kind: ComponentKind, name: str) -> Component[Any]:
    """The registered component of ``kind`` called ``name``; ``create(**options)`` builds one.

    ``component("propagator", "pymunk").create()`` is a
    :class:`~physplan.protocols.Propagator` (checked when it is built).

    :raises ComponentNotFound: listing what is installed.
    """
    from physplan.plugins import get_plugin_manager

    return get_plugin_manager().component(kind, name)


__all__ = [
    "KINDS",
    "ActionOutcome",
    "ActionSchema",
    "ActionStatus",
    "Application",
    "Atom",
    "Bounds",
    "Box",
    "Capability",
    "CapabilityError",
    "Component",
    "ComponentError",
    "ComponentKind",
    "ComponentNotFound",
    "CostBreakdown",
    "CostComponent",
    "CostSchema",
    "Disc",
    "Domain",
    "DomainError",
    "FixedObstacle",
    "GroundAction",
    "MotionKind",
    "MotionRequest",
    "MovableObject",
    "NotAvailableError",
    "Override",
    "Path",
    "PhysicsError",
    "PhysplanError",
    "PlanEvaluation",
    "PlanLimits",
    "PlanSet",
    "PlanStatus",
    "PlanningError",
    "PluginError",
    "PluginLoadError",
    "Polygon",
    "Pose2D",
    "Problem",
    "ProgressEvent",
    "Provenance",
    "Ranking",
    "Region",
    "RegionKind",
    "Registry",
    "Report",
    "ReportError",
    "Robot",
    "RunOptions",
    "Scenario",
    "ScenarioError",
    "ScenarioValidationError",
    "Score",
    "StepLog",
    "TaskPlan",
    "Trajectory",
    "World",
    "__version__",
    "bundled_scenarios",
    "component",
    "components",
    "execute_plan",
    "hookimpl",
    "load_scenario",
    "plan_all",
    "reprice",
    "run",
    "select",
]
