"""``physplan execute``: one task plan of a scenario, chosen by id, played out in physics with named components."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from physplan.actions.matching import check_kinds, default_that_plays
from physplan.actions.requests import scenario_world
from physplan.errors import PlanningError
from physplan.models import ActionOutcome, ActionStatus, RunOptions, Scenario, TaskPlan
from physplan.physics.playout import Progress, execute_plan
from physplan.pipeline.run import run_options
from physplan.planning.plans import plan_all
from physplan.plugin.lookup import select

__all__ = ["PlanExecution", "execute_task_plan"]


@dataclass(frozen=True)
class PlanExecution:
    """One task plan of a scenario played out with named components."""

    scenario: Scenario
    plan_id: int
    plan: TaskPlan
    physics: str
    motion: str
    seed: int
    outcomes: tuple[ActionOutcome, ...]

    @property
    def solved(self) -> bool:
        """Whether every action was solved."""
        return all(o.status is ActionStatus.SOLVED for o in self.outcomes)


def execute_task_plan(
    scenario: Scenario,
    plan_id: int,
    options: RunOptions | None = None,
    /,
    *,
    progress: Progress | None = None,
    **fields: Any,
) -> PlanExecution:
    """Plan ``scenario`` with the task planner and play out plan ``plan_id`` (1-based, planner order).

    ``options`` and ``fields`` are :class:`~physplan.RunOptions` (planner,
    physics, motion, seed, budget, horizon, component options...); the
    outcomes equal those of the same plan in ``physplan.run`` with the same options.

    :raises PlanningError: if the scenario has no such plan or no world.
    :raises ComponentNotFound: for an unknown propagator, motion planner or task planner.
    :raises CapabilityError: if the motion planner cannot execute a motion kind of the plan.
    """
    opts = run_options(options, **fields)
    scenario_world(scenario)
    plans = plan_all(scenario, opts.planner, horizon=opts.horizon, extra_levels=opts.extra_levels).plans
    if not 1 <= plan_id <= len(plans):
        found = f"{len(plans)} (ids 1..{len(plans)})" if plans else "none"
        raise PlanningError(f"{scenario.source}: there is no plan {plan_id}; the task planner found {found}")
    plan = plans[plan_id - 1]
    physics = select("propagator", opts.physics)
    motion = select("motion", opts.motion)
    # As in a run: a default that cannot play the plan (a scene in space) gives way to one that can.
    if opts.physics is None:
        physics = default_that_plays(scenario, (plan,), "propagator", physics, motion=motion)
    if opts.motion is None:
        motion = default_that_plays(scenario, (plan,), "motion", motion, physics=physics)
    check_kinds(scenario, (plan,), physics=physics, motion=motion, purpose=f"plan {plan_id}")
    outcomes = execute_plan(
        scenario,
        plan.actions,
        physics=physics.name,
        motion=motion.name,
        seed=opts.seed,
        budget=opts.budget,
        physics_options=opts.options_for("propagator"),
        motion_options=opts.options_for("motion"),
        guard=opts.action_timeout,
        progress=progress,
    )
    return PlanExecution(scenario, plan_id, plan, physics.name, motion.name, opts.seed, outcomes)
