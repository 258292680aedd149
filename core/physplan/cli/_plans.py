"""``physplan plans`` and ``physplan graph``: the task plans of a scenario and its planning graph."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import click

from physplan.catalog import load_scenario
from physplan.cli import cli
from physplan.config import default_component
from physplan.errors import CapabilityError, ScenarioError
from physplan.models import PlanLimits, PlanSet, Scenario
from physplan.planning import plan_all, required_features
from physplan.plugins import get_plugin_manager
from physplan.tasklevel import load_domain_problem, planning_graph_dot


def _scenario(files: tuple[str, ...], knowledge: str | None) -> Scenario:
    if len(files) == 1:
        return load_scenario(files[0], knowledge=knowledge)
    if len(files) == 2:
        return load_domain_problem(files[0], files[1], knowledge=knowledge)
    raise click.UsageError("give SCENARIO or DOMAIN.pddl PROBLEM.pddl")


def plans_json(plans: PlanSet) -> dict[str, Any]:
    """The documented ``plans --json`` form."""
    return {
        "horizon": plans.horizon,
        "status": plans.status.value,
        "plans": [
            {
                "steps": [[str(a) for a in step] for step in plan.steps],
                "actions": [str(a) for a in plan.actions],
                "goal": plan.goal,
            }
            for plan in plans.plans
        ],
    }


def count_plans(scenario: Scenario, planner: str | None, *, horizon: int | None, extra_levels: int) -> dict[str, Any]:
    """The documented ``plans --count --json`` form: how many plans, counted by a planner with capability ``count``.

    :raises CapabilityError: if the planner cannot count or cannot handle the scenario.
    """
    component = get_plugin_manager().component("planner", planner or default_component("planner"))
    needed = sorted({"all-plans", "count", *required_features(scenario)})
    try:
        component.require(*needed)
    except CapabilityError as exc:
        raise CapabilityError(f"scenario {scenario.id!r} needs {', '.join(needed)} to count: {exc}") from None
    limits = PlanLimits(horizon=horizon, extra_levels=extra_levels)
    counted = component.create().count(scenario.domain, scenario.problem, limits)
    return {
        "horizon": counted.horizon,
        "status": str(counted.status.value),
        "classes": int(counted.classes),
        "linearisations": int(counted.linearisations),
        "planner": component.name,
    }


_horizon = click.option("--horizon", type=click.IntRange(min=0), help="Number of levels T (default: the paper's rule).")
_extra = click.option(
    "--extra-levels",
    type=click.IntRange(min=0),
    default=0,
    show_default=True,
    help="Levels added to the default horizon.",
)
_planner = click.option("--planner", help="Task planner (default: graphplan).")
_knowledge = click.option("--knowledge", help="Force the knowledge source.")


@cli.command()
@click.argument("files", nargs=-1, required=True, metavar="SCENARIO | DOMAIN.pddl PROBLEM.pddl")
@click.option("--json", "as_json", is_flag=True, help="Print JSON to stdout.")
@_horizon
@_extra
@click.option("--max-plans", type=click.IntRange(min=1), help="Stop after this many plans.")
@_planner
@click.option("--shortest", is_flag=True, help="Classic GraphPlan: the first plan only.")
@click.option(
    "--count",
    "count_only",
    is_flag=True,
    help="Only count the plan classes and their linearisations (sequential plans), without listing them.",
)
@_knowledge
def plans(  # noqa: PLR0917  (one parameter per click option)
    files: tuple[str, ...],
    as_json: bool,
    horizon: int | None,
    extra_levels: int,
    max_plans: int | None,
    planner: str | None,
    shortest: bool,
    count_only: bool,
    knowledge: str | None,
) -> None:
    """List every task plan of a scenario (trace classes, Foata steps, by length).

    Plans are listed by length, then by their actions in order, each as soon as it
    is found; --max-plans stops the search after that many.
    """
    if horizon is not None and extra_levels:
        raise click.UsageError("--horizon and --extra-levels exclude each other")
    if count_only and (shortest or max_plans is not None):
        raise click.UsageError("--count counts every plan: it excludes --shortest and --max-plans")
    scenario = _scenario(files, knowledge)
    if count_only:
        counted = count_plans(scenario, planner, horizon=horizon, extra_levels=extra_levels)
        if as_json:
            click.echo(json.dumps({key: value for key, value in counted.items() if key != "planner"}, indent=2))
            return
        classes = counted["classes"]
        click.echo(
            f"{scenario.id}: {counted['status']}, horizon {counted['horizon']}, {classes} plan"
            f"{'s' if classes != 1 else ''}, {counted['linearisations']} linearisations ({counted['planner']})"
        )
        return
    found = plan_all(
        scenario,
        planner,
        horizon=horizon,
        extra_levels=extra_levels,
        max_plans=max_plans,
        mode="shortest" if shortest else "all",
    )
    if as_json:
        click.echo(json.dumps(plans_json(found), indent=2))
        return
    count = len(found.plans)
    click.echo(
        f"{scenario.id}: {found.status.value}, horizon {found.horizon}, {count} plan{'s' if count != 1 else ''}"
        f" ({found.planner})"
    )
    for number, plan in enumerate(found.plans, start=1):
        click.echo(f"plan {number}: {len(plan.actions)} actions, {plan.height} steps, goal alternative {plan.goal}")
        for index, step in enumerate(plan.steps, start=1):
            click.echo(f"  {index:>3}. " + "  ".join(str(a) for a in step))


@cli.command()
@click.argument("files", nargs=-1, required=True, metavar="SCENARIO | DOMAIN.pddl PROBLEM.pddl")
@click.option("--dot", "dot_file", required=True, help="Write the DOT graph here ('-' for stdout).")
@click.option("--no-noops", is_flag=True, help="Leave the no-op actions out.")
@click.option("--mutexes", is_flag=True, help="Draw the mutex pairs (dashed red).")
@_horizon
@_extra
@_planner
@_knowledge
def graph(  # noqa: PLR0917  (one parameter per click option)
    files: tuple[str, ...],
    dot_file: str,
    no_noops: bool,
    mutexes: bool,
    horizon: int | None,
    extra_levels: int,
    planner: str | None,
    knowledge: str | None,
) -> None:
    """Write the planning graph up to the horizon as Graphviz DOT (the paper's Fig. 2)."""
    scenario = _scenario(files, knowledge)
    text = planning_graph_dot(
        scenario, planner, horizon=horizon, extra_levels=extra_levels, noops=not no_noops, mutexes=mutexes
    )
    if dot_file == "-":
        click.echo(text, nl=False)
        return
    target = Path(dot_file)
    if target.resolve() in {Path(f).resolve() for f in files}:
        raise ScenarioError("refusing to overwrite an input file with the graph", source=dot_file)
    try:
        target.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise ScenarioError(f"cannot write: {exc.strerror or exc}", source=dot_file) from None
    click.echo(f"wrote {target} ({text.count(' -> ')} edges)")
