"""``physplan execute``: play one task plan out in physics, action by action.

It runs the same executor as ``physplan run`` on a prefix tree of one plan, so
plan N's outcomes here are those of plan N in a run with the same seed.
"""

from __future__ import annotations

import json
from typing import Any

import click

from physplan.cli import _terminal, cli, nothing_feasible
from physplan.cli._options import collect, run_options
from physplan.knowledge.load import load_scenario
from physplan.models import ActionOutcome, ActionStatus, World
from physplan.physics.playout import ProgressEvent
from physplan.pipeline.execute import execute_task_plan

_NOT_FOR_EXECUTE = ("cost", "mu", "workers", "executor", "max_plans")


def _outcome_json(position: int, outcome: ActionOutcome) -> dict[str, Any]:
    return {
        "position": position + 1,
        "action": str(outcome.action),
        "kind": outcome.kind,
        "status": outcome.status.value,
        "object": outcome.object,
        "propagations": outcome.propagations,
        "applications": [app.model_dump(mode="json") for app in outcome.applications],
        "duration": sum(app.duration for app in outcome.applications),
        "end_state": list(outcome.end_state),
        "message": outcome.message,
    }


def _outcome_line(position: int, outcome: ActionOutcome, *, planar: bool = True) -> str:
    line = f"{position + 1:>2} {outcome.action!s:<40} {outcome.status.value:<9}"
    if outcome.status is not ActionStatus.SKIPPED:
        line += f" {outcome.propagations:>6} propagations {outcome.planning_time:7.2f} s"
    if outcome.applications:
        duration = sum(app.duration for app in outcome.applications)
        line += f"  {len(outcome.applications)} applications, {duration:.1f} s"
        if planar:  # a scene's state starts with the arm's joints, not a position
            x, y = outcome.end_state[0], outcome.end_state[1]
            line += f", robot at ({x:.2f}, {y:.2f})"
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
@run_options(exclude=_NOT_FOR_EXECUTE)
@click.option("--json", "as_json", is_flag=True, help="Print the outcomes as JSON instead of lines.")
def execute(*, scenario: str, plan_id: int, as_json: bool, **values: Any) -> None:
    """Play plan N of SCENARIO out in physics and print each action's outcome.

    Exit status 1 when an action of the plan is not solved.
    """
    options = collect(values, source=scenario)
    pddl = (options.pddl[0], options.pddl[1]) if len(options.pddl) == 2 else ()
    loaded = load_scenario(scenario, overrides=options.overrides, pddl=pddl, meshes=options.meshes)
    planar = isinstance(loaded.world, World)
    _terminal.stream()  # no file to write: each outcome is shown as it settles

    def show(event: ProgressEvent) -> None:
        if as_json or event.finished is None or event.position is None:
            return
        if event.position == 0:
            _terminal.echo(f"{loaded.id}: plan {plan_id}, seed {options.seed}")
        _terminal.echo(_outcome_line(event.position, event.finished, planar=planar))

    result = execute_task_plan(loaded, plan_id, options, progress=show)
    outcomes, physics, motion = result.outcomes, result.physics, result.motion
    plan = result.plan
    solved = all(o.status is ActionStatus.SOLVED for o in outcomes)
    if as_json:
        document = {
            "scenario": loaded.id,
            "plan": plan_id,
            "actions": [str(a) for a in plan.actions],
            "physics": physics,
            "motion": motion,
            "seed": options.seed,
            "budget": options.budget,
            "solved": solved,
            "outcomes": [_outcome_json(i, o) for i, o in enumerate(outcomes)],
        }
        _terminal.echo_json(json.dumps(document, indent=2) + "\n")
    else:
        verdict = "every action solved" if solved else "plan failed"
        _terminal.echo(f"{verdict} (physics {physics}, motion {motion})")
    if not solved:
        nothing_feasible()
