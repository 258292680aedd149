"""``physplan bench``: physplan runs as an OMPL benchmark log (and Planner Arena's database)."""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from pathlib import Path

import click
from rich.console import Console

from physplan.cli import _terminal, cli
from physplan.knowledge.load import resolve_scenario
from physplan.pipeline.bench import (
    check_output_paths,
    convert_to_database,
    parse_names,
    parse_seeds,
    run_benchmark,
    write_log,
)
from physplan.plugin.defaults import default_component


def _seeds(ctx: click.Context, param: click.Parameter, value: str) -> tuple[int, ...]:
    try:
        return parse_seeds(value)
    except ValueError as exc:
        raise click.BadParameter(str(exc)) from None


def _names(ctx: click.Context, param: click.Parameter, value: str | None) -> tuple[str, ...] | None:
    if value is None:
        return None
    names = parse_names(value)
    if not names:
        raise click.BadParameter(f"{value!r} names nothing; give comma-separated names")
    return names


@contextlib.contextmanager
def _runs_bar(console: Console) -> Iterator[Callable[[int, int, str], None] | None]:
    """Runs done / total with the time left on a terminal; nothing elsewhere."""
    if not console.is_terminal:
        yield None
        return
    from rich.progress import BarColumn, MofNCompleteColumn, TimeElapsedColumn, TimeRemainingColumn
    from rich.progress import Progress as RichProgress

    columns = (BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(), TimeRemainingColumn())
    with RichProgress(
        _terminal.PlainTextColumn("{task.description}"), *columns, console=console, transient=True
    ) as bar:
        task = bar.add_task("benchmark", total=None)

        def update(done: int, total: int, what: str) -> None:
            bar.update(task, completed=done, total=total, description=what)

        yield update


@cli.command("bench")
@click.argument("scenario")
@click.option("--motion", callback=_names, help="Motion planners, comma-separated (default: track).")
@click.option("--physics", callback=_names, help="Physics engines, comma-separated (default: pymunk).")
@click.option("--seeds", default="1-10", show_default=True, callback=_seeds, help="Seeds: 1-20, 1,4,9 or 1-3,7.")
@click.option("--out", "out", required=True, type=click.Path(path_type=Path), help="The OMPL benchmark log to write.")
@click.option("--db", "database", type=click.Path(path_type=Path), help="Also write Planner Arena's SQLite database.")
@click.option("--budget", type=click.IntRange(min=1), metavar="N", help="Propagation budget per action.")
@click.option(
    "--mu", type=click.FloatRange(0, 1), default=None, help="Weight μ of the push cost in α (paper cost model)."
)
@click.option("--planner", default=None, help="Task planner (default: graphplan).")
@click.option("--cost", default=None, help="Cost model (default: paper).")
@click.option("--force", is_flag=True, help="Overwrite existing output files.")
def bench_command(
    scenario: str,
    *,
    motion: tuple[str, ...] | None,
    physics: tuple[str, ...] | None,
    seeds: tuple[int, ...],
    out: Path,
    database: Path | None,
    budget: int | None,
    mu: float | None,
    planner: str | None,
    cost: str | None,
    force: bool,
) -> None:
    """Run SCENARIO for every motion planner x physics engine x seed and write OMPL's benchmark log.

    One experiment, one planner configuration per motion planner and engine,
    one run per seed. --db converts the log with OMPL's own
    ompl_benchmark_statistics into the database Planner Arena reads.
    """
    source = resolve_scenario(scenario)
    check_output_paths(out, database, inputs=[source], force=force)  # before the long part
    motions = motion or (default_component("motion"),)
    engines = physics or (default_component("propagator"),)
    with _runs_bar(_terminal.console(err=True)) as progress:
        result = run_benchmark(
            source if Path(scenario).exists() else scenario,
            motion=motions,
            physics=engines,
            seeds=seeds,
            budget=budget,
            mu=mu,
            planner=planner,
            cost=cost,
            progress=progress,
        )
    write_log(result, out)
    runs = sum(len(c.runs) for c in result.configs)
    _terminal.echo(
        f"wrote {out}: {len(result.configs)} planner configurations, {runs} runs ({result.total_time:.1f} s)"
    )
    if database is not None:
        convert_to_database(out, database)
        _terminal.echo(f"wrote {database} with ompl_benchmark_statistics (open it in Planner Arena)")
