"""Evaluating the plans: every one of them (``exhaustive``) or the most promising first (``best-first``).

Both modes play the plans' prefix tree through a
:class:`~physplan.physics.lazy.LazyTree` (physically identical actions are
played once, a failure is reused by every plan that reaches it from the same
state) and price every plan's floor, what it costs at least before any physics
(:class:`~physplan.physics.floors.FloorChains`, priced by the cost model).

**Best-first** keeps every open plan in a priority queue by the key of its
*bound*: the cost of its played actions plus the floors of the others, scored
with the cost model's :class:`~physplan.LinearScore`. It plays the next
actions of the ``search_width`` best plans, re-prices their bounds, and stops
when the best open bound loses to the best complete feasible plan (the
incumbent): every open plan is then *pruned by its bound*. Plans that contain
an action its kind refuses from every state are *pruned by a nogood* before
anything is played. The incumbent is then the plan the cost model's ranking
chooses among all plans, and the search proves it when the floors held on
every action it played (docs/performance.md, "Why best-first is exact").

A cost model whose ranking cannot be bounded (the paper's α, whose maxima run
over every plan's played-out costs) gets no bound pruning: best-first then
plays every plan that no nogood prunes, so that it still chooses what the
exhaustive mode chooses.
"""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

from physplan import interrupts
from physplan.costs.bounds import add_costs, component_floors, linear_score
from physplan.costs.pricing import action_costs, price_plan
from physplan.models import (
    ActionOutcome,
    ActionStatus,
    CostBreakdown,
    CostSchema,
    LinearScore,
    PlanEvaluation,
    RunOptions,
    SearchPoint,
    TaskPlan,
)
from physplan.physics.floors import FloorChains
from physplan.physics.lazy import LazyTree
from physplan.physics.playout import Progress, ProgressEvent
from physplan.plugin.protocols import CostModel

__all__ = ["SearchOutcome", "evaluate_plans"]

Key = tuple[float, int, tuple[str, ...]]


@dataclass
class SearchOutcome:
    """What evaluating the plans gave, before the cost model ranks them."""

    evaluations: list[PlanEvaluation]
    score: LinearScore | None
    incumbent: int | None
    """Plan id of the best complete feasible plan under ``score`` (best-first with a bounded ranking)."""
    stopped: str = ""
    interrupt: BaseException | None = None
    """Ctrl-C or a signal that stopped the run (the caller re-raises it after reporting)."""
    record: list[SearchPoint] = field(default_factory=list)
    violations: list[str] = field(default_factory=list)
    margins: dict[str, float] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)


@dataclass
class _Plan:
    index: int
    plan_id: int
    plan: TaskPlan
    path: list[int]
    floor: CostBreakdown
    nogood: str | None = None
    verdict: str = "open"
    """open, feasible, infeasible, nogood, bound, not_reached"""
    reason: str | None = None
    bound: dict[str, float] = field(default_factory=dict)
    score: float | None = None


class _Stop:
    """When the run must stop early: a total propagation budget, a wall-clock limit."""

    def __init__(self, opts: RunOptions, lazy: LazyTree) -> None:
        self.budget = opts.search_budget
        self.deadline = None if opts.time_limit is None else time.monotonic() + opts.time_limit
        self.limit = opts.time_limit
        self.lazy = lazy

    def why(self) -> str:
        if self.budget is not None and self.lazy.propagations >= self.budget:
            return f"the search budget of {self.budget} propagations was spent"
        if self.deadline is not None and time.monotonic() >= self.deadline:
            return f"the time limit of {self.limit:g} s ran out"
        return ""


