"""The hooks a physplan plugin implements.

Every hook is a *registration* hook: it receives a :class:`~physplan.registry.Registry`
for one component kind and hands it named component factories::

    from physplan import hookimpl

    @hookimpl
    def physplan_register_cost_models(registry):
        registry.add("energy", EnergyCost, description="Σ|f|·ρ over every control")

A plugin is any module or object with such functions, published in the
``physplan`` entry-point group (bundled plugins are published the same way).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import pluggy

if TYPE_CHECKING:
    from physplan.registry import Registry

__all__ = ["PROJECT", "hookimpl", "hookspec"]

PROJECT = "physplan"
"""The pluggy project name and the entry-point group."""

hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)
"""Marker for the functions of a physplan plugin."""


# --- knowledge -------------------------------------------------------------


@hookspec
def physplan_register_knowledge_sources(registry: Registry) -> None:
    """Register loaders that turn scenario files into a :class:`~physplan.Scenario`.

    Each factory builds a :class:`~physplan.protocols.KnowledgeSource`. The
    capabilities are the file suffixes it reads, e.g. ``{".ttl", ".owl"}``.

    :param registry: the registry of component kind ``"knowledge"``.

    .. versionadded:: 0.1
    """


# --- task planning ---------------------------------------------------------


@hookspec
def physplan_register_task_planners(registry: Registry) -> None:
    """Register task planners (:class:`~physplan.protocols.TaskPlanner`).

    Capabilities name the PDDL features supported: ``"typing"``,
    ``"negative-preconditions"``, ``"disjunctive-goals"``, ``"all-plans"``.

    :param registry: the registry of component kind ``"planner"``.

    .. versionadded:: 0.1
    """


# --- physics ---------------------------------------------------------------


@hookspec
def physplan_register_propagators(registry: Registry) -> None:
    """Register physics simulators (:class:`~physplan.protocols.Propagator`).

    Capabilities state the dimensionality (``"2d"``) and features
    (``"freeze"``, ``"exact-state"``).

    :param registry: the registry of component kind ``"propagator"``.

    .. versionadded:: 0.1
    """


# --- motion planning -------------------------------------------------------


@hookspec
def physplan_register_motion_planners(registry: Registry) -> None:
    """Register motion planners (:class:`~physplan.protocols.MotionPlanner`).

    Capabilities name the motion kinds they execute: ``"move"``, ``"push"``.

    :param registry: the registry of component kind ``"motion"``.

    .. versionadded:: 0.1
    """


# --- costs -----------------------------------------------------------------


@hookspec
def physplan_register_cost_models(registry: Registry) -> None:
    """Register cost models (:class:`~physplan.protocols.CostModel`) that price
    actions and rank the plans.

    :param registry: the registry of component kind ``"cost"``.

    .. versionadded:: 0.1
    """
