"""One problem's planning graph and the searches over it: the horizon rule, extraction, the all-plans DAG and counting.

:class:`Solver` holds the grounded task, its planning graph and memoised nogoods;
the planner (:mod:`physplan_graphplan.planner`) streams its plans and the DOT
writer (:mod:`physplan_graphplan.dot`) draws its graph.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

from physplan.models import Domain, PlanLimits, PlanStatus, Problem, TaskPlan
from physplan.work_limits import work_limit

from physplan_graphplan.extraction import Extractor, NogoodTable
from physplan_graphplan.graph import PlanningGraph
from physplan_graphplan.grounding import GroundTask, bits, ground
from physplan_graphplan.search import TOP, FoataSearch, Node
from physplan_graphplan.symmetry import Symmetry
from physplan_graphplan.traces import Traces

__all__ = ["PlanCount", "Solver", "decide_levels"]


@dataclass
class _Horizon:
    levels: int
    first: dict[int, int]
    """goal alternative → first level it can be extracted at."""


class Solver:
    """Grounding, graph, extraction, all-plans search and trace checks for one problem.

    :param domain: the STRIPS domain.
    :param problem: the problem with its goal alternatives.
    :param limits: bound the grounding (``max_ground_actions``, ``max_grounding_steps``).
    """

    def __init__(self, domain: Domain, problem: Problem, limits: PlanLimits | None = None) -> None:
        self.task: GroundTask = ground(domain, problem, limits)
        self.graph = PlanningGraph(self.task)
        self.traces = Traces(self.task)
        self.symmetry = Symmetry(self.task, domain, problem)
        self.extractor = Extractor(self.graph, self.symmetry)
        self.search = FoataSearch(self.graph, self.traces.all_dependents(), self.extractor)
        self.nf = self.graph.num_facts

    # -- the horizon rule --------------------------------------------------------

    def horizon(self, *, shortest: bool = False) -> _Horizon:
        """Expand until every reachable alternative is extracted (or, ``shortest``, any one).

        An alternative is given up when it is absent or mutex in the levelled-off
        graph, or when the nogoods memoised at the level-off level stop growing and
        the nogoods of the levelled-off levels are shown to be a fixpoint containing it.
        """
        task, graph, extractor = self.task, self.graph, self.extractor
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
                if possible and extractor.solvable(k, goals):
                    first[i] = k
                    pending.discard(i)
                    continue
                if n is not None and k >= n:
                    if not possible:
                        pending.discard(i)  # absent or mutex in the levelled-off graph: never
                        continue
                    count = extractor.nogoods.count(n)
                    if history.get(i) == count and self._never(n, goals):
                        pending.discard(i)
                        continue
                    history[i] = count
            if shortest and first:
                break
            if pending:
                k += 1
        return _Horizon(levels=max(first.values()) if first else k, first=first)

    @property
    def monotone(self) -> bool:
        """Whether no action deletes a fact any action adds (the paper's domain: a push deletes only ``in``).

        Then every action of a perfectly justified plan adds a fact that was
        never true before it (one adding only what already holds could be
        dropped, and nothing added is ever deleted), so plans are no longer
        than the facts that can be added, and the number of plans is finite.
        """
        added = 0
        for op in self.task.ops:
            added |= op.add
        return all(not op.delete & added for op in self.task.ops)

    def _never(self, n: int, goals: int) -> bool:
        """Whether the nogoods of levels ≥ ``n`` (the graph levelled off at ``n``) prove ``goals`` unreachable.

        The levels from ``n`` on are identical, so a family of nogoods in which every
        member fails one level up *because of other members* fails at every level
        (induction on the level). Members are dropped until the family is such a
        fixpoint; ``goals`` is unreachable if it still contains one of them.
        """
        extractor = self.extractor
        family = set(extractor.nogoods.nogoods(n))
        key = goals
        if extractor.symmetry is not None:
            key = extractor.symmetry.canonical_facts(goals)[0]
        while True:
            table = NogoodTable()
            for ng in family:
                table.add(ng)
            unsupported = {ng for ng in family if not self._supported(n + 1, ng, table)}
            if not unsupported:
                break
            family -= unsupported
        return any(not ng & ~key for ng in family)

    def _supported(self, k: int, goals: int, table: NogoodTable) -> bool:
        """Whether every GraphPlan assignment of ``goals`` at level ``k`` leads to subgoals containing a member
        of ``table`` (up to symmetry)."""
        graph = self.graph
        level = graph.level(k)
        below = graph.level(k - 1).facts
        mutex = level.node_mutex
        assert mutex is not None
        symmetry = self.extractor.symmetry

        def covered(sub: int) -> bool:
            if symmetry is not None:
                sub = symmetry.canonical_facts(sub)[0]
            return bool(table.find(sub))

        order = list(bits(goals))
        cands = []
        for g in order:
            options = [g] if below >> g & 1 else []
            options.extend(bits(graph.adders[g] & level.nodes & graph.op_nodes))
            cands.append(options)
        stack = [(0, 0, 0, 0, 0)]
        while stack:
            i, chosen, blocked, done, sub = stack.pop()
            while i < len(order) and done >> order[i] & 1:
                i += 1
            if i == len(order):
                if not covered(sub):
                    return False
                continue
            for v in cands[i]:
                if blocked >> v & 1:
                    continue
                stack.append((i + 1, chosen | 1 << v, blocked | mutex[v], done | graph.add[v], sub | graph.pre[v]))
        return True

    # -- plans ---------------------------------------------------------------------

    def _plan(self, steps: tuple[tuple[int, ...], ...], goal: int) -> TaskPlan:
        ops = self.task.ops
        return TaskPlan(steps=tuple(tuple(ops[i].action for i in step) for step in steps), goal=goal)

    def _state_after(self, sequence: list[int]) -> int:
        """The state the ops of ``sequence`` lead to from the initial state."""
        state = self.task.init
        for i in sequence:
            state = self.task.apply(state, self.task.ops[i])
        return state

    def _goal_reached(self, sequence: list[int]) -> int:
        reached = self.task.satisfied(self._state_after(sequence))
        assert reached is not None
        return reached

    def roots(self, levels: int) -> list[Node]:
        """The DAG roots of the goal alternatives that have a Foata layout within ``levels`` levels."""
        found = []
        for goals in dict.fromkeys(g for g in self.task.goals if g is not None):
            if self.graph.goals_possible(levels, goals):
                node = self.search.node(levels, goals, TOP)
                if node is not None:
                    found.append(node)
        return found

    def _classes(self, levels: int) -> Iterator[tuple[int, tuple[tuple[int, ...], ...]]]:
        """(length, Foata steps) of each class of ``ALL(levels)`` once, by (length, actions)."""
        roots = self.roots(levels)
        lengths = 0
        for root in roots:
            lengths |= root.lengths
        for length in bits(lengths):
            for steps in self.search.layouts(roots, length):
                if self.traces.perfectly_justified([i for step in steps for i in step]):
                    yield length, steps

    def has_plan(self, levels: int) -> bool:
        """Whether ``ALL(levels)`` is not empty: some plan of height ≤ ``levels`` exists.

        Any plan contains a perfectly justified one of no greater height, so a live root is enough.
        """
        return bool(self.roots(levels))

    def all_plans(self, levels: int) -> Iterator[TaskPlan]:
        """``ALL(levels)``: every class once, by (length, actions), each computed when it is asked for."""
        for _, steps in self._classes(levels):
            yield self._plan(steps, self._goal_reached([i for step in steps for i in step]))

    def count(self, levels: int) -> tuple[int, int]:
        """(classes, linearisations) of ``ALL(levels)``, without building the plans.

        With object symmetries, one class per group of symmetric ones is checked
        and weighted by the group's size (perfect justification, the goal reached
        and the number of linearisations are the same for every class of a group).
        """
        roots = self.roots(levels)
        symmetry = self.symmetry
        cells = tuple(frozenset(c) for c in symmetry.cells) if symmetry.cells else ()
        if cells:
            self.search.object_index = symmetry.index
        root_goals = [root.goals for root in roots]
        classes = 0
        linear = 0
        for index, steps, weight in self.search.weighted_layouts(roots, cells, symmetry.choice_key):
            sequence = [i for step in steps for i in step]
            if not self.traces.perfectly_justified(sequence):
                continue
            state = self._state_after(sequence)
            if any(not goals & ~state for goals in root_goals[:index]):
                continue  # found under an earlier root too: counted there
            classes += weight
            linear += weight * self.traces.linearisations(sequence)
        return classes, linear

    def shortest_plan(self, levels: int) -> Iterator[TaskPlan]:
        """Classic GraphPlan: the first plan found at ``levels`` (no-ops dropped, Foata form)."""
        for goals in self.task.goals:
            if goals is None or not self.graph.goals_possible(levels, goals):
                continue
            layout = self.extractor.solution(levels, goals)
            if layout is not None:
                sequence = [u - self.nf for level in layout for u in sorted(bits(level >> self.nf << self.nf))]
                steps = self.traces.foata(sequence)
                yield self._plan(steps, self._goal_reached([i for step in steps for i in step]))
                return


@dataclass(frozen=True)
class PlanCount:
    """How many plans ``ALL(T)`` holds, counted without listing them."""

    horizon: int | None
    """The levels searched (T); None if never decided."""
    status: PlanStatus
    classes: int
    """Trace classes (each a perfectly justified plan in Foata form)."""
    linearisations: int
    """Sequential plans: the linearisations of every class together."""


def decide_levels(solver: Solver, limits: PlanLimits) -> tuple[int, bool]:
    """(the horizon T for ``limits`` in mode ``all``, whether a plan can exist).

    Without a plan (no goal alternative can ever be reached) T is the level at which that was proved.
    """
    levels, possible, _ = decide_horizon(solver, limits)
    return levels, possible


def decide_horizon(solver: Solver, limits: PlanLimits) -> tuple[int, bool, str]:
    """:func:`decide_levels` and a sentence saying which plans the horizon covers and which it cut.

    The paper's rule stops at the first level where every goal alternative can
    be extracted, which drops the longer plans to an alternative a shorter
    plan already reaches (a corridor with two boxes behind one with one). So,
    in a *monotone* domain (:attr:`Solver.monotone`: finitely many plans), the
    default horizon then grows by ``limits.probe`` levels at a time while that
    brings new plans: it stops at a level T where ALL(T + probe) = ALL(T). A
    domain that deletes what it adds can have longer and longer plans (pick,
    drop, pick again): its horizon stays the paper's and the note says so. A
    given horizon is probed once, to say how many plans it cut.
    """
    if limits.horizon is not None:
        levels = limits.horizon
        note = f"horizon {levels} (given)"
        if limits.probe and solver.monotone and solver.has_plan(levels + limits.probe):
            have, more = solver.count(levels)[0], solver.count(levels + limits.probe)[0]
            if more > have:
                note += (
                    f": it cuts at least {more - have} plan{'s' if more - have > 1 else ''} of height up to "
                    f"{levels + limits.probe} (--horizon {levels + limits.probe} or more to get them)"
                )
        return levels, True, note
    found = solver.horizon()
    levels = found.levels
    if not found.first:
        return levels, False, f"no plan: no goal alternative can be reached (proved at level {levels})"
    # GraphPlan may place a producer in the same level as a consumer whose
    # precondition already held; such a plan's Foata form is one step higher,
    # so ALL(T) can be empty at the paper's T. Then T is the first level with
    # a plan (at most the length of a shortest plan, so this ends).
    while not solver.has_plan(levels):
        levels += 1
    paper = levels
    note = f"horizon {levels} (the paper's rule)"
    if limits.probe and not solver.monotone:
        note += "; actions delete what others add, so longer plans may exist (--extra-levels K searches K more levels)"
    elif limits.probe:
        have = solver.count(levels)[0]
        first = have
        ceiling = work_limit("graph_levels").value
        capped = False
        while True:
            if levels + limits.probe > ceiling:
                capped = True  # the growth is work too: it stops at the documented limit, and says so
                break
            more = solver.count(levels + limits.probe)[0]
            if more == have:
                break
            levels, have = levels + limits.probe, more
        if levels > paper:
            note = (
                f"horizon {levels}: the paper's rule gave {paper} ({first} plans); longer plans to the same "
                f"goals made it grow to {levels} ({have} plans)"
            )
        if capped:
            note += (
                f"; it stopped growing at the work limit of {ceiling:,} planning-graph levels, so longer plans "
                f"may exist (raise it with {work_limit('graph_levels').variable}=N)"
            )
        else:
            note += f"; no more plans up to height {levels + limits.probe} (probed)"
    if limits.extra_levels:
        note += f", plus {limits.extra_levels} extra level{'s' if limits.extra_levels > 1 else ''}"
    return levels + limits.extra_levels, True, note
