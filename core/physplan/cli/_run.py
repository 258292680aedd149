"""``physplan run``: every plan played out in physics, priced, ranked and explained."""

from __future__ import annotations

import contextlib
import time
from collections.abc import Iterator
from pathlib import Path

import click
from rich.console import Console
from rich.table import Table

from physplan.cli import cli
from physplan.cli._options import overrides_option
from physplan.models import MotionKind, MotionRequest, PlanEvaluation, Report
from physplan.pipeline import Progress, run_with_scenario
from physplan.plot import check_plot_path, plot_report


def _cost(value: float | None) -> str:
    return "∞" if value is None else f"{value:.5f}"


def plan_table(report: Report, evaluation: PlanEvaluation) -> Table:
    """One plan as in the paper's Table I: per-action move and push costs, totals, α."""
    alpha = report.ranking.alpha(evaluation.plan_id)
    chosen = evaluation.plan_id == report.ranking.best
    title = f"plan {evaluation.plan_id}" + (" (chosen)" if chosen else "")
    table = Table(title=title, title_justify="left", title_style="bold" if chosen else "")
    table.add_column("#", justify="right")
    table.add_column("action")
    table.add_column("status")
    table.add_column("move (N·m·s)", justify="right")
    table.add_column("push (J/s)", justify="right")
    for position, (outcome, cost) in enumerate(zip(evaluation.outcomes, evaluation.costs, strict=True), start=1):
        move = _cost(cost) if outcome.kind is MotionKind.MOVE else ""
        push = _cost(cost) if outcome.kind is MotionKind.PUSH else ""
        table.add_row(str(position), str(outcome.action), outcome.status.value, move, push)
    table.add_section()
    table.add_row("", "total", "", _cost(evaluation.move_cost), _cost(evaluation.push_cost))
    table.add_row("", "task-feasibility α", "", "", "infeasible" if alpha is None else f"{alpha:.5f}")
    return table


def print_report(report: Report, console: Console) -> None:
    """The tables of every plan, then the verdict and why each other plan lost or failed."""
    for evaluation in report.evaluations:
        console.print(plan_table(report, evaluation))
        console.print()
    best = report.best
    if best is None:
        console.print(f"[bold]no feasible plan[/bold] (μ = {report.mu}, seed {report.seed})")
    else:
        alpha = report.ranking.alpha(best.plan_id)
        console.print(
            f"[bold]chosen: plan {best.plan_id}[/bold] (α = {alpha:.5f}, μ = {report.mu}, seed {report.seed}): "
            f"{best.plan}",
            soft_wrap=True,
        )
    for plan_id, why in report.ranking.reasons:
        console.print(f"plan {plan_id}: {why}", soft_wrap=True, highlight=False)


@contextlib.contextmanager
def _progress_bar(console: Console) -> Iterator[Progress | None]:
    """A rich progress bar on a terminal; nothing otherwise (pipes, files, tests)."""
    if not console.is_terminal:
        yield None
        return
    from rich.progress import BarColumn, MofNCompleteColumn, TextColumn, TimeElapsedColumn
    from rich.progress import Progress as RichProgress

    with RichProgress(
        TextColumn("[progress.description]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=console,
        transient=True,
    ) as bar:
        task = bar.add_task("reading the scenario, task planning", total=None)

        def update(done: int, total: int, what: str) -> None:
            bar.update(task, completed=done, total=total, description=what)

        yield update


@cli.command("run")
@click.argument("scenario")
@click.option("--planner", default=None, help="Task planner (default: graphplan).")
@click.option("--physics", default=None, help="Propagator: pymunk or pybullet (default: pymunk).")
@click.option("--motion", default=None, help="Motion planner (default: kpiece1).")
@click.option("--cost", default=None, help="Cost model (default: paper).")
@click.option("--mu", type=float, default=0.5, show_default=True, help="Weight μ of the push cost in α, in [0, 1].")
@click.option("--seed", type=int, default=1, show_default=True, help="The one seed (≥ 1) of planners and simulators.")
@click.option(
    "--budget",
    type=int,
    default=None,
    metavar="N",
    help=f"Propagation budget per action (default: {MotionRequest.model_fields['budget'].default}).",
)
@click.option("--workers", type=int, default=1, show_default=True, metavar="N", help="Worker processes.")
@click.option("--json", "json_file", default=None, metavar="FILE", help="Write the report as JSON ('-': stdout).")
@click.option("--plot", "plot_file", default=None, metavar="FILE", help="Draw each plan's trajectories (.png/.svg).")
@click.option("--horizon", type=int, default=None, metavar="T", help="Task-planning horizon (default: planner's rule).")
@click.option("--extra-levels", type=int, default=0, metavar="K", help="Levels added to the default horizon.")
@click.option("--max-plans", type=int, default=None, metavar="N", help="Evaluate at most N plans.")
@overrides_option
def run_command(
    scenario: str,
    *,
    planner: str | None,
    physics: str | None,
    motion: str | None,
    cost: str | None,
    mu: float,
    seed: int,
    budget: int | None,
    workers: int,
    json_file: str | None,
    plot_file: str | None,
    horizon: int | None,
    extra_levels: int,
    max_plans: int | None,
    overrides: tuple[str, ...],
) -> None:
    """Play every task plan of SCENARIO out in physics, price it and choose the best.

    SCENARIO is a bundled name (see 'physplan scenarios') or a scenario file.
    """
    plot_path = check_plot_path(plot_file) if plot_file else None  # fail before the long part
    console = Console()
    if not console.is_terminal:
        console = Console(width=120)  # wide enough for a table of push actions in files and pipes
    with _progress_bar(Console(stderr=True)) as progress:
        loaded, report = run_with_scenario(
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
    if json_file == "-":
        click.echo(report.to_json(), nl=False)
    else:
        print_report(report, console)
        if json_file:
            Path(json_file).write_text(report.to_json(), encoding="utf-8")
    if plot_path is not None and loaded.world is not None:
        began = time.perf_counter()
        plot_report(loaded.world, report, plot_path)
        if json_file != "-":
            console.print(f"plot written to {plot_path} ({time.perf_counter() - began:.1f} s)", highlight=False)
