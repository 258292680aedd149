"""The hooks a physplan plugin implements.

Every hook is a *registration* hook: it receives a :class:`~physplan.plugin.registry.Registry`
for one component kind and hands it named component factories::

    from physplan import hookimpl

    @hookimpl
    def physplan_register_cost_models(registry):
        registry.add("energy", EnergyCost, description="Σ|f|·ρ over every control")

A plugin is any module or object with such functions, published in the
``physplan`` entry-point group (bundled plugins are published the same way).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any, TypeVar

import pluggy

if TYPE_CHECKING:
    from physplan.plugin.registry import ComponentKind, Registry

__all__ = ["PROJECT", "hookimpl", "hookspec", "registration_hooks"]

F = TypeVar("F", bound=Callable[..., Any])

PROJECT = "physplan"
"""The pluggy project name and the entry-point group."""

hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)
"""Marker for the functions of a physplan plugin (``tryfirst``, ``trylast`` and ``wrapper`` work as in pluggy)."""

_KIND_ATTRIBUTE = "physplan_kind"


def _registers(kind: ComponentKind) -> Callable[[F], F]:
    """Mark a hookspec as the registration hook of component ``kind``."""

    def mark(function: F) -> F:
        setattr(function, _KIND_ATTRIBUTE, kind)
        return hookspec(function)

    return mark


def registration_hooks() -> dict[ComponentKind, str]:
    """Component kind → the name of the hook that registers it, read off this module."""
    found: dict[ComponentKind, str] = {}
    for name, value in globals().items():
        kind = getattr(value, _KIND_ATTRIBUTE, None)
        if kind is not None and name.startswith("physplan_"):
            found[kind] = name
    return found


# --- knowledge -------------------------------------------------------------


@_registers("knowledge")
def physplan_register_knowledge_sources(registry: Registry[Any]) -> None:
    """Register loaders that turn scenario files into a :class:`~physplan.Scenario`.

    Each factory builds a :class:`~physplan.plugin.protocols.KnowledgeSource`. Give
    the file suffixes it reads with ``suffixes={".ttl", ".owl"}``; capability
    ``domain-problem`` promises a :class:`~physplan.plugin.protocols.PairLoader`.

    :param registry: the registry of component kind ``"knowledge"``.

    .. versionadded:: 0.1
    """


# --- task planning ---------------------------------------------------------


@_registers("planner")
def physplan_register_task_planners(registry: Registry[Any]) -> None:
    """Register task planners (:class:`~physplan.plugin.protocols.TaskPlanner`).

    Capabilities name the PDDL features supported (``"typing"``,
    ``"negative-preconditions"``, ``"disjunctive-goals"``), what the planner
    returns (``"all-plans"``, ``"shortest"``) and ``"graph"`` for a
    :class:`~physplan.plugin.protocols.GraphPlanner`.

    :param registry: the registry of component kind ``"planner"``.

    .. versionadded:: 0.1
    """


# --- physics ---------------------------------------------------------------


@_registers("propagator")
def physplan_register_propagators(registry: Registry[Any]) -> None:
    """Register physics simulators (:class:`~physplan.plugin.protocols.Propagator`).

    Capabilities state what the engine simulates (``"planar"``: the planar
    state vector; ``"attach"``: joints between the robot and an object,
    :class:`~physplan.plugin.protocols.Attaching`) and features (``"freeze"``;
    ``"exact-state"``: a step depends on the state vector only, which the
    sampling-based motion planners require; ``"reference"``: the engine the
    conformance kit compares others with). Action kinds name the capabilities
    they need; the core matches them.

    :param registry: the registry of component kind ``"propagator"``.

    .. versionadded:: 0.1
    """


# --- motion planning -------------------------------------------------------


@_registers("motion")
def physplan_register_motion_planners(registry: Registry[Any]) -> None:
    """Register motion planners (:class:`~physplan.plugin.protocols.MotionPlanner`).

    Capabilities name the families of motion problem they solve (``"control"``:
    :class:`~physplan.models.problems.ControlProblem`, so every action kind
    that poses one); ``kinds={"move", "push"}`` names action kinds a planner
    plays out whatever their family (a planner that knows what they mean).

    :param registry: the registry of component kind ``"motion"``.

    .. versionadded:: 0.1
    """


# --- costs -----------------------------------------------------------------


@_registers("cost")
def physplan_register_cost_models(registry: Registry[Any]) -> None:
    """Register cost models (:class:`~physplan.plugin.protocols.CostModel`) that price
    actions in named cost components and rank the plans.

    The model's :class:`~physplan.CostSchema` says which cost-term quantities
    each component sums (``object_power`` ...); it prices every action kind
    that measures one of them, and the core checks that before a run.

    :param registry: the registry of component kind ``"cost"``.

    .. versionadded:: 0.1
    """


# --- execution -------------------------------------------------------------


@_registers("executor")
def physplan_register_executors(registry: Registry[Any]) -> None:
    """Register executors: where the actions of a run and the runs of a study execute.

    Each factory takes ``workers`` (how many calls run at once) and its own
    options, and builds a :class:`~physplan.plugin.protocols.Executor` (any
    :class:`concurrent.futures.Executor` is one). Work is submitted as plain,
    picklable data and module-level functions; each task builds its engines
    inside the worker. Capabilities: ``"processes"``, ``"distributed"``.

    :param registry: the registry of component kind ``"executor"``.

    .. versionadded:: 0.2
    """


# --- action kinds ----------------------------------------------------------


@_registers("action")
def physplan_register_action_kinds(registry: Registry[Any]) -> None:
    """Register kinds of action (:class:`~physplan.plugin.protocols.ActionKind`): ``move``, ``push``, ``pull``...

    A kind declares (:class:`~physplan.KindSpec`) the roles of its schemas'
    parameters, the propagator capabilities it needs, the family of motion
    problem it poses and the cost terms it measures; it turns a
    :class:`~physplan.MotionRequest` into that problem, checks the played-out
    outcome and measures its terms. Scenarios name kinds (``pp:motionKind``),
    motion planners solve their families, cost models price their terms' quantities.

    :param registry: the registry of component kind ``"action"``.

    .. versionadded:: 0.3
    """


# --- scenarios ---------------------------------------------------------------


@_registers("scenario")
def physplan_register_scenarios(registry: Registry[Any]) -> None:
    """Register scenario files a plugin ships, by name (``physplan run pull-world``).

    Each factory returns the file's path (a :class:`pathlib.Path`; any
    :class:`~physplan.plugin.protocols.ScenarioFile`); an installed knowledge
    source must read its suffix. ``physplan scenarios`` lists them with the
    bundled ones; a name physplan bundles itself is kept for physplan's file.

    :param registry: the registry of component kind ``"scenario"``.

    .. versionadded:: 0.3
    """


# --- scenario families -------------------------------------------------------


@_registers("family")
def physplan_register_scenario_families(registry: Registry[Any]) -> None:
    """Register families of scenarios that grow with their parameters (``physplan generate corridors``).

    Each factory takes the family's parameters as keyword arguments (give
    their pydantic model with ``options=``, so ``physplan generate NAME
    --PARAMETER VALUE`` and ``physplan scenarios --families`` know them) and
    builds a :class:`~physplan.plugin.protocols.ScenarioFamily`, whose
    ``generate(seed)`` writes one scenario file's text. An installed knowledge
    source must read its ``suffix``.

    :param registry: the registry of component kind ``"family"``.

    .. versionadded:: 0.3
    """
