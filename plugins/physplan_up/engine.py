"""physplan's all-plans GraphPlan as a Unified Planning engine, ``physplan-graphplan``.

Join it to UP's factory with :func:`physplan_up.register` or an ``up.ini``::

    [engine physplan-graphplan]
    module_name: physplan_up.engine
    class_name: GraphplanEngine

- As a **OneshotPlanner** it returns classic GraphPlan's plan (the first plan
  at the first level where one exists: fewest parallel steps, not always
  fewest actions, hence ``SOLVED_SATISFICING``) as a ``SequentialPlan``.
- As an **AnytimePlanner** it yields every trace class of perfectly justified
  plans up to the horizon (``ALL(T)``), each once, as a ``PartialOrderPlan``
  whose edges are the dependence relation between its actions (so its
  linearisations are exactly the class's plans); the last result carries the
  final status.

Parameters (``params={...}``): ``horizon`` (levels T), ``extra_levels``
(added to the default horizon), ``max_plans`` (anytime: stop after so many).

Supported kind: action-based problems with flat or hierarchical typing,
negative conditions and disjunctive conditions. physplan's goal may be a
disjunction (its alternatives), its preconditions may not: a disjunctive
precondition, like a negative goal, is refused with UP's
``UPUnsupportedProblemTypeError`` when the problem is solved. Problems of any
other kind (numbers, time, conditional effects, quality metrics...) are
refused by UP's own check (``UPUsageError``) before the engine sees them.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from typing import IO, Any

import physplan
from physplan.models import GroundAction, PlanLimits, TaskPlan
from physplan.planning.traces import PlanTraces
from unified_planning.engines import Credits, Engine, LogLevel, LogMessage, PlanGenerationResult
from unified_planning.engines import PlanGenerationResultStatus as Status
from unified_planning.engines.mixins import AnytimePlannerMixin, OneshotPlannerMixin
from unified_planning.model import ProblemKind
from unified_planning.plans import ActionInstance, PartialOrderPlan

from physplan_up.convert import UpNames, from_up

__all__ = ["ENGINE_NAME", "GraphplanEngine"]

ENGINE_NAME = "physplan-graphplan"
"""The name the engine is registered under in UP's factory."""

_CREDITS = Credits(
    name=ENGINE_NAME,
    author="physplan developers",
    contact="see the physplan distribution's metadata",
    website="https://pypi.org/project/physplan/",
    license="MIT",
    short_description="All-plans GraphPlan: every trace class of perfectly justified plans.",
    long_description="physplan's GraphPlan returns every alternative task plan up to the horizon "
    "(perfectly justified, one per trace class, in Foata normal form), not only the shortest.",
)


class GraphplanEngine(Engine, OneshotPlannerMixin, AnytimePlannerMixin):  # type: ignore[misc]
    """The ``physplan-graphplan`` UP engine (see the module docstring).

    :param horizon: number of levels T; None for the paper's rule.
    :param extra_levels: levels added to the default horizon.
    :param max_plans: for the anytime planner, stop after this many classes.
    """

    def __init__(self, horizon: int | None = None, extra_levels: int = 0, max_plans: int | None = None) -> None:
        Engine.__init__(self)
        OneshotPlannerMixin.__init__(self)
        AnytimePlannerMixin.__init__(self)
        # PlanLimits checks the values (negative horizons and so on) with one clear message
        self._limits = PlanLimits(horizon=horizon, extra_levels=extra_levels, max_plans=max_plans)

    @property
    def name(self) -> str:
        return ENGINE_NAME

    @staticmethod
    def supported_kind() -> ProblemKind:
        kind = ProblemKind(version=2)
        kind.set_problem_class("ACTION_BASED")
        kind.set_typing("FLAT_TYPING")
        kind.set_typing("HIERARCHICAL_TYPING")
        kind.set_conditions_kind("NEGATIVE_CONDITIONS")
        kind.set_conditions_kind("DISJUNCTIVE_CONDITIONS")
        return kind

    @staticmethod
    def supports(problem_kind: ProblemKind) -> bool:
        return bool(problem_kind <= GraphplanEngine.supported_kind())

    @staticmethod
    def get_credits(**kwargs: Any) -> Credits:
        return _CREDITS

    # -- planning -------------------------------------------------------------

    def _plans(self, problem: Any, mode: str, timeout: float | None) -> tuple[Iterator[TaskPlan], PlanTraces, UpNames]:
        if timeout is not None:
            warnings.warn(f"{ENGINE_NAME} does not support timeout; it runs to the end", stacklevel=3)
        domain, converted, names = from_up(problem)
        limits = self._limits.model_copy(update={"mode": mode})
        planner = physplan.component("planner", "graphplan").create()
        return iter(planner.plans(domain, converted, limits)), PlanTraces(domain, converted), names

    def _solve(
        self,
        problem: Any,
        heuristic: Any = None,
        timeout: float | None = None,
        output_stream: IO[str] | None = None,
    ) -> PlanGenerationResult:
        if heuristic is not None:
            warnings.warn(f"{ENGINE_NAME} does not support custom heuristics", stacklevel=2)
        plans, _, names = self._plans(problem, "shortest", timeout)
        plan = next(plans, None)
        if plan is None:
            return PlanGenerationResult(Status.UNSOLVABLE_PROVEN, None, self.name, log_messages=_unsolvable())
        return PlanGenerationResult(Status.SOLVED_SATISFICING, names.plan(plan.actions), self.name)

    def _get_solutions(
        self,
        problem: Any,
        timeout: float | None = None,
        output_stream: IO[str] | None = None,
    ) -> Iterator[PlanGenerationResult]:
        plans, traces, names = self._plans(problem, "all", timeout)
        held: TaskPlan | None = None
        for plan in plans:
            if held is not None:
                yield PlanGenerationResult(Status.INTERMEDIATE, partial_order(held, traces, names), self.name)
            held = plan
        if held is None:
            yield PlanGenerationResult(Status.UNSOLVABLE_PROVEN, None, self.name, log_messages=_unsolvable())
        else:
            yield PlanGenerationResult(Status.SOLVED_SATISFICING, partial_order(held, traces, names), self.name)


def _unsolvable() -> list[LogMessage]:
    return [LogMessage(LogLevel.INFO, "no plan within the horizon (the planning graph levelled off, or T was set)")]


def partial_order(plan: TaskPlan, traces: PlanTraces, names: UpNames) -> PartialOrderPlan:
    """A trace class as a UP partial-order plan: an edge between dependent actions, earlier to later.

    Only the covering edges are kept (a dependent pair already ordered through
    a third action gets none), so the graph is the class's Hasse diagram.
    """
    actions: list[GroundAction] = list(plan.actions)
    instances: list[ActionInstance] = [names.instance(a) for a in actions]
    before: list[set[int]] = [set() for _ in actions]  # transitive predecessors
    edges: dict[int, list[int]] = {i: [] for i in range(len(actions))}
    for j in range(len(actions)):
        direct = [i for i in range(j) if traces.depends(actions[i], actions[j])]
        for i in direct:
            before[j] |= before[i] | {i}
        for i in direct:
            if not any(i in before[k] for k in direct if k != i):
                edges[i].append(j)
    adjacency = {instances[i]: [instances[j] for j in targets] for i, targets in edges.items()}
    return PartialOrderPlan(adjacency, names.environment)
