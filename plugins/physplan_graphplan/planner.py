"""The all-plans GraphPlan task planner (the paper's Section III-D).

``GraphplanPlanner.plans`` returns every trace class of perfectly justified
plans of height ≤ T (``ALL(T)`` of DESIGN.md), each once, in Foata normal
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
from dataclasses import dataclass

from physplan.errors import PlanningError
from physplan.models import Domain, PlanLimits, PlanStatus, Problem, TaskPlan

from physplan_graphplan.graph import PlanningGraph
from physplan_graphplan.grounding import GroundTask, bits, ground
from physplan_graphplan.search import BackwardSearch
from physplan_graphplan.traces import Traces

__all__ = ["GraphplanPlanner", "GraphplanStream", "Solver"]


@dataclass
class _Horizon:
    levels: int
    first: dict[int, int]
    """goal alternative → first level it can be extracted at."""


class Solver:
    """Grounding, graph, search and trace post-processing for one problem.

    :param domain: the STRIPS domain.
    :param problem: the problem with its goal alternatives.
    """

    def __init__(self, domain: Domain, problem: Problem) -> None:
        self.task: GroundTask = ground(domain, problem)
        self.graph = PlanningGraph(self.task)
        self.search = BackwardSearch(self.graph)
        self.traces = Traces(self.task)
        self.nf = self.graph.num_facts

    # -- the horizon rule --------------------------------------------------------

    def horizon(self, *, shortest: bool = False) -> _Horizon:
        """Expand until every reachable alternative is extracted (or, ``shortest``, any one).

        Alternatives that can never be reached are dropped once the graph has
        levelled off and the nogoods memoised at the level-off level stop growing.
        """
        task, graph, search = self.task, self.graph, self.search
        pending = {i for i, g in enumerate(task.goals) if g is not None}
        first: dict[int, int] = {}
        history: dict[int, int] = {}
        k = 0
        while pending:
            graph.expand(k + 1)
            n = graph.leveled_off
            for i in sorted(pending):
                goals = task.goals[i]
                assert goals is not None
                possible = graph.goals_possible(k, goals)
                # one solution decides extractability (classic GraphPlan search, nogoods memoised)
                if possible and search.first(k, goals) is not None:
                    first[i] = k
                    pending.discard(i)
                    continue
                if n is not None and k >= n:
                    if not possible:
                        pending.discard(i)  # absent or mutex in the levelled-off graph: never
                        continue
                    count = search.nogood_count(n)
                    if i in history and history[i] == count:
                        pending.discard(i)  # Blum & Furst: the nogoods at level n stopped growing
                        continue
                    history[i] = count
            if shortest and first:
                break
            if pending:
                k += 1
        return _Horizon(levels=max(first.values()) if first else k, first=first)

    # -- plans ---------------------------------------------------------------------

    def _op_sequence(self, layout: list[int]) -> list[int]:
        nf = self.nf
        return [u - nf for level in layout for u in sorted(bits(level))]

    def _plan(self, steps: tuple[tuple[int, ...], ...], goal: int) -> TaskPlan:
        ops = self.task.ops
        return TaskPlan(steps=tuple(tuple(ops[i].action for i in step) for step in steps), goal=goal)

    def _goal_reached(self, sequence: list[int]) -> int:
        state = self.task.init
        for i in sequence:
            state = self.task.apply(state, self.task.ops[i])
        reached = self.task.satisfied(state)
        assert reached is not None
        return reached

    def _classes(self, levels: int) -> Iterator[tuple[int, tuple[tuple[int, ...], ...]]]:
        """(length, Foata steps) of each class of ``ALL(levels)`` once, by non-decreasing length."""
        task, graph, search = self.task, self.graph, self.search
        roots = []
        for goals in dict.fromkeys(g for g in task.goals if g is not None):
            if graph.goals_possible(levels, goals) and search.solve(levels, goals) is not None:
                roots.append(goals)
        if not roots:
            return
        low = min(search.min_actions(levels, g) for g in roots)
        high = max(search.max_actions(levels, g) for g in roots)
        verdict: dict[tuple[tuple[int, ...], ...], bool] = {}
        # every class of ALL(T) is found laid out as its own Foata form (DESIGN.md), so
        # only Foata-shaped layouts are enumerated
        dependents = [self.traces.dependents(i) for i in range(len(task.ops))]
        for length in range(low, high + 1):
            for goals in roots:
                if not search.lengths(levels, goals) >> length & 1:
                    continue
                for layout in search.layouts(levels, goals, length, 0, dependents):
                    steps = self.traces.foata(self._op_sequence(layout))
                    if steps in verdict:
                        continue
                    keep = len(steps) <= levels and self.traces.perfectly_justified([i for step in steps for i in step])
                    verdict[steps] = keep
                    if keep:
                        yield length, steps

    def has_plan(self, levels: int) -> bool:
        """Whether ``ALL(levels)`` is not empty (stops at the first class)."""
        return next(self._classes(levels), None) is not None

    def all_plans(self, levels: int) -> Iterator[TaskPlan]:
        """``ALL(levels)``: every class once, by (length, actions); lazy per length."""
        ops = self.task.ops
        batch: list[tuple[tuple[str, ...], tuple[tuple[int, ...], ...]]] = []
        current = -1

        def flush() -> Iterator[TaskPlan]:
            batch.sort()
            for _, steps in batch:
                yield self._plan(steps, self._goal_reached([i for step in steps for i in step]))
            batch.clear()

        for length, steps in self._classes(levels):
            if length != current:
                yield from flush()
                current = length
            batch.append((tuple(ops[i].text for step in steps for i in step), steps))
        yield from flush()

    def shortest_plan(self, levels: int) -> Iterator[TaskPlan]:
        """Classic GraphPlan: the first plan found at ``levels`` (no-ops dropped, Foata form)."""
        for goals in self.task.goals:
            if goals is None or not self.graph.goals_possible(levels, goals):
                continue
            layout = self.search.first(levels, goals)
            if layout is not None:
                sequence = self._op_sequence(layout)
                steps = self.traces.foata(sequence)
                yield self._plan(steps, self._goal_reached([i for step in steps for i in step]))
                return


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

    def _shortest_levels(self, solver: Solver) -> int:
        limits = self.limits
        if limits.horizon is None:
            return solver.horizon(shortest=True).levels
        # the first level ≤ horizon with a plan
        for k in range(limits.horizon + 1):
            for goals in solver.task.goals:
                if (
                    goals is not None
                    and solver.graph.goals_possible(k, goals)
                    and solver.search.first(k, goals) is not None
                ):
                    return k
        return int(limits.horizon)

    def _all(self, solver: Solver) -> Iterator[TaskPlan]:
        limits = self.limits
        if limits.horizon is not None:
            self.horizon = limits.horizon
            yield from solver.all_plans(limits.horizon)
            return
        found = solver.horizon()
        levels = found.levels
        if not found.first:
            self.horizon = levels
            return
        # GraphPlan may place a producer in the same level as a consumer whose
        # precondition already held; such a plan's Foata form is one step higher,
        # so ALL(T) can be empty at the paper's T. Then T is the first level with
        # a plan (at most the length of a shortest plan, so this ends).
        while not solver.has_plan(levels):
            levels += 1
        levels += limits.extra_levels
        self.horizon = levels
        yield from solver.all_plans(levels)

    def __iter__(self) -> Iterator[TaskPlan]:
        solver = self.solver = Solver(self.domain, self.problem)
        if self.limits.mode == "shortest":
            self.horizon = self._shortest_levels(solver)
            plans = solver.shortest_plan(self.horizon)
        else:
            plans = self._all(solver)
        for count, plan in enumerate(plans, start=1):
            self.status = PlanStatus.SOLVED
            yield plan
            if self.limits.max_plans is not None and count >= self.limits.max_plans:
                return


class GraphplanPlanner:
    """All-plans GraphPlan (:class:`~physplan.protocols.TaskPlanner`), plus the planning graph as DOT."""

    def plans(self, domain: Domain, problem: Problem, limits: PlanLimits) -> GraphplanStream:
        """Every plan class of ``ALL(T)`` (or the first plan, ``limits.mode == "shortest"``), lazily.

        :raises PlanningError: for an unknown mode.
        :raises DomainError: when the problem names what the domain does not define.
        """
        return GraphplanStream(domain, problem, limits)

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