class _Evaluator:
    """The bookkeeping both modes share: node costs, floors, plan bounds and evaluations."""

    def __init__(
        self,
        plans: Sequence[TaskPlan],
        lazy: LazyTree,
        floors: FloorChains,
        *,
        model: CostModel,
        schema: CostSchema,
        label: str,
    ) -> None:
        self.lazy = lazy
        self.floors = floors
        self.model = model
        self.schema = schema
        self.label = label
        self.tree = lazy.tree
        self._costs: dict[int, CostBreakdown] = {}
        self._floor_costs: dict[tuple[int | None, int], CostBreakdown] = {}
        self.violations: list[str] = []
        self.margins: dict[str, float] = {}
        """Term → the smallest measured value over its floor among the actions played."""
        self._checked: set[int] = set()
        lazy.on_settle = self._settled
        self.plans = [
            _Plan(i, i + 1, plan, self.tree.path(self.tree.leaves[i]), CostBreakdown()) for i, plan in enumerate(plans)
        ]
        for record in self.plans:
            record.floor = CostBreakdown.of(self.bound_totals(record, None))

    def _settled(self, index: int) -> None:
        """A node's outcome is known: check it against its floor (once per node actually played)."""
        outcome = self.tree.nodes[index].outcome
        if outcome is None or outcome.status is not ActionStatus.SOLVED or index in self._checked:
            return
        self._checked.add(index)
        for term, ratio in self.floors.margins(index, outcome).items():
            self.margins[term] = min(ratio, self.margins.get(term, ratio))
        for problem in self.floors.violations(index, outcome):
            if problem not in self.violations:
                self.violations.append(problem)

    def node_costs(self, index: int) -> CostBreakdown:
        """The cost model's price of node ``index``'s outcome."""
        found = self._costs.get(index)
        if found is None:
            outcome = self.tree.nodes[index].outcome
            assert outcome is not None
            found = self._costs[index] = action_costs(self.model, self.schema, outcome, self.label)
        return found

    def floor_costs(self, frontier: int | None, index: int) -> CostBreakdown:
        """The floors of node ``index``'s cost components when ``frontier`` is the last node known exactly."""
        key = (frontier, index)
        found = self._floor_costs.get(key)
        if found is None:
            node = self.tree.nodes[index]
            kind, _ = self.lazy.roles(node.action)
            spec = None if kind is None else self.lazy.kind(kind).spec
            floor = self.floors.floor(frontier, index)
            found = component_floors(
                self.model, self.schema, action=node.action, kind=kind, spec=spec, terms=floor.terms, label=self.label
            )
            self._floor_costs[key] = found
        return found

    def progress_of(self, record: _Plan) -> tuple[int, int | None, bool | None]:
        """(actions played along the plan, its frontier node, feasible: True/False when complete, else None)."""
        frontier: int | None = None
        for count, index in enumerate(record.path):
            outcome = self.tree.nodes[index].outcome
            if outcome is None:
                return count, frontier, None
            if outcome.status is not ActionStatus.SOLVED:
                return count + 1, index, False
            frontier = index
        return len(record.path), frontier, True

    def bound_totals(self, record: _Plan, frontier: int | None) -> dict[str, float]:
        """Each component's bound: the played actions' costs down to ``frontier``, the floors of the rest."""
        parts: list[CostBreakdown] = []
        below = frontier is None
        for index in record.path:
            if below:
                parts.append(self.floor_costs(frontier, index))
            else:
                parts.append(self.node_costs(index))
                below = index == frontier
        return add_costs(self.schema, parts)

    def outcomes(self, record: _Plan) -> tuple[ActionOutcome, ...]:
        """The outcomes known along the plan, from its first action until the first one not played."""
        found: list[ActionOutcome] = []
        for index in record.path:
            outcome = self.tree.nodes[index].outcome
            if outcome is None:
                break
            found.append(outcome)
        return tuple(found)

    def evaluation(self, record: _Plan) -> PlanEvaluation:
        """The plan priced: played out, or pruned with the reason and what it played before."""
        priced = price_plan(
            record.plan_id, record.plan, self.outcomes(record), self.model, self.schema, label=self.label
        )
        update: dict[str, object] = {"floor": record.floor}
        if record.verdict in ("nogood", "bound", "not_reached"):
            update["pruned"] = record.reason
        return priced.model_copy(update=update)


