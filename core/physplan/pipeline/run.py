"""The main job: scenario → plans → physics → costs → report (``physplan.run``)."""

from __future__ import annotations

import dataclasses
import datetime
import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pydantic
from pydantic import JsonValue

from physplan.actions.matching import check_kinds, default_that_plays
from physplan.costs.pricing import price_plan, rank_plans
from physplan.errors import ComponentError, PlanningError, ScenarioError
from physplan.interrupts import checkpoint
from physplan.knowledge.load import load_scenario
from physplan.knowledge.overrides import parse_overrides
from physplan.models import (
    ComponentInfo,
    CostSchema,
    MotionRequest,
    PlanEvaluation,
    PlanSet,
    PlanStatus,
    Ranking,
    Report,
    RunOptions,
    Scenario,
    SearchSummary,
)
from physplan.models.limits import DEFAULT_SUBSTEP
from physplan.physics.executors import InProcessExecutor, shutdown_now
from physplan.physics.floors import FloorChains
from physplan.physics.lazy import LazyTree
from physplan.physics.playout import PrefixTree, Progress, ProgressEvent
from physplan.pipeline.provenance import collect_provenance, scenario_digest
from physplan.pipeline.search import SearchOutcome, evaluate_plans
from physplan.planning.plans import plan_all
from physplan.plugin.lookup import select
from physplan.plugin.protocols import (
    Closeable,
    CostModel,
    Executor,
    MotionPlanner,
    Propagator,
    SizedExecutor,
    TaskPlanner,
)
from physplan.plugin.registry import Component
from physplan.work_limits import work_limit

__all__ = [
    "DEFAULT_ACTION_TIMEOUT",
    "RunResult",
    "check_action_work",
    "reprice",
    "run",
    "run_options",
    "run_with_scenario",
]

DEFAULT_ACTION_TIMEOUT = 600.0
"""The per-action wall-clock guard [s] when actions run in worker processes and none is given.

Generous on purpose: it only stops a component that hangs (the bundled ones finish
an action in seconds within their propagation budget)."""


@dataclass(frozen=True)
class RunResult:
    """A run's report together with the scenario it was made from (the CLI draws its world)."""

    scenario: Scenario
    report: Report


def run_options(options: RunOptions | None = None, **fields: Any) -> RunOptions:
    """``options`` with ``fields`` (any :class:`~physplan.RunOptions` field) set, validated.

    :raises PlanningError: for an unknown option or a value out of range, in one line.
    :raises WorkLimitError: for actions that could take more work than the limits (:func:`check_action_work`).
    """
    base = dict(options) if options is not None else {}
    if "overrides" in fields:
        fields = {**fields, "overrides": parse_overrides(fields["overrides"])}
    try:
        checked = RunOptions.model_validate({**base, **fields})
    except pydantic.ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(str(part) for part in first["loc"])
        if first["type"] == "extra_forbidden":
            known = ", ".join(RunOptions.model_fields)
            raise PlanningError(f"unknown run option {where!r}; options: {known}") from None
        raise PlanningError(f"option {where}: {first['msg']} (got {first.get('input')!r})") from None
    check_action_work(checked.budget, checked.options_for("propagator"))
    return checked


def check_action_work(budget: int | None, physics_options: Mapping[str, Any]) -> None:
    """Refuse a budget, or a budget and physics sub-step, whose actions could take more than the work limits.

    An action takes at most ``budget`` propagations (``propagations``), each at
    most the motion request's longest control (``max_control_steps`` ×
    ``step_size``, 2 s by default) cut into sub-steps of the propagator's
    ``substep`` option (the bundled engines' default, 1/60 s, when it is not
    given): at most ``substeps_per_action`` of them (:mod:`physplan.work_limits`).

    :raises WorkLimitError: naming the option and the limit.
    """
    defaults = MotionRequest.model_fields
    spent = budget if budget is not None else int(defaults["budget"].default)
    work_limit("propagations").check(spent, f"--budget {spent}")
    substep = physics_options.get("substep", DEFAULT_SUBSTEP)
    if isinstance(substep, int | float) and not isinstance(substep, bool) and math.isfinite(substep) and substep > 0:
        longest = float(defaults["max_control_steps"].default) * float(defaults["step_size"].default)
        work_limit("substeps_per_action").check(
            spent * longest / substep, f"a budget of {spent:,} propagations with physics sub-steps of {substep:g} s"
        )


