"""``physplan bench``: physplan runs as an OMPL benchmark log (and Planner Arena's database)."""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from pathlib import Path

import click
from rich.console import Console

from physplan.cli import _terminal, cli
from physplan.errors import PhysplanError
from physplan.knowledge.load import resolve_scenario
from physplan.pipeline.bench import (
    Problem,
    check_output_paths,
    convert_to_database,
    errors,
    parse_names,
    parse_seeds,
    read_problems,
    run_benchmark,
    summarise,
    summary_text,
    write_log,
    write_summary,
)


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
@click.argument("scenarios", nargs=-1, metavar="SCENARIO...")
@click.option(
    "--motion",
    callback=_names,
    help="Motion planners, comma-separated (default: each problem's, as physplan run picks it: track; the arm's).",
)
@click.option(
    "--physics",
    callback=_names,
    help="Physics engines, comma-separated (default: each problem's, as physplan run picks it: pymunk; pybullet).",
)
@click.option("--seeds", default="1-10", show_default=True, callback=_seeds, help="Seeds: 1-20, 1,4,9 or 1-3,7.")
@click.option("--out", "out", required=True, type=click.Path(path_type=Path), help="The OMPL benchmark log to write.")
@click.option("--db", "database", type=click.Path(path_type=Path), help="Also write Planner Arena's SQLite database.")
@click.option("--budget", type=click.IntRange(min=1), metavar="N", help="Propagation budget per action.")
@click.option(
    "--mu", type=click.FloatRange(0, 1), default=None, help="Weight μ of the push cost in α (paper cost model)."
)
@click.option("--planner", default=None, help="Task planner (default: graphplan).")
@click.option("--cost", default=None, help="Cost model (default: paper).")
@click.option(
    "--max-plans", type=click.IntRange(min=1), metavar="N", help="Evaluate at most N task plans per run (the first)."
)
@click.option(
    "--pddl",
    multiple=True,
    metavar="FILE",
    help="The PDDL domain and problem of a scene whose task is not laid out beside it (give it twice; "
    "one SCENARIO only).",
)
@click.option("--meshes", metavar="DIR", help="The folder of the scene's meshes (one SCENARIO only).")
@click.option(
    "--set",
    "overrides",
    multiple=True,
    metavar="ENTITY.PROPERTY=VALUE",
    help="What if, for every SCENARIO: e.g. --set panda.x=0 (repeatable; per problem: a problems file).",
)
@click.option(
    "--problems",
    "problems_file",
    type=click.Path(path_type=Path),
    help="A TOML file of [[problem]] tables (scenario, pddl, meshes, set), run after any SCENARIO.",
)
@click.option(
    "--summary",
    "summary_file",
    type=click.Path(path_type=Path),
    help="Also write the printed summary, one row per configuration, as JSON.",
)
@click.option("--force", is_flag=True, help="Overwrite existing output files.")
def bench_command(
    scenarios: tuple[str, ...],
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
    max_plans: int | None,
    pddl: tuple[str, ...],
    meshes: str | None,
    overrides: tuple[str, ...],
    problems_file: Path | None,
    summary_file: Path | None,
    force: bool,
) -> None:
    """Run every SCENARIO for every motion planner x physics engine x seed and write OMPL's benchmark log.

    Each SCENARIO is a bundled name, a scenario file or a TAMP benchmark scene
    (SCENE.xml, its PDDL files found beside it as 'physplan run' finds them;
    --pddl and --meshes name them for a single scene); --problems FILE adds
    the problems of a TOML file, each with its own task files and --set
    values (a base pose). One experiment; one
    planner configuration per problem, motion planner and engine
    (PROBLEM:MOTION+PHYSICS, or MOTION+PHYSICS for a single problem); one run
    per seed. Prints per configuration the success rate with its 95 % Wilson
    interval, the mean time split into task planning, motion planning and
    physics, the motion-planner calls, and the solved runs' plan length and
    costs. --db converts the log with OMPL's own ompl_benchmark_statistics
    into the database Planner Arena reads.
    """
    if not scenarios and problems_file is None:
        raise PhysplanError("name a SCENARIO or a --problems file")
    if (pddl or meshes is not None) and len(scenarios) != 1:
        raise PhysplanError(f"--pddl and --meshes name the task files of one scene; {len(scenarios)} were given")
    if pddl and len(pddl) != 2:
        raise PhysplanError(f"--pddl takes a domain and a problem file, got {len(pddl)} file(s)")
    sources = [resolve_scenario(name) for name in scenarios]
    problems = [
        Problem(
            source if Path(name).exists() else name,
            pddl=(pddl[0], pddl[1]) if pddl else (),
            meshes=meshes,
            overrides=overrides,
        )
        for name, source in zip(scenarios, sources, strict=True)
    ]
    if problems_file is not None:
        problems += read_problems(problems_file)
    inputs = [*sources, *map(Path, pddl), *([problems_file] if problems_file is not None else [])]
    inputs += [Path(p.scenario) for p in problems if Path(p.scenario).exists()]
    check_output_paths(out, database, inputs=inputs, force=force)  # before the long part
    if summary_file is not None:
        check_output_paths(summary_file, None, inputs=[*inputs, out, *([database] if database else [])], force=force)
    with _runs_bar(_terminal.console(err=True)) as progress:
        result = run_benchmark(
            problems,
            motion=motion or (),  # none named: each problem's default (a scene in space takes the arm's)
            physics=physics or (),
            seeds=seeds,
            budget=budget,
            mu=mu,
            planner=planner,
            cost=cost,
            max_plans=max_plans,
            progress=progress,
        )
    write_log(result, out)
    rows = summarise(result)
    _terminal.echo_text(summary_text(rows))
    for config, seed, message in errors(result):
        _terminal.echo(f"{config.settings.get('problem', '')} {config.motion}+{config.physics} seed {seed}: {message}")
    runs = sum(len(c.runs) for c in result.configs)
    _terminal.echo(
        f"wrote {out}: {len(result.configs)} planner configurations, {runs} runs ({result.total_time:.1f} s)"
    )
    if summary_file is not None:
        write_summary(rows, summary_file)
        _terminal.echo(f"wrote {summary_file}")
    if database is not None:
        convert_to_database(out, database)
        _terminal.echo(f"wrote {database} with ompl_benchmark_statistics (open it in Planner Arena)")
