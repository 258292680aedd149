"""physplan plugin 'up' (bundled, needs ``pip install "physplan[up]"``): Unified Planning both ways.

- **UP engines as physplan task planners**: ``up:NAME`` for each UP planning
  engine installed here that solves typed STRIPS problems (Fast Downward from
  ``up-fast-downward``, SymK from ``up-symk``, pyperplan from ``up-pyperplan``;
  more with ``PHYSPLAN_UP_ENGINES``). Their plans go through physplan's
  justification and trace-class filter (:mod:`physplan_up.planners`);
  ``up:symk`` (top-k) finds every class, the others one plan (``--shortest``).
- **physplan's GraphPlan as a UP engine**: :func:`register` adds
  ``physplan-graphplan`` to UP's factory (:mod:`physplan_up.engine`).

Without unified-planning installed the plugin loads and registers nothing.
Registration imports no UP module (UP takes about two seconds to import): the
engines are found by their packages, and each engine's capabilities are those
its UP class declares, plus ``all-plans`` for the top-k ones (a test keeps the
table below in step with UP's classes).

``PHYSPLAN_UP_ENGINES``
    Comma-separated names of further UP engines (added with ``up.ini`` or by a
    UP extension package) to offer as ``up:NAME``; their capabilities are read
    from UP, which is imported for them.
"""

from __future__ import annotations

import importlib.util
import os
from dataclasses import dataclass
from typing import Any

from physplan import hookimpl

__all__ = ["ENGINES_ENV", "KNOWN_ENGINES", "UpEngineSpec", "available", "physplan_register_task_planners", "register"]

ENGINES_ENV = "PHYSPLAN_UP_ENGINES"


@dataclass(frozen=True)
class UpEngineSpec:
    """A UP planning engine physplan offers as ``up:NAME``."""

    name: str
    package: str
    """Top-level module whose presence means the engine is installed."""
    description: str
    capabilities: frozenset[str]
    top_k: bool = False
    """Whether it enumerates every plan up to a length bound (physplan's ``all-plans``)."""


_CLASSICAL = frozenset({"typing", "negative-preconditions", "disjunctive-goals"})

KNOWN_ENGINES: tuple[UpEngineSpec, ...] = (
    UpEngineSpec("fast-downward", "up_fast_downward", "UP Fast Downward (LAMA): one plan, justified", _CLASSICAL),
    UpEngineSpec(
        "fast-downward-opt",
        "up_fast_downward",
        "UP Fast Downward (A*, LM-cut): one shortest plan",
        _CLASSICAL | {"shortest"},
    ),
    UpEngineSpec(
        "symk",
        "up_symk",
        "UP SymK top-k: every loopless plan up to a length bound, justified and deduplicated",
        _CLASSICAL | {"all-plans"},
        top_k=True,
    ),
    UpEngineSpec("symk-opt", "up_symk", "UP SymK (optimal): one shortest plan", _CLASSICAL | {"shortest"}),
    UpEngineSpec(
        "pyperplan", "up_pyperplan", "UP pyperplan (greedy best-first): one plan, justified", frozenset({"typing"})
    ),
    UpEngineSpec(
        "pyperplan-opt", "up_pyperplan", "UP pyperplan (A*): one shortest plan", frozenset({"typing", "shortest"})
    ),
)
"""The UP engines physplan knows; each is offered when its package is installed."""


def available() -> bool:
    """Whether unified-planning is installed (found, not imported)."""
    return importlib.util.find_spec("unified_planning") is not None


def _installed(package: str) -> bool:
    return importlib.util.find_spec(package) is not None


def _factory(engine: str, top_k: bool, **options: Any) -> Any:
    from physplan_up.planners import UpTaskPlanner

    return UpTaskPlanner(engine, top_k=top_k, **options)


def _extra_specs(names: list[str]) -> list[UpEngineSpec]:
    """Specs of engines named in ``PHYSPLAN_UP_ENGINES``, capabilities read from UP's classes."""
    from physplan_up.capabilities import capabilities_of
    from physplan_up.planners import environment

    factory = environment().factory
    specs = []
    for name in names:
        if name not in factory.engines:
            continue  # not installed: like an absent package, nothing to offer
        capabilities = capabilities_of(factory.engine(name))
        if capabilities:  # an engine that plans no typed STRIPS problem is not offered
            specs.append(UpEngineSpec(name, "", f"UP engine {name}", capabilities))
    return specs


@hookimpl
def physplan_register_task_planners(registry: Any) -> None:
    """Register ``up:NAME`` for every installed UP engine physplan can use (nothing without UP)."""
    if not available():
        return
    specs = [spec for spec in KNOWN_ENGINES if _installed(spec.package)]
    extra = [n.strip() for n in os.environ.get(ENGINES_ENV, "").split(",") if n.strip()]
    known = {spec.name for spec in specs}
    specs += _extra_specs([n for n in extra if n not in known and n != "physplan-graphplan"]) if extra else []
    for spec in specs:
        registry.add(
            f"up:{spec.name}",
            _PlannerFactory(spec.name, spec.top_k),
            description=spec.description,
            capabilities=spec.capabilities,
        )


class _PlannerFactory:
    """Builds the ``up:NAME`` planner; a class (not a lambda) so it pickles."""

    def __init__(self, engine: str, top_k: bool) -> None:
        self.engine = engine
        self.top_k = top_k

    def __call__(self, **options: Any) -> Any:
        return _factory(self.engine, self.top_k, **options)


def register(environment: Any = None) -> str:
    """Add ``physplan-graphplan`` to UP's factory (the global environment by default); returns its name.

    Registering twice changes nothing. Afterwards
    ``OneshotPlanner(name="physplan-graphplan")`` and
    ``AnytimePlanner(name="physplan-graphplan")`` work.

    :raises ModuleNotFoundError: when unified-planning is not installed.
    """
    from unified_planning.environment import get_environment

    from physplan_up.engine import ENGINE_NAME

    factory = (environment or get_environment()).factory
    if ENGINE_NAME not in factory.engines:
        factory.add_engine(ENGINE_NAME, "physplan_up.engine", "GraphplanEngine")
    return ENGINE_NAME