def run(
    scenario: Scenario | str | Path,
    options: RunOptions | None = None,
    /,
    *,
    progress: Progress | None = None,
    executor: Executor | None = None,
    **fields: Any,
) -> Report:
    """Evaluate every task plan of ``scenario`` in physics and rank them.

    Plans come from the task planner; each is played out action by action by
    the motion planner over the propagator (plans that share a prefix of
    actions share its simulation); each action is priced by the cost model in
    the components it declares; the cost model ranks the plans (for ``paper``:
    lowest α first)::

        physplan.run("two-rooms", physics="pybullet", seed=3)
        physplan.run("two-rooms", physplan.RunOptions(seed=3, mu=0.8))

    :param scenario: a loaded scenario, a bundled name (``"two-rooms"``) or a path.
    :param options: the run's options; ``fields`` set any of them by name
        (``physics``, ``motion``, ``cost``, ``mu``, ``seed``, ``budget``,
        ``workers``, ``executor``, ``horizon``, ``extra_levels``, ``max_plans``,
        ``overrides`` — what-if changes applied when the scenario is read,
        ``{"box_c.mass": 1.0}`` or ``["box_c.mass=1.0"]`` — ...).
    :param progress: called with a :class:`~physplan.physics.playout.ProgressEvent` as the run moves on.
    :param executor: run the actions on this executor (it is not shut down)
        instead of the ``executor`` component named in the options.
    :returns: the :class:`~physplan.Report`; everything but ``timings`` is a pure
        function of the inputs and the seed.
    :raises PlanningError: for an option out of range. A scenario without any
        task plan gives a report without plans whose ``message`` says so.
    :raises ComponentNotFound: for an unknown component name.
    :raises ScenarioError: for a scenario that cannot be read or has no physical world,
        or overrides given with an already loaded scenario.
    """
    return run_with_scenario(scenario, options, progress=progress, executor=executor, **fields).report


class _Clock:
    def __init__(self, progress: Progress | None) -> None:
        self.progress = progress
        self.timings: dict[str, float] = {}
        self.began = self.mark = time.perf_counter()
        self.stage = ""

    def enter(self, stage: str) -> None:
        checkpoint()  # between stages: an interruption swallowed in a C callback is raised here
        now = time.perf_counter()
        if self.stage:
            self.timings[self.stage] = self.timings.get(self.stage, 0.0) + now - self.mark
        self.stage, self.mark = stage, now
        if self.progress is not None and stage:
            self.progress(ProgressEvent(stage))

    def total(self) -> dict[str, float]:
        self.enter("")
        self.timings["total"] = time.perf_counter() - self.began
        return self.timings


@dataclass(frozen=True)
class _Components:
    """The run's components, selected and checked before any work."""

    planner: Component[TaskPlanner]
    physics: Component[Propagator]
    motion: Component[MotionPlanner]
    cost: Component[CostModel]
    executor: Component[Executor] | None
    cost_model: CostModel
    schema: CostSchema
    motion_planner: MotionPlanner
    """Built in this process: the source of the actions' cost floors."""

    def infos(self, scenario: Scenario, opts: RunOptions) -> tuple[tuple[str, ComponentInfo], ...]:
        """(stage, component) as the report records them."""
        return (
            ("knowledge", _knowledge_info(scenario)),
            ("planner", _info(self.planner, {})),
            ("physics", _info(self.physics, opts.options_for("propagator"))),
            ("motion", _info(self.motion, opts.options_for("motion"))),
            ("cost", _info(self.cost, opts.options_for("cost"))),
        )


def _select_components(opts: RunOptions, executor: Executor | None) -> _Components:
    """Look every component up, and build the cheap ones, so a misspelt name or a bad option fails first."""
    planner = select("planner", opts.planner)
    physics = select("propagator", opts.physics)
    motion = select("motion", opts.motion)
    cost = select("cost", opts.cost)
    # One worker and no executor named: the actions run in this process, no executor component needed.
    inline = executor is None and opts.executor is None and opts.workers == 1
    executor_c = select("executor", opts.executor) if executor is None and not inline else None
    cost_model = cost.create(**opts.options_for("cost"))
    # Build the simulator and motion planner once here, so a broken one fails
    # before any work and forked workers inherit their (already imported) modules.
    probe = physics.create(**opts.options_for("propagator"))
    if isinstance(probe, Closeable):
        probe.close()
    planner_object = motion.create(**opts.options_for("motion"))
    return _Components(
        planner, physics, motion, cost, executor_c, cost_model, _schema(cost, cost_model), planner_object
    )


