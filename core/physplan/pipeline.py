"""The main job: scenario → plans → physics → costs → report (``physplan.run``)."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from pathlib import Path

from physplan.catalog import load_scenario
from physplan.config import default_component
from physplan.errors import PlanningError, ScenarioError
from physplan.evaluation import PrefixTree, execute_tree, price_plan
from physplan.executors import make_executor
from physplan.models import ComponentInfo, PlanEvaluation, PlanStatus, Report, Scenario
from physplan.overrides import OverridesLike
from physplan.planning import plan_all
from physplan.plugins import get_plugin_manager
from physplan.registry import Component

__all__ = ["run", "run_with_scenario"]

Progress = Callable[[int, int, str], None]


def _check_options(mu: float, seed: int, budget: int | None, workers: int) -> None:
    if not (isinstance(mu, int | float) and 0.0 <= mu <= 1.0):
        raise PlanningError(f"mu must be between 0 and 1 (the weight of the push cost in α), got {mu}")
    if seed < 1:
        raise PlanningError(f"seed must be a positive integer (OMPL rejects 0), got {seed}")
    if budget is not None and budget < 1:
        raise PlanningError(f"budget must be a positive number of propagations, got {budget}")
    if workers < 1:
        raise PlanningError(f"workers must be at least 1, got {workers}")


def _info(component: Component) -> ComponentInfo:
    return ComponentInfo(name=component.name, plugin=component.plugin, version=component.version)


def _knowledge_info(scenario: Scenario) -> ComponentInfo:
    registry = get_plugin_manager().registry("knowledge")
    if scenario.knowledge in registry:
        return _info(registry.get(scenario.knowledge))
    return ComponentInfo(name=scenario.knowledge)


def run(
    scenario: Scenario | str | Path,
    *,
    planner: str | None = None,
    physics: str | None = None,
    motion: str | None = None,
    cost: str | None = None,
    mu: float = 0.5,
    seed: int = 1,
    budget: int | None = None,
    workers: int = 1,
    horizon: int | None = None,
    extra_levels: int = 0,
    max_plans: int | None = None,
    progress: Progress | None = None,
    overrides: OverridesLike | None = None,
) -> Report:
    """Evaluate every task plan of ``scenario`` in physics and rank them.

    Plans come from the task planner; each is played out action by action by
    the motion planner over the propagator (plans that share a prefix of
    actions share its simulation); each action is priced by the cost model;
    the cost model ranks the plans (for ``paper``: lowest α first).

    :param scenario: a loaded scenario, a bundled name (``"two-rooms"``) or a path.
    :param planner: task planner name (default from config: ``graphplan``).
    :param physics: propagator name (``pymunk``, ``pybullet``).
    :param motion: motion planner name (``kpiece1``, ...).
    :param cost: cost model name (``paper``).
    :param mu: weight of the push cost in α, in [0, 1] (default 0.5).
    :param seed: the one seed (≥ 1, default 1) from which every action's seed is derived.
    :param budget: propagation budget per action; None: the motion request's default.
    :param workers: processes evaluating actions in parallel (default 1); results do not depend on it.
    :param horizon: task-planning horizon T; None: the planner's default rule.
    :param extra_levels: levels added to the default horizon.
    :param max_plans: evaluate at most this many plans (the first in planner order).
    :param progress: ``progress(done, total, action)`` after each action is settled.
    :param overrides: what-if changes applied when the scenario is read (a name
        or path): ``{"box_c.mass": 1.0}`` or ``["box_c.mass=1.0"]``; the report records them.
    :returns: the :class:`~physplan.Report`; everything but ``timings`` is a pure
        function of the inputs and the seed.
    :raises PlanningError: for an option out of range or a scenario without any plan.
    :raises ComponentNotFound: for an unknown component name.
    :raises ScenarioError: for a scenario that cannot be read or has no physical world,
        or overrides given with an already loaded scenario.
    """
    _, report = run_with_scenario(
        scenario,
        planner=planner,
        physics=physics,
        motion=motion,
        cost=cost,
        mu=mu,
        seed=seed,
        budget=budget,
        workers=workers,
        horizon=horizon,
        extra_levels=extra_levels,
        max_plans=max_plans,
        progress=progress,
        overrides=overrides,
    )
    return report


def run_with_scenario(
    scenario: Scenario | str | Path,
    *,
    planner: str | None = None,
    physics: str | None = None,
    motion: str | None = None,
    cost: str | None = None,
    mu: float = 0.5,
    seed: int = 1,
    budget: int | None = None,
    workers: int = 1,
    horizon: int | None = None,
    extra_levels: int = 0,
    max_plans: int | None = None,
    progress: Progress | None = None,
    overrides: OverridesLike | None = None,
) -> tuple[Scenario, Report]:
    """:func:`run`, also handing back the loaded scenario (the CLI draws its world)."""
    _check_options(mu, seed, budget, workers)
    timings: dict[str, float] = {}
    began = clock = time.perf_counter()

    def lap(phase: str) -> None:
        nonlocal clock
        now = time.perf_counter()
        timings[phase] = now - clock
        clock = now

    manager = get_plugin_manager()
    # Look every component up first: a misspelt name fails before any work.
    planner_c = manager.component("planner", planner or default_component("planner"))
    physics_c = manager.component("propagator", physics or default_component("propagator"))
    motion_c = manager.component("motion", motion or default_component("motion"))
    cost_c = manager.component("cost", cost or default_component("cost"))
    cost_model = cost_c.create()
    # Build the simulator and motion planner once here, so a broken one fails
    # before any work and forked workers inherit their (already imported) modules.
    probe = physics_c.create()
    close = getattr(probe, "close", None)
    if callable(close):
        close()
    motion_c.create()
    lap("setup")

    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario, overrides=overrides)
    elif overrides:
        raise ScenarioError(
            "overrides are applied when a scenario is read: pass its name or path to run(), "
            "or load it with physplan.load_scenario(..., overrides=...)",
            source=scenario.source,
        )
    lap("knowledge")
    if scenario.world is None:
        raise ScenarioError(
            "has no physical world (task level only); physplan run needs geometry and masses", source=scenario.source
        )

    plans = plan_all(scenario, planner_c.name, horizon=horizon, extra_levels=extra_levels, max_plans=max_plans)
    lap("task planning")
    if plans.status is not PlanStatus.SOLVED or not plans.plans:
        levels = plans.horizon
        searched = f" within {levels} level{'' if levels == 1 else 's'}" if levels is not None else ""
        raise PlanningError(f"{scenario.source}: no task plan reaches the goal{searched}")

    tree = PrefixTree(plans.plans)
    slots = min(workers, len(tree))
    executor = make_executor(slots)
    try:
        execute_tree(
            scenario,
            tree,
            physics=physics_c.name,
            motion=motion_c.name,
            seed=seed,
            budget=budget,
            executor=executor,
            slots=slots,
            progress=progress,
        )
    except BaseException:
        # An error or Ctrl-C: drop the queued actions instead of finishing them.
        executor.shutdown(wait=False, cancel_futures=True)
        raise
    executor.shutdown(wait=True)
    lap("motion planning")

    evaluations = []
    for plan_id, (plan, leaf) in enumerate(zip(plans.plans, tree.leaves, strict=True), start=1):
        outcomes = [tree.nodes[i].outcome for i in tree.path(leaf)]
        assert all(o is not None for o in outcomes)
        evaluations.append(price_plan(plan_id, plan, outcomes, cost_model))  # type: ignore[arg-type]
    ranking = cost_model.rank(evaluations, mu)
    evaluations = [_with_alpha(ev, ranking.alpha(ev.plan_id)) for ev in evaluations]
    lap("costs")
    timings["total"] = time.perf_counter() - began

    report = Report(
        scenario=scenario.id,
        seed=seed,
        mu=mu,
        components=(
            ("knowledge", _knowledge_info(scenario)),
            ("planner", _info(planner_c)),
            ("physics", _info(physics_c)),
            ("motion", _info(motion_c)),
            ("cost", _info(cost_c)),
        ),
        horizon=plans.horizon,
        evaluations=tuple(evaluations),
        ranking=ranking,
        timings=tuple(timings.items()),
        overrides=scenario.overrides,
    )
    return scenario, report


def _with_alpha(evaluation: PlanEvaluation, alpha: float | None) -> PlanEvaluation:
    if alpha is not None and not math.isfinite(alpha):
        alpha = None
    return evaluation.model_copy(update={"alpha": alpha})
