"""``physplan execute``: play one task plan out in physics, action by action."""

from __future__ import annotations

import json
from typing import Any

import click

from physplan.catalog import load_scenario
from physplan.cli import cli
from physplan.execution import PlanExecution, execute_task_plan
from physplan.models import ActionOutcome


def _outcome_json(position: int, outcome: ActionOutcome) -> dict[str, Any]:
    return {
        "position": position + 1,
        "action": str(outcome.action),
        "kind": outcome.kind.value,
        "status": outcome.status.value,
        "object": outcome.object,
        "propagations": outcome.propagations,
        "applications": [app.model_dump(mode="json") for app in outcome.applications],
        "duration": sum(app.duration for app in outcome.applications),
        "end_state": list(outcome.end_state),
        "message": outcome.message,
    }


def _outcome_line(position: int, outcome: ActionOutcome) -> str:
    line = f"{position + 1:>2} {outcome.action!s:<40} {outcome.status.value:<9}"
    if outcome.status.value != "skipped":
        line += f" {outcome.propagations:>6} propagations {outcome.planning_time:7.2f} s"
    if outcome.applications:
        duration = sum(app.duration for app in outcome.applications)
        x, y = outcome.end_state[0], outcome.end_state[1]
        line += f"  {len(outcome.applications)} applications, {duration:.1f} s, robot at ({x:.2f}, {y:.2f})"
    if outcome.message:
        line += f"  ({outcome.message})"
    return line


@cli.command()
@click.argument("scenario")
@click.option(
    "--plan",
    "plan_id",
    type=click.IntRange(min=1),
    required=True,
    help="Plan id: its position (from 1) in the task planner's list.",
)
@click.option("--planner", default=None, help="Task planner (default: graphplan).")
@click.option("--physics", default=None, help="Propagator (default: pymunk).")
@click.option("--motion", default=None, help="Motion planner (default: kpiece1).")
@click.option(
    "--seed", type=click.IntRange(min=1), default=1, show_default=True, help="Run seed (action i uses seed*1009+i)."
)
@click.option("--budget", type=click.IntRange(min=1), default=None, help="Propagations per action.")
@click.option("--json", "as_json", is_flag=True, help="Print the outcomes as JSON instead of lines.")
def execute(
    *,
    scenario: str,
    plan_id: int,
    planner: str | None,
    physics: str | None,
    motion: str | None,
    seed: int,
    budget: int | None,
    as_json: bool,
) -> None:
    """Play plan N of SCENARIO out in physics and print each action's outcome."""
    loaded = load_scenario(scenario)

    def show(position: int, outcome: ActionOutcome) -> None:
        if as_json:
            return
        if position == 0:
            click.echo(f"{loaded.id}: plan {plan_id}, seed {seed}")
        click.echo(_outcome_line(position, outcome))

    result: PlanExecution = execute_task_plan(
        loaded, plan_id, physics=physics, motion=motion, planner=planner, seed=seed, budget=budget, progress=show
    )
    if as_json:
        document = {
            "scenario": loaded.id,
            "plan": plan_id,
            "actions": [str(a) for a in result.plan.actions],
            "physics": result.physics,
            "motion": result.motion,
            "seed": seed,
            "budget": budget,
            "solved": result.solved,
            "outcomes": [_outcome_json(i, o) for i, o in enumerate(result.outcomes)],
        }
        click.echo(json.dumps(document, indent=2))
    else:
        verdict = "every action solved" if result.solved else "plan failed"
        click.echo(f"{verdict} (physics {result.physics}, motion {result.motion})")