def _physical(scenario: Scenario | str | Path, opts: RunOptions) -> Scenario:
    """The scenario, read with the run's overrides; a loaded one must come with none (it was read already)."""
    if isinstance(scenario, Scenario):
        if opts.overrides and tuple(opts.overrides) != scenario.overrides:
            raise ScenarioError(
                "overrides are applied when a scenario is read: pass its name or path to run(), "
                "or load it with physplan.load_scenario(..., overrides=...)",
                source=scenario.source,
            )
        loaded = scenario
    else:
        loaded = load_scenario(
            scenario,
            overrides=opts.overrides,
            pddl=(opts.pddl[0], opts.pddl[1]) if len(opts.pddl) == 2 else (),
            meshes=opts.meshes,
        )
    if loaded.world is None:
        raise ScenarioError(
            "has no physical world (task level only); physplan run needs geometry and masses", source=loaded.source
        )
    return loaded


def _check_kinds(scenario: Scenario, plans: PlanSet, components: _Components, opts: RunOptions) -> _Components:
    """The propagator, the motion planner and the cost model must handle every action kind the plans use.

    A propagator or motion planner the user did not name (the configured
    default) that cannot is replaced by the first installed one, by name, that
    can (a scene in space needs an arm's propagator and planner); one the user
    named is an error.
    """
    physics, motion = components.physics, components.motion
    if opts.physics is None:
        physics = default_that_plays(scenario, plans.plans, "propagator", physics, motion=motion)
    if opts.motion is None:
        motion = default_that_plays(scenario, plans.plans, "motion", motion, physics=physics)
    if physics is not components.physics or motion is not components.motion:
        components = dataclasses.replace(components, physics=physics, motion=motion)
    check_kinds(
        scenario,
        plans.plans,
        physics=components.physics,
        motion=components.motion,
        cost=components.cost,
        cost_schema=components.schema,
    )
    return components


def _evaluate(
    scenario: Scenario,
    plans: PlanSet,
    components: _Components,
    opts: RunOptions,
    *,
    executor: Executor | None,
    progress: Progress | None,
) -> tuple[SearchOutcome, LazyTree]:
    """The plans evaluated in the run's search mode, on ``executor`` or one built for the run."""
    tree = PrefixTree(plans.plans)
    owned = executor is None
    if executor is None:
        workers = min(opts.workers, max(1, len(tree)))
        executor = InProcessExecutor() if components.executor is None else components.executor.create(workers=workers)
    slots = executor.max_workers if isinstance(executor, SizedExecutor) else opts.workers
    guard = opts.action_timeout
    if guard is None and not isinstance(executor, InProcessExecutor):
        guard = DEFAULT_ACTION_TIMEOUT
    lazy = LazyTree(
        scenario,
        tree,
        physics=components.physics.name,
        motion=components.motion.name,
        seed=opts.seed,
        budget=opts.budget,
        executor=executor,
        slots=slots,
        physics_options=opts.options_for("propagator"),
        motion_options=opts.options_for("motion"),
        guard=guard,
        progress=progress,
    )
    floors = FloorChains(lazy, components.motion_planner, components.motion.label)
    try:
        outcome = evaluate_plans(
            plans.plans,
            lazy,
            floors,
            model=components.cost_model,
            schema=components.schema,
            opts=opts,
            label=components.cost.label,
            progress=progress,
        )
    except BaseException:
        # An error: stop the workers instead of finishing the queue.
        if owned:
            shutdown_now(executor)
        raise
    if owned:
        if outcome.interrupt is not None:
            shutdown_now(executor)
        else:
            executor.shutdown(wait=True)
    return outcome, lazy


