"""physplan: physics-based task and motion planning, as a plugin framework.

The public API::

    import physplan
    scenario = physplan.load_scenario("two-rooms")
    plans = physplan.plan_all(scenario)
    report = physplan.run(scenario, physics="pymunk", seed=1)
    physplan.components("propagator")
"""

from __future__ import annotations

import importlib
import importlib.metadata
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from physplan.errors import (
    CapabilityError,
    ComponentNotFound,
    DomainError,
    NotAvailableError,
    PhysicsError,
    PhysplanError,
    PlanningError,
    PluginError,
    PluginLoadError,
    ScenarioError,
    ScenarioValidationError,
)
from physplan.hookspecs import hookimpl

if TYPE_CHECKING:
    from physplan.catalog import bundled_scenarios, load_scenario
    from physplan.models import (
        ActionOutcome,
        ActionSchema,
        ActionStatus,
        Application,
        Atom,
        Bounds,
        Box,
        Disc,
        Domain,
        FixedObstacle,
        GroundAction,
        MotionKind,
        MotionRequest,
        MovableObject,
        Path,
        PlanEvaluation,
        PlanLimits,
        PlanSet,
        PlanStatus,
        Polygon,
        Pose2D,
        Problem,
        Ranking,
        Region,
        RegionKind,
        Report,
        Robot,
        Scenario,
        StepLog,
        TaskPlan,
        Trajectory,
        World,
    )
    from physplan.pipeline import run
    from physplan.planning import plan_all
    from physplan.plugins import get_plugin_manager as get_plugin_manager
    from physplan.registry import KINDS, Component, ComponentKind, Registry

# The rest of the public API is imported on first use (PEP 562), so that a command
# that only plans (``physplan plans``) never loads the physics and plotting stack.
_LAZY = {
    "bundled_scenarios": "physplan.catalog",
    "load_scenario": "physplan.catalog",
    "run": "physplan.pipeline",
    "plan_all": "physplan.planning",
    "get_plugin_manager": "physplan.plugins",
    "KINDS": "physplan.registry",
    "Component": "physplan.registry",
    "ComponentKind": "physplan.registry",
    "Registry": "physplan.registry",
    **dict.fromkeys(
        (
            "ActionOutcome",
            "ActionSchema",
            "ActionStatus",
            "Application",
            "Atom",
            "Bounds",
            "Box",
            "Disc",
            "Domain",
            "FixedObstacle",
            "GroundAction",
            "MotionKind",
            "MotionRequest",
            "MovableObject",
            "Path",
            "PlanEvaluation",
            "PlanLimits",
            "PlanSet",
            "PlanStatus",
            "Polygon",
            "Pose2D",
            "Problem",
            "Ranking",
            "Region",
            "RegionKind",
            "Report",
            "Robot",
            "Scenario",
            "StepLog",
            "TaskPlan",
            "Trajectory",
            "World",
        ),
        "physplan.models",
    ),
}


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'physplan' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_LAZY})


try:
    __version__ = importlib.metadata.version("physplan")
except importlib.metadata.PackageNotFoundError:  # running from a source tree without metadata
    __version__ = "0.0.0"


def components(kind: ComponentKind) -> dict[str, Callable[..., Any]]:
    """Name → factory of every installed component of ``kind``.

    :param kind: one of ``knowledge``, ``planner``, ``propagator``, ``motion``, ``cost``.
    :raises ValueError: for an unknown kind.
    """
    from physplan.plugins import get_plugin_manager
    from physplan.registry import KINDS

    if kind not in KINDS:
        raise ValueError(f"unknown component kind {kind!r}; kinds: {', '.join(KINDS)}")
    return {c.name: c.factory for c in get_plugin_manager().registry(kind)}


def component(kind: ComponentKind, name: str) -> Component:
    """The registered component of ``kind`` called ``name``.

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
    "CapabilityError",
    "Component",
    "ComponentKind",
    "ComponentNotFound",
    "Disc",
    "Domain",
    "DomainError",
    "FixedObstacle",
    "GroundAction",
    "MotionKind",
    "MotionRequest",
    "MovableObject",
    "NotAvailableError",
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
    "Ranking",
    "Region",
    "RegionKind",
    "Registry",
    "Report",
    "Robot",
    "Scenario",
    "ScenarioError",
    "ScenarioValidationError",
    "StepLog",
    "TaskPlan",
    "Trajectory",
    "World",
    "__version__",
    "bundled_scenarios",
    "component",
    "components",
    "hookimpl",
    "load_scenario",
    "plan_all",
    "run",
]