def _units(schema: CostSchema, totals: dict[str, float]) -> str:
    parts = []
    for component in schema.components:
        value = totals.get(component.name, 0.0)
        text = "inf" if math.isinf(value) else f"{value:.5g}"
        parts.append(f"{component.name} ≥ {text}" + (f" {component.unit}" if component.unit else ""))
    return ", ".join(parts)


def evaluate_plans(
    plans: Sequence[TaskPlan],
    lazy: LazyTree,
    floors: FloorChains,
    *,
    model: CostModel,
    schema: CostSchema,
    opts: RunOptions,
    label: str = "the cost model",
    progress: Progress | None = None,
) -> SearchOutcome:
    """Evaluate ``plans`` (the tree ``lazy`` was built from) in the mode ``opts.search``.

    An interruption (Ctrl-C, a signal raised as an exception that is not an
    :class:`Exception`) stops the evaluation: the outcome holds what was
    finished and the interruption, for the caller to report and re-raise.
    """
    evaluator = _Evaluator(plans, lazy, floors, model=model, schema=schema, label=label)
    score = linear_score(model, schema, [p.floor for p in evaluator.plans], label=label)
    stop = _Stop(opts, lazy)
    result = SearchOutcome(evaluations=[], score=score, incumbent=None)
    try:
        if opts.search == "best-first":
            _best_first(evaluator, score, opts=opts, stop=stop, result=result, progress=progress)
        else:
            lazy.play_all(should_stop=lambda: bool(stop.why()))
            result.stopped = stop.why() if any(n.outcome is None for n in lazy.tree.nodes) else ""
    except Exception:
        raise
    except BaseException as exc:  # Ctrl-C, SIGTERM: report what was finished, then stop
        interrupts.settle(exc)  # raised again by the caller once the report of what was finished is out
        result.interrupt = exc
        result.stopped = "interrupted (Ctrl-C)" if isinstance(exc, KeyboardInterrupt) else "terminated"
    for record in evaluator.plans:
        if record.verdict != "open":
            continue
        played, _, feasible = evaluator.progress_of(record)
        if feasible is not None:
            record.verdict = "feasible" if feasible else "infeasible"
        else:
            record.verdict = "not_reached"
            record.reason = (
                f"not decided: the run stopped ({result.stopped}) after {played} of {len(record.path)} actions"
            )
    result.evaluations = [evaluator.evaluation(record) for record in evaluator.plans]
    result.violations = evaluator.violations
    result.margins = evaluator.margins
    result.counts = {
        verdict: sum(1 for p in evaluator.plans if p.verdict == verdict)
        for verdict in ("feasible", "infeasible", "nogood", "bound", "not_reached")
    }
    return result