def _summary(
    opts: RunOptions, outcome: SearchOutcome, lazy: LazyTree, ranking: Ranking, *, schema: CostSchema, horizon: str
) -> SearchSummary:
    """What the search did and what its verdict is worth."""
    counts = outcome.counts
    complete = not outcome.stopped
    bounded = outcome.score is not None
    best_first = opts.search == "best-first"
    proven = complete and (not best_first or not bounded or not outcome.violations)
    notes: list[str] = []
    symbol = schema.score.symbol if schema.score is not None else "score"
    if outcome.stopped:
        open_plans = counts.get("not_reached", 0)
        chosen = f"plan {ranking.best} is the best found so far" if ranking.best is not None else "no plan was found"
        notes.append(
            f"stopped: {outcome.stopped}; {chosen}, not proven: {open_plans} plan"
            f"{'' if open_plans == 1 else 's'} were not decided"
        )
    if best_first and not bounded:
        notes.append(
            f"the cost model's {symbol} depends on every plan's played-out costs, so no bound prunes: "
            "best-first played every plan that no nogood prunes (a cost model with a bounded ranking, "
            "e.g. -o cost.normaliser=floor, lets it prune)"
        )
    if best_first and bounded and outcome.violations:
        notes.append(
            f"not proven: {len(outcome.violations)} action(s) measured below the floor the search assumed "
            f"(first: {outcome.violations[0]})"
        )
    return SearchSummary(
        mode=opts.search,
        complete=complete,
        proven=proven,
        stopped=outcome.stopped,
        note="; ".join(notes),
        ranking="bounded" if bounded else "all plans",
        plans=len(outcome.evaluations),
        evaluated=counts.get("feasible", 0),
        infeasible=counts.get("infeasible", 0),
        nogood=counts.get("nogood", 0),
        bound=counts.get("bound", 0),
        not_reached=counts.get("not_reached", 0),
        actions=len(lazy.tree),
        played=lazy.played,
        shared=lazy.shared,
        propagations=lazy.propagations,
        floor_violations=tuple(outcome.violations),
        floor_margins=tuple(sorted(outcome.margins.items())),
        horizon=horizon,
        record=tuple(outcome.record),
        normalisers=() if outcome.score is None else outcome.score.normalisers,
    )


def _check_incumbent(
    opts: RunOptions, outcome: SearchOutcome, ranking: Ranking, scored: tuple[PlanEvaluation, ...], label: str
) -> None:
    """A bounded ranking must choose the plan its own linear score makes the best (up to rounding).

    :raises ComponentError: when the model's choice scores clearly worse than the search's incumbent.
    """
    score = outcome.score
    if opts.search != "best-first" or score is None or outcome.stopped or ranking.best == outcome.incumbent:
        return
    by_id = {ev.plan_id: ev for ev in scored}
    if ranking.best is None or outcome.incumbent is None:
        raise ComponentError(f"{label} chose plan {ranking.best}; the search's best plan is {outcome.incumbent}")
    chosen = score(by_id[ranking.best].totals.as_dict())
    best = score(by_id[outcome.incumbent].totals.as_dict())
    if chosen > best + 1e-9 * max(1.0, abs(best)):
        raise ComponentError(
            f"{label} chose plan {ranking.best} (score {chosen:.6g}), but its own linear score makes plan "
            f"{outcome.incumbent} the best ({best:.6g}): a BoundedRanking must rank by the score it declares"
        )


def _with_pruning(ranking: Ranking, evaluations: tuple[PlanEvaluation, ...]) -> Ranking:
    """``ranking`` with each pruned plan's reason its pruning (the model saw it only as not feasible)."""
    pruned = {ev.plan_id: ev.pruned for ev in evaluations if ev.pruned is not None}
    if not pruned:
        return ranking
    reasons = tuple(
        sorted(
            [(plan_id, why) for plan_id, why in ranking.reasons if plan_id not in pruned]
            + [(plan_id, why) for plan_id, why in pruned.items() if why is not None]
        )
    )
    return ranking.model_copy(update={"reasons": reasons})


