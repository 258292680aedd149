"""physplan: physics-based task and motion planning, as a plugin framework.

The public API::

    import physplan
    scenario = physplan.load_scenario("two-rooms")
    plans = physplan.plan_all(scenario)
    report = physplan.run(scenario, physics="pymunk", seed=1)
    physplan.components("propagator")
"""

from __future__ import annotations

import importlib.metadata
from collections.abc import Callable
from typing import Any

from physplan.catalog import bundled_scenarios, load_scenario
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
    Override,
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
from physplan.plugins import get_plugin_manager
from physplan.registry import KINDS, Component, ComponentKind, Registry

try:
    __version__ = importlib.metadata.version("physplan")
except importlib.metadata.PackageNotFoundError:  # running from a source tree without metadata
    __version__ = "0.0.0"


def components(kind: ComponentKind) -> dict[str, Callable[..., Any]]:
    """Name → factory of every installed component of ``kind``.

    :param kind: one of ``knowledge``, ``planner``, ``propagator``, ``motion``, ``cost``.
    :raises ValueError: for an unknown kind.
    """
    if kind not in KINDS:
        raise ValueError(f"unknown component kind {kind!r}; kinds: {', '.join(KINDS)}")
    return {c.name: c.factory for c in get_plugin_manager().registry(kind)}


def component(kind: ComponentKind, name: str) -> Component:
    """The registered component of ``kind`` called ``name``.

    :raises ComponentNotFound: listing what is installed.
    """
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
