"""The all-plans GraphPlan task planner (the paper's Section III-D).

``GraphplanPlanner.plans`` returns every trace class of perfectly justified
plans of height ≤ T (``ALL(T)``, docs/plugins/task-planner.md), each once, in Foata normal
form, listed by (length, actions); ``mode="shortest"`` is classic GraphPlan
(the first plan found at the first level where one exists).

The horizon T is by default the first level at which every goal alternative
that can be reached at all appears without mutex and can be extracted (an
alternative is given up when the graph and the memoised nogoods level off),
plus ``extra_levels``; ``horizon`` sets it explicitly. In the rare case where
``ALL(T)`` is empty at that level (GraphPlan let a producer share a level with
a consumer whose precondition already held, which the trace dependence
forbids) T grows to the first level with a plan before ``extra_levels`` is added.
"""

from __future__ import annotations

from collections.abc import Iterator

from physplan.errors import PlanningError
from physplan.models import Domain, PlanLimits, PlanStatus, Problem, TaskPlan

from physplan_graphplan.solver import PlanCount, Solver, decide_horizon, decide_levels

__all__ = ["GraphplanPlanner", "GraphplanStream"]


class GraphplanStream:
    """The lazy plan stream of one :meth:`GraphplanPlanner.plans` call.

    Nothing is computed until iteration starts. ``horizon`` is set once the
    horizon is decided; ``status`` is ``solved`` as soon as a plan is yielded and
    final when the stream is exhausted.
    """

    def __init__(self, domain: Domain, problem: Problem, limits: PlanLimits) -> None:
        if limits.mode not in ("all", "shortest"):
            raise PlanningError(f"graphplan: unknown mode {limits.mode!r}; modes: all, shortest")
        self.domain = domain
        self.problem = problem
        self.limits = limits
        self.horizon: int | None = None
        self.status: PlanStatus = PlanStatus.UNSOLVABLE
        self.solver: Solver | None = None
        self.note = ""
        """Which plans the horizon covers and which it (or ``max_plans``) cut, once the stream is exhausted."""

    def _shortest_levels(self, solver: Solver) -> int:
        limits = self.limits
        if limits.horizon is None:
            return solver.horizon(shortest=True).levels
        # the first level ≤ horizon with a plan
        for k in range(limits.horizon + 1):
            for goals in solver.task.goals:
                if goals is not None and solver.graph.goals_possible(k, goals) and solver.extractor.solvable(k, goals):
                    return k
        return int(limits.horizon)

    def _all(self, solver: Solver) -> Iterator[TaskPlan]:
        levels, possible, self.note = decide_horizon(solver, self.limits)
        self.horizon = levels
        if possible:
            yield from solver.all_plans(levels)

    def __iter__(self) -> Iterator[TaskPlan]:
        solver = self.solver = Solver(self.domain, self.problem, self.limits)
        if self.limits.mode == "shortest":
            self.horizon = self._shortest_levels(solver)
            plans = solver.shortest_plan(self.horizon)
        else:
            plans = self._all(solver)
        plans = iter(plans)
        for count, plan in enumerate(plans, start=1):
            self.status = PlanStatus.SOLVED
            yield plan
            if self.limits.max_plans is not None and count >= self.limits.max_plans:
                # One more plan is cheap to ask for (the walk is lazy); counting them all may not be (2^n).
                if self.limits.mode == "all" and next(plans, None) is not None:
                    self.note += (
                        f"; --max-plans {count} kept the first {count} plans, and there are more "
                        "('physplan plans --count' counts them)"
                    )
                return


class GraphplanPlanner:
    """All-plans GraphPlan (:class:`~physplan.plugin.protocols.TaskPlanner`), plus the planning graph as DOT."""

    def plans(self, domain: Domain, problem: Problem, limits: PlanLimits) -> GraphplanStream:
        """Every plan class of ``ALL(T)`` (or the first plan, ``limits.mode == "shortest"``), lazily.

        :raises PlanningError: for an unknown mode.
        :raises DomainError: when the problem names what the domain does not define.
        """
        return GraphplanStream(domain, problem, limits)

    def count(self, domain: Domain, problem: Problem, limits: PlanLimits) -> PlanCount:
        """How many classes ``ALL(T)`` has and how many sequential plans they stand for (capability ``count``).

        ``limits.max_plans`` is ignored: everything is counted, nothing is listed.

        :raises PlanningError: for a mode other than ``all``.
        """
        if limits.mode != "all":
            raise PlanningError(f"graphplan: only mode 'all' can be counted, not {limits.mode!r}")
        solver = Solver(domain, problem, limits)
        levels, possible = decide_levels(solver, limits)
        classes, linear = solver.count(levels) if possible else (0, 0)
        status = PlanStatus.SOLVED if classes else PlanStatus.UNSOLVABLE
        return PlanCount(horizon=levels, status=status, classes=classes, linearisations=linear)

    def graph_dot(
        self, domain: Domain, problem: Problem, limits: PlanLimits, *, noops: bool = True, mutexes: bool = False
    ) -> str:
        """The planning graph up to the horizon as Graphviz DOT, the plans' actions highlighted.

        :param noops: draw the no-op actions.
        :param mutexes: draw the mutex pairs as dashed red edges.
        """
        from physplan_graphplan.dot import render_dot

        stream = GraphplanStream(domain, problem, limits)
        plans = list(stream)
        assert stream.solver is not None
        assert stream.horizon is not None
        return render_dot(stream.solver, stream.horizon, plans, noops=noops, mutexes=mutexes)
