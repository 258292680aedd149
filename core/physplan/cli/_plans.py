"""``physplan plans`` and ``physplan graph``: the task plans of a scenario and its planning graph."""

from __future__ import annotations

import json
from typing import Any

import click

from physplan.cli import _terminal, cli, nothing_feasible
from physplan.cli._options import overrides_option
from physplan.errors import ScenarioError
from physplan.files import check_output, write_atomically
from physplan.knowledge.load import load_scenario
from physplan.knowledge.pairs import load_domain_problem
from physplan.models import PlanSet, Scenario
from physplan.planning.plans import count_plans, plan_all, planning_graph_dot
from physplan.plugin.protocols import PlanCount


def _scenario(files: tuple[str, ...], knowledge: str | None, overrides: tuple[str, ...] = ()) -> Scenario:
    if len(files) == 1:
        return load_scenario(files[0], knowledge=knowledge, overrides=overrides)
    if len(files) == 2:
        if overrides:
            given = " ".join(f"--set {o}" for o in overrides)
            raise ScenarioError(
                f"cannot apply {given}: a PDDL domain and problem are task level only, "
                "with no physical properties to override",
                source=files[1],
            )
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


def dumps_plans(data: dict[str, Any]) -> str:
    """The ``plans --json`` text: indented, with each plan on one line.

    ``json.dumps(data, indent=2)`` runs the pure-Python encoder and puts every action
    on a line of its own (12 MB and 0.34 s for the 7,560 plans of miconic s7-0); one
    line per plan goes through the C encoder (6 MB, 0.08 s) and still reads as a list.
    """
    lines = ["{"]
    lines.extend(f"  {json.dumps(key)}: {json.dumps(value)}," for key, value in data.items() if key != "plans")
    plans = data["plans"]
    if not plans:
        lines.append('  "plans": []')
    else:
        lines.append('  "plans": [')
        lines.append(",\n".join("    " + json.dumps(plan) for plan in plans))
        lines.append("  ]")
    lines.append("}")
    return "\n".join(lines)


def count_json(counted: PlanCount) -> dict[str, Any]:
    """The documented ``plans --count --json`` form."""
    return {
        "horizon": counted.horizon,
        "status": str(counted.status.value),
        "classes": int(counted.classes),
        "linearisations": int(counted.linearisations),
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
@overrides_option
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
    overrides: tuple[str, ...],
) -> None:
    """List every task plan of a scenario (trace classes, Foata steps, by length).

    Plans are listed by length, then by their actions in order; --max-plans
    stops the search after that many. Exit status 1 when there is no plan
    (none is counted, with --count).
    """
    if horizon is not None and extra_levels:
        raise click.UsageError("--horizon and --extra-levels exclude each other")
    if count_only and (shortest or max_plans is not None):
        raise click.UsageError("--count counts every plan: it excludes --shortest and --max-plans")
    scenario = _scenario(files, knowledge, overrides)
    if count_only:
        counted, name = count_plans(scenario, planner, horizon=horizon, extra_levels=extra_levels)
        if as_json:
            _terminal.echo_json(json.dumps(count_json(counted), indent=2) + "\n")
        else:
            classes = counted.classes
            _terminal.echo(
                f"{scenario.id}: {counted.status.value}, horizon {counted.horizon}, {classes} plan"
                f"{'s' if classes != 1 else ''}, {counted.linearisations} linearisations ({name})"
            )
        if not counted.classes:
            nothing_feasible()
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
        _terminal.echo_json(dumps_plans(plans_json(found)) + "\n")
        if not found.plans:
            nothing_feasible()
        return
    count = len(found.plans)
    _terminal.echo(
        f"{scenario.id}: {found.status.value}, horizon {found.horizon}, {count} plan{'s' if count != 1 else ''}"
        f" ({found.planner})"
    )
    for number, plan in enumerate(found.plans, start=1):
        _terminal.echo(
            f"plan {number}: {len(plan.actions)} actions, {plan.height} steps, goal alternative {plan.goal + 1}"
        )
        for index, step in enumerate(plan.steps, start=1):
            _terminal.echo(f"  {index:>3}. " + "  ".join(str(a) for a in step))
    if not found.plans:
        nothing_feasible()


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
    target = None if dot_file == "-" else check_output(dot_file, inputs=files, what="DOT graph")
    scenario = _scenario(files, knowledge)
    text = planning_graph_dot(
        scenario, planner, horizon=horizon, extra_levels=extra_levels, noops=not no_noops, mutexes=mutexes
    )
    if target is None:
        _terminal.echo_text(text)
        return
    write_atomically(target, text)
    _terminal.echo(f"wrote {target} ({text.count(' -> ')} edges)")