def _best_first(
    evaluator: _Evaluator,
    score: LinearScore | None,
    *,
    opts: RunOptions,
    stop: _Stop,
    result: SearchOutcome,
    progress: Progress | None,
) -> None:
    """The best-first loop (see the module docs); fills the plans' verdicts and ``result``.

    The queue holds (deferred, bound key, plan): a plan whose next action the
    motion planner expects to cost its whole budget (``Floor.costly``) waits
    until every other open plan has been played or pruned, so that a plan
    which loses anyway is pruned before it costs that much. The order never
    changes what is pruned wrongly: a plan is pruned only by its own bound.
    """
    lazy = evaluator.lazy
    nogoods = lazy.static_nogoods()
    heap: list[tuple[bool, Key, int]] = []
    incumbent: tuple[Key, _Plan] | None = None
    symbol = evaluator.schema.score.symbol if evaluator.schema.score is not None else "score"

    def key_of(record: _Plan, totals: dict[str, float]) -> Key:
        if score is None:
            return (0.0, record.index, ())  # no bounds: every plan, in the planner's order
        record.score = score(totals)
        return score.key(record.score, record.plan)

    def deferred(record: _Plan, played: int, frontier: int | None) -> bool:
        return evaluator.floors.floor(frontier, record.path[played]).costly

    for record in evaluator.plans:
        for index in record.path:
            if index in nogoods:
                record.verdict, record.reason = "nogood", f"pruned by a nogood: {nogoods[index]}"
                break
        else:
            record.bound = evaluator.bound_totals(record, None)
            heapq.heappush(heap, (deferred(record, 0, None), key_of(record, record.bound), record.index))

    def bound_reason(record: _Plan, played: int) -> str:
        assert incumbent is not None
        best = incumbent[1]
        return (
            f"pruned by its bound: {symbol} ≥ {record.score:.5f} > {best.score:.5f} of plan {best.plan_id} "
            f"after {played} of {len(record.path)} actions ({_units(evaluator.schema, record.bound)})"
        )

    def lowest() -> float | None:
        """The lowest bound score of the open plans."""
        scores = [evaluator.plans[index].score for _, _, index in heap]
        known = [value for value in scores if value is not None]
        return min(known) if known and score is not None else None

    def complete(record: _Plan, feasible: bool, best: tuple[Key, _Plan] | None) -> tuple[Key, _Plan] | None:
        """Record a plan played to its end; the (possibly new) incumbent."""
        record.verdict = "feasible" if feasible else "infeasible"
        if not feasible:
            return best
        record.bound = add_costs(evaluator.schema, [evaluator.node_costs(i) for i in record.path])
        exact = key_of(record, record.bound)
        if best is not None and not exact < best[0]:
            return best
        result.incumbent = record.plan_id
        if score is None:
            return (exact, record)  # without a score, "best so far" means nothing yet
        result.record.append(
            SearchPoint(
                propagations=lazy.propagations,
                actions=lazy.played,
                plan=record.plan_id,
                score=record.score,
                bound=lowest(),
            )
        )
        return (exact, record)

    def report() -> None:
        if progress is None:
            return
        decided = sum(1 for p in evaluator.plans if p.verdict != "open")
        best = incumbent[1] if incumbent is not None else None
        progress(
            ProgressEvent(
                "search",
                decided,
                len(evaluator.plans),
                best=best.plan_id if best else None,
                score=best.score if best else None,
                bound=lowest(),
            )
        )

    while heap:
        why = stop.why()
        if why:
            result.stopped = why
            break
        batch: list[int] = []
        popped: list[tuple[bool, Key, int]] = []
        exhausted: bool | None = None  # when set: every open plan of that class (deferred or not) loses
        while heap and len(batch) < opts.search_width:
            late, stored, index = heapq.heappop(heap)
            record = evaluator.plans[index]
            if incumbent is not None and score is not None and stored > incumbent[0]:
                heapq.heappush(heap, (late, stored, index))
                exhausted = late  # the heap's order within the class: all of it loses
                break
            played, frontier, feasible = evaluator.progress_of(record)
            if feasible is not None:
                incumbent = complete(record, feasible, incumbent)
                continue
            record.bound = evaluator.bound_totals(record, frontier)
            current = key_of(record, record.bound)
            if incumbent is not None and score is not None and current > incumbent[0]:
                record.verdict, record.reason = "bound", bound_reason(record, played)
                continue
            costly = deferred(record, played, frontier)
            if (costly, current) > (late, stored):
                heapq.heappush(heap, (costly, current, index))  # its bound grew, or it must wait: back in line
                continue
            node = record.path[played]
            if node not in batch:
                batch.append(node)
            popped.append((costly, current, index))
        if batch:
            lazy.play(batch)
            for entry in popped:
                heapq.heappush(heap, entry)
        elif exhausted is not None:
            kept = []
            for entry in heap:
                late, _, index = entry
                if late != exhausted:
                    kept.append(entry)
                    continue
                record = evaluator.plans[index]
                played, frontier, feasible = evaluator.progress_of(record)
                if feasible is not None:
                    incumbent = complete(record, feasible, incumbent)
                    continue
                record.bound = evaluator.bound_totals(record, frontier)
                key_of(record, record.bound)
                record.verdict, record.reason = "bound", bound_reason(record, played)
            heap[:] = kept
            heapq.heapify(heap)
        report()
    report()