def run_with_scenario(
    scenario: Scenario | str | Path,
    options: RunOptions | None = None,
    /,
    *,
    progress: Progress | None = None,
    executor: Executor | None = None,
    on_stop: Callable[[RunResult], None] | None = None,
    **fields: Any,
) -> RunResult:
    """:func:`run`, also handing back the loaded scenario.

    :param on_stop: when Ctrl-C or a signal stops the evaluation, called with the result of what was
        finished (its report marked incomplete, ``search.stopped`` saying why) before the interruption
        is raised again: the command line writes that report.
    """
    opts = run_options(options, **fields)
    started = datetime.datetime.now(datetime.UTC)
    clock = _Clock(progress)
    clock.enter("setup")
    components = _select_components(opts, executor)
    clock.enter("knowledge")
    scenario = _physical(scenario, opts)
    if scenario.overrides and not opts.overrides:  # a scenario loaded with overrides: the report says so
        opts = opts.model_copy(update={"overrides": scenario.overrides})
    clock.enter("task planning")
    plans = plan_all(
        scenario,
        components.planner.name,
        horizon=opts.horizon,
        extra_levels=opts.extra_levels,
        max_plans=opts.max_plans,
    )
    if plans.status is PlanStatus.SOLVED and plans.plans:
        components = _check_kinds(scenario, plans, components, opts)
    infos = components.infos(scenario, opts)
    report = Report(
        scenario=scenario.id,
        options=opts,
        components=infos,
        cost=components.schema,
        horizon=plans.horizon,
        evaluations=(),
        ranking=Ranking(order=()),
        # What the run was made from and with: the file's digest (reproducible) and the machine's facts (not).
        scenario_sha256=scenario_digest(scenario.source),
        world=scenario.world,
        provenance=collect_provenance((info for _, info in infos), source=scenario.source, started=started),
    )
    if plans.status is not PlanStatus.SOLVED or not plans.plans:
        levels = plans.horizon
        searched = f" within {levels} level{'' if levels == 1 else 's'}" if levels is not None else ""
        message = f"no task plan reaches the goal{searched}"
        timings = tuple(clock.total().items())
        return RunResult(scenario, report.model_copy(update={"timings": timings, "message": message}))
    clock.enter("motion planning")
    outcome, lazy = _evaluate(scenario, plans, components, opts, executor=executor, progress=progress)
    clock.enter("costs")
    label = components.cost.label
    ranking, scored = rank_plans(components.cost_model, components.schema, outcome.evaluations, label=label)
    ranking = _with_pruning(ranking, scored)
    _check_incumbent(opts, outcome, ranking, scored, label)
    summary = _summary(opts, outcome, lazy, ranking, schema=components.schema, horizon=plans.note)
    # The part of motion planning spent simulating, each shared outcome counted once (summed over workers).
    clock.timings["physics"] = lazy.physics_time
    timings = tuple(clock.total().items())
    result = RunResult(
        scenario,
        report.model_copy(update={"evaluations": scored, "ranking": ranking, "timings": timings, "search": summary}),
    )
    if outcome.interrupt is not None:
        if on_stop is not None:
            on_stop(result)
        raise outcome.interrupt
    return result


def reprice(report: Report, *, cost: str | None = None, **cost_options: Any) -> Report:
    """The same played-out plans priced and ranked again, without rerunning any physics.

    For instance every μ of a study from one run: ``reprice(report, mu=0.8)``.
    The new options are merged over the report's; ``cost`` picks another cost model.
    Plans a best-first run pruned stay pruned (with their reasons): their bounds
    were taken under the report's own ranking, so a re-priced best-first report
    ranks only the plans it played out; run again for an exact verdict.
    """
    cost_c = select("cost", cost or report.component("cost").name)
    merged = dict(report.component("cost").options) if cost is None else {}
    merged.update(cost_options)
    opts = report.options.model_copy(update={"cost": cost_c.name, "mu": merged.get("mu", report.options.mu)})
    model = cost_c.create(**merged)
    schema = _schema(cost_c, model)
    evaluations: list[PlanEvaluation] = [
        price_plan(ev.plan_id, ev.plan, ev.outcomes, model, schema, label=cost_c.label).model_copy(
            update={"floor": ev.floor, "pruned": ev.pruned}
        )
        for ev in report.evaluations
    ]
    ranking, scored = rank_plans(model, schema, evaluations, label=cost_c.label)
    ranking = _with_pruning(ranking, scored)
    components = tuple((stage, _info(cost_c, merged) if stage == "cost" else info) for stage, info in report.components)
    return report.model_copy(
        update={"options": opts, "components": components, "cost": schema, "evaluations": scored, "ranking": ranking}
    )


def _schema(component: Component[CostModel], model: CostModel) -> CostSchema:
    schema = getattr(model, "schema", None)
    if not isinstance(schema, CostSchema):
        raise ComponentError(f"{component.label} declares no CostSchema (its schema is {schema!r})")
    return schema


def _built_options(component: Component[Any], given: Mapping[str, Any]) -> tuple[tuple[str, JsonValue], ...]:
    """The options a component was built with: the given ones over its defaults, as JSON values."""
    if component.options_model is not None:
        values = component.options_model.model_validate(dict(given)).model_dump(mode="json")
    else:
        values = {option.name: option.default for option in component.options()} | dict(given)
    return tuple(sorted(values.items()))


def _info(component: Component[Any], given: Mapping[str, Any]) -> ComponentInfo:
    return ComponentInfo(
        name=component.name,
        plugin=component.plugin,
        distribution=component.distribution,
        version=component.version,
        options=_built_options(component, given),
    )


def _knowledge_info(scenario: Scenario) -> ComponentInfo:
    from physplan.plugin.manager import get_plugin_manager

    registry = get_plugin_manager().registry("knowledge")
    if scenario.knowledge in registry:
        return _info(registry.get(scenario.knowledge), {})
    return ComponentInfo(name=scenario.knowledge)
