"""physplan: physics-based task and motion planning, as a plugin framework.

The public API::

    import physplan
    scenario = physplan.load_scenario("two-rooms")
    plans = physplan.plan_all(scenario)
    report = physplan.run(scenario, physics="pymunk", seed=1)
    report = physplan.run(scenario, physplan.RunOptions(seed=2, mu=0.8))
    physplan.component("propagator", "pymunk").create()     # a Propagator
    physplan.components("propagator")
    physplan.write_scenario("corridors", "world.ttl", seed=1, rooms=3, corridors=8)  # a generated world
"""

from __future__ import annotations

import sys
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
    WorkLimitError,
)
from physplan.plugin.hookspecs import hookimpl

if TYPE_CHECKING:
    __version__: str

    from physplan.knowledge.families import generate_scenario, write_scenario
    from physplan.knowledge.load import bundled_scenarios, load_scenario
    from physplan.models import (
        ActionOutcome,
        ActionSchema,
        ActionStatus,
        Application,
        Atom,
        Bounds,
        Box,
        ControlProblem,
        CostBreakdown,
        CostComponent,
        CostSchema,
        CostTerm,
        Disc,
        Domain,
        FixedObstacle,
        GroundAction,
        KindSpec,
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
        Refusal,
        Region,
        RegionKind,
        Report,
        Robot,
        Role,
        RunOptions,
        Scenario,
        Score,
        StepLog,
        TaskPlan,
        Trajectory,
        World,
    )
    from physplan.physics.playout import ProgressEvent, execute_plan
    from physplan.pipeline.run import reprice, run
    from physplan.planning.plans import plan_all
    from physplan.plugin.lookup import select
    from physplan.plugin.manager import get_plugin_manager as get_plugin_manager
    from physplan.plugin.protocols import (
        ActionKind,
        CostModel,
        Executor,
        KnowledgeSource,
        MotionPlanner,
        Propagator,
        ScenarioFamily,
        ScenarioFile,
        TaskPlanner,
    )
    from physplan.plugin.registry import KINDS, Capability, Component, ComponentKind, Registry

# The rest of the public API is imported on first use (PEP 562), so that a command
# that only plans (``physplan plans``) never loads the physics and plotting stack.
_LAZY: dict[str, str] = {
    "__version__": "physplan._version",
    "bundled_scenarios": "physplan.knowledge.load",
    "load_scenario": "physplan.knowledge.load",
    "generate_scenario": "physplan.knowledge.families",
    "write_scenario": "physplan.knowledge.families",
    "ProgressEvent": "physplan.physics.playout",
    "execute_plan": "physplan.physics.playout",
    "reprice": "physplan.pipeline.run",
    "run": "physplan.pipeline.run",
    "plan_all": "physplan.planning.plans",
    "get_plugin_manager": "physplan.plugin.manager",
    "KINDS": "physplan.plugin.registry",
    "Capability": "physplan.plugin.registry",
    "Component": "physplan.plugin.registry",
    "ComponentKind": "physplan.plugin.registry",
    "Registry": "physplan.plugin.registry",
    "select": "physplan.plugin.lookup",
    **dict.fromkeys(
        (
            "ActionOutcome",
            "ActionSchema",
            "ActionStatus",
            "Application",
            "Atom",
            "Bounds",
            "Box",
            "ControlProblem",
            "CostBreakdown",
            "CostComponent",
            "CostSchema",
            "CostTerm",
            "Disc",
            "Domain",
            "FixedObstacle",
            "GroundAction",
            "KindSpec",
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
            "Refusal",
            "Region",
            "RegionKind",
            "Report",
            "Robot",
            "Role",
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

    :param kind: one of ``knowledge``, ``planner``, ``propagator``, ``motion``, ``cost``, ``executor``, ``action``.
    :raises ValueError: for an unknown kind.
    """
    from physplan.plugin.manager import get_plugin_manager
    from physplan.plugin.registry import KINDS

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
@overload
def component(kind: Literal["action"], name: str) -> Component[ActionKind]: ...
@overload
def component(kind: Literal["scenario"], name: str) -> Component[ScenarioFile]: ...
@overload
def component(kind: Literal["family"], name: str) -> Component[ScenarioFamily]: ...
def component(kind: ComponentKind, name: str) -> Component[Any]:
    """The registered component of ``kind`` called ``name``; ``create(**options)`` builds one.

    ``component("propagator", "pymunk").create()`` is a
    :class:`~physplan.plugin.protocols.Propagator` (checked when it is built).

    :raises ComponentNotFound: listing what is installed.
    """
    from physplan.plugin.manager import get_plugin_manager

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
    "ControlProblem",
    "CostBreakdown",
    "CostComponent",
    "CostSchema",
    "CostTerm",
    "Disc",
    "Domain",
    "DomainError",
    "FixedObstacle",
    "GroundAction",
    "KindSpec",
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
    "Refusal",
    "Region",
    "RegionKind",
    "Registry",
    "Report",
    "ReportError",
    "Robot",
    "Role",
    "RunOptions",
    "Scenario",
    "ScenarioError",
    "ScenarioValidationError",
    "Score",
    "StepLog",
    "TaskPlan",
    "Trajectory",
    "WorkLimitError",
    "World",
    "__version__",
    "bundled_scenarios",
    "component",
    "components",
    "execute_plan",
    "generate_scenario",
    "hookimpl",
    "load_scenario",
    "plan_all",
    "reprice",
    "run",
    "select",
    "write_scenario",
]


def _report_html(report: Report) -> str:
    from physplan.report.html import report_fragment

    return report_fragment(report)


def _scenario_html(scenario: Scenario) -> str:
    from physplan.report.html import scenario_fragment

    return scenario_fragment(scenario)


def _show_in_notebooks() -> None:
    """In an IPython kernel, show reports and scenarios as HTML: plan tables, verdict and drawings (inline SVG).

    The models are plain data and know nothing of HTML; the report layer draws
    them, registered with IPython's HTML formatter by type name, so nothing is
    imported until a notebook displays one.
    """
    ipython = sys.modules.get("IPython")
    shell = ipython.get_ipython() if ipython is not None else None
    if shell is None:
        return
    html = shell.display_formatter.formatters["text/html"]
    html.for_type_by_name("physplan.models.report", "Report", _report_html)
    html.for_type_by_name("physplan.models.scenario", "Scenario", _scenario_html)


_show_in_notebooks()
