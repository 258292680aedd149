"""``physplan study``: a ranking as a distribution over seeds, parameters and components.

Runs the cross product of the scenarios and every list given, records each run
in ``DIR/runs.jsonl`` as it finishes (a rerun resumes), then prints one table
per configuration and writes ``DIR/summary.json`` and the plots. Exit status:
0 when every run is recorded and some run chose a plan, 1 when none did, 2 for
bad input (or a worker that died: the finished runs are kept), 130 interrupted.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import click
from click.core import ParameterSource
from rich.console import Console
from rich.table import Table

from physplan.cli import _terminal, cli, nothing_feasible
from physplan.cli._options import parse_component_option, run_options
from physplan.study.config import (
    parse_floats,
    parse_grid,
    parse_names,
    parse_perturb,
    parse_seeds,
    read_study_file,
    study_from,
)
from physplan.study.runner import StudyProgress, run_study

__all__ = ["print_summary"]

# The RunOptions a study takes as lists (or not at all): its own options below.
_OWN = ("physics", "motion", "cost", "mu", "seed", "workers", "executor", "action_timeout", "overrides")


def _parsed(parse: Callable[[Any], Any]) -> Callable[[click.Context, click.Parameter, Any], Any]:
    def callback(_ctx: click.Context, param: click.Parameter, value: Any) -> Any:
        if value is None or value == ():
            return None
        try:
            if isinstance(value, tuple):
                return tuple(parse(item) for item in value)
            return parse(value)
        except ValueError as exc:
            raise click.BadParameter(str(exc), param=param) from None

    return callback


def _names(_ctx: click.Context, param: click.Parameter, values: tuple[str, ...]) -> tuple[str, ...]:
    """Every name of a repeatable comma-separated option (``--physics pymunk,pybullet --physics x``)."""
    try:
        return tuple(name for value in values for name in parse_names(value))
    except ValueError as exc:
        raise click.BadParameter(f"{exc} in {list(values)!r}; give comma-separated names", param=param) from None


@cli.command("study")
@click.argument("scenarios", nargs=-1, metavar="[SCENARIO]...")
@click.option(
    "-f",
    "--file",
    "study_file",
    default=None,
    metavar="STUDY.toml",
    help="Read the study from a TOML file; flags override it.",
)
@click.option("--out", default=None, metavar="DIR", help="Folder of the results (created; a rerun resumes there).")
@click.option(
    "--seeds",
    default=None,
    metavar="SEEDS",
    callback=_parsed(parse_seeds),
    help="Seeds: 1-20, 1,2,5 or 1-5,8 [default: 1].",
)
@click.option(
    "--physics",
    multiple=True,
    metavar="NAMES",
    callback=_names,
    help="Propagators, e.g. pymunk,pybullet [default: the configured one].",
)
@click.option(
    "--motion",
    multiple=True,
    metavar="NAMES",
    callback=_names,
    help="Motion planners, e.g. kpiece1,rrt [default: the configured one].",
)
@click.option(
    "--cost", multiple=True, metavar="NAMES", callback=_names, help="Cost models [default: the configured one]."
)
@click.option(
    "--mu",
    default=None,
    metavar="VALUES",
    callback=_parsed(parse_floats),
    help="μ values in [0, 1] every run is ranked at, e.g. 0,0.5,1 (no physics rerun).",
)
@click.option(
    "--set",
    "grids",
    multiple=True,
    metavar="ENTITY.PROPERTY=V1,V2,...",
    callback=_parsed(parse_grid),
    help="A what-if grid, e.g. box_c.mass=1,2,4,6 (kg). Repeatable: the grids' cross product.",
)
@click.option(
    "--perturb",
    default=None,
    metavar="PROP=SPREAD,...",
    callback=_parsed(parse_perturb),
    help="Draw every movable object's mass and/or friction uniformly within ±SPREAD, e.g. mass=10%,friction=20%.",
)
@click.option(
    "--samples",
    type=click.IntRange(min=1),
    default=None,
    metavar="N",
    help="Perturbed worlds per configuration [default: 1].",
)
@click.option(
    "--perturb-seed",
    type=click.IntRange(min=1),
    default=None,
    metavar="N",
    help="Seed of the perturbation draws [default: 1].",
)
@run_options(exclude=_OWN)
@click.option("--executor", default=None, metavar="NAME", help="Where the runs execute: local (default) or dask.")
@click.option(
    "--workers",
    type=click.IntRange(min=1),
    default=None,
    metavar="N",
    help="Runs at a time; results do not depend on it [default: 1].",
)
@click.option(
    "--address",
    default=None,
    metavar="tcp://HOST:PORT",
    help="Scheduler of an existing Dask cluster (--executor dask).",
)
@click.option("--no-plots", is_flag=True, help="Do not draw the plots.")
@click.option("-q", "--quiet", is_flag=True, help="No progress display.")
@click.pass_context
def study_command(ctx: click.Context, /, scenarios: tuple[str, ...], **values: Any) -> None:
    """Run SCENARIO... over seeds, engines, planners, μ values and what-if grids; summarise the choices.

    Every run is recorded in DIR/runs.jsonl as it finishes; running the same
    study again skips the recorded runs. DIR/summary.json holds, per
    configuration, each plan's share of runs in which it was chosen (with a
    95 % Wilson interval), cost medians and IQRs, failures by status and the μ
    at which the choice flips; DIR/*.png plot them.
    """
    settings: dict[str, Any] = {}
    study_file = values.pop("study_file")
    if study_file is not None:
        settings.update(read_study_file(study_file))
    given = {name for name in values if ctx.get_parameter_source(name) is ParameterSource.COMMANDLINE}
    if scenarios:
        settings["scenarios"] = scenarios
    for name in ("seeds", "mu", "samples", "perturb_seed", "executor", "workers", "address", "planner"):
        if name in given:
            settings[name] = values[name]
    for name in ("budget", "horizon", "extra_levels", "max_plans"):
        if name in given:
            settings[name] = values[name]
    for name in ("physics", "motion", "cost"):
        if name in given:
            settings[name] = values[name]
    if "grids" in given:
        settings["grid"] = tuple(_merged(settings.get("grid", ()), values["grids"]).items())
    if "perturb" in given:
        settings["perturb"] = tuple(_merged(settings.get("perturb", ()), values["perturb"]).items())
    if "component_options" in given:
        flags = [parse_component_option(text) for text in values["component_options"]]
        earlier = {(kind, name): value for kind, name, value in settings.get("component_options", ())}
        earlier.update({(kind, name): value for kind, name, value in flags})
        settings["component_options"] = tuple((kind, name, value) for (kind, name), value in earlier.items())
    out = values["out"] if values["out"] is not None else settings.pop("out", None)
    settings.pop("out", None)
    if "scenarios" not in settings:
        raise click.UsageError("give a SCENARIO (or a study file with scenarios)")
    if out is None:
        raise click.UsageError("give --out DIR (or out in the study file)")
    study = study_from(settings, origin=study_file or "physplan study")
    console = _terminal.console(width=140)
    with _progress_bar(quiet=values["quiet"]) as progress:
        outcome = run_study(study, out, progress=progress, plots=not values["no_plots"])
    print_summary(outcome.summary, console)
    folder = Path(out)
    note = f"{outcome.ran} runs done now, {outcome.resumed} were recorded already"
    if outcome.dropped:
        note += "; an incomplete last line (an interrupted write) was dropped"
    console.print(f"{note}; runs: {folder / 'runs.jsonl'}", highlight=False, soft_wrap=True)
    console.print("written: " + ", ".join(str(path) for path in outcome.files), highlight=False, soft_wrap=True)
    if not any(
        plan["best"] for c in outcome.summary["configurations"] for entry in c["by_mu"] for plan in entry["plans"]
    ):
        nothing_feasible()


def _merged(earlier: Sequence[tuple[str, Any]], later: Sequence[tuple[str, Any]]) -> dict[str, Any]:
    merged = dict(earlier)
    merged.update(dict(later))
    return merged


@contextmanager
def _progress_bar(*, quiet: bool) -> Iterator[Callable[[StudyProgress], None] | None]:
    """A rich progress bar on stderr on a terminal (runs done / total, failures, ETA); nothing elsewhere."""
    console = _terminal.console(err=True)
    if quiet or not console.is_terminal:
        yield None
        return
    from rich.progress import BarColumn, MofNCompleteColumn, TimeElapsedColumn, TimeRemainingColumn
    from rich.progress import Progress as RichProgress

    with RichProgress(
        _terminal.PlainTextColumn("{task.description}", style="progress.description"),
        BarColumn(),
        MofNCompleteColumn(),
        _terminal.PlainTextColumn("runs, {task.fields[failed]} failed"),
        TimeElapsedColumn(),
        _terminal.PlainTextColumn("eta"),
        TimeRemainingColumn(),
        console=console,
        transient=True,
    ) as bar:
        task = bar.add_task("checking the study", total=None, failed=0)

        def update(event: StudyProgress) -> None:
            what = (
                f"done: {event.last}"
                if event.last
                else (f"resuming: {event.resumed} recorded" if event.resumed else "starting")
            )
            bar.update(task, completed=event.done, total=event.total, failed=event.failed, description=what)

        yield update


def _quartiles(value: Mapping[str, Any] | None) -> str:
    if value is None:
        return "–"
    text = f"{value['median']:.4g} [{value['q1']:.4g}–{value['q3']:.4g}]"
    cv = value.get("cv")
    return text if cv is None else f"{text} cv {100 * cv:.1f} %"


def _share(plan: Mapping[str, Any]) -> str:
    if plan["share"] is None:
        return "–"
    return f"{plan['share']:.0%} [{plan['low']:.0%}–{plan['high']:.0%}]"


def _title(configuration: Mapping[str, Any]) -> str:
    parts = [
        Path(configuration["scenario"]).name,
        configuration["physics"],
        configuration["motion"],
        configuration["cost"],
        *configuration["grid"],
    ]
    if configuration["perturb"]:
        parts.append("perturbed " + ", ".join(f"{p} ±{s:.0%}" for p, s in configuration["perturb"]))
    runs = f"{configuration['runs']} of {configuration['planned']} runs"
    if configuration["errors"]:
        runs += f", {configuration['errors']} errors"
    return f"{' · '.join(parts)} ({runs})"


def configuration_table(configuration: Mapping[str, Any]) -> Table:
    """One configuration: per plan and μ, the share chosen, the score, the costs, the failures."""
    schema = configuration["cost_schema"] or {"components": [], "score": None}
    score = schema["score"]
    table = Table(title=_title(configuration), title_justify="left")
    table.add_column("plan", justify="right")
    table.add_column("μ", justify="right")
    table.add_column("chosen [95 % CI]", justify="right")
    if score is not None:
        table.add_column(f"{score['symbol']} median [IQR]", justify="right")
    for component in schema["components"]:
        unit = f" ({component['unit']})" if component["unit"] else ""
        table.add_column(f"{component['name']}{unit} median [IQR], cv", justify="right")
    table.add_column("failed")
    for plan in configuration["plans"]:
        for index, entry in enumerate(configuration["by_mu"]):
            chosen = next(p for p in entry["plans"] if p["id"] == plan["id"])
            first = index == 0
            mu = "default" if entry["mu"] is None else f"{entry['mu']:g}"
            cells = [str(plan["id"]) if first else "", mu, _share(chosen)]
            if score is not None:
                cells.append(_quartiles(chosen["score"]))
            for component in schema["components"]:
                cells.append(_quartiles(plan["costs"].get(component["name"])) if first else "")
            failures = ", ".join(f"{status} {count}" for status, count in plan["failures"].items())
            cells.append((failures or "0") if first else "")
            table.add_row(*cells)
        table.add_section()
    return table


def _flip_line(configuration: Mapping[str, Any]) -> str:
    flips = configuration["flips"]
    if flips:
        return "; ".join(
            f"choice flips from plan {f['from']} to plan {f['to']} at μ ≈ {f['mu']:.3g} "
            f"(between {f['between'][0]:g} and {f['between'][1]:g})"
            for f in flips
        )
    entries = [e for e in configuration["by_mu"] if e["runs"]]
    if len(entries) < 2:
        return ""
    leaders = []
    for entry in entries:
        top = max((plan["best"] for plan in entry["plans"]), default=0)
        leaders.append({plan["id"] for plan in entry["plans"] if top and plan["best"] == top})
    if all(len(group) == 1 for group in leaders) and len(set.union(*leaders)) == 1:
        return f"no flip: plan {leaders[0].pop()} is chosen most often at every μ"
    return "no clear flip (ties between plans, or μ values where no plan is chosen)"


def print_summary(summary: Mapping[str, Any], console: Console) -> None:
    """Every configuration's table, the flip points, and each plan's actions."""
    plans: dict[tuple[str, int], str] = {}
    for configuration in summary["configurations"]:
        console.print(configuration_table(configuration))
        line = _flip_line(configuration)
        if line:
            console.print(line, highlight=False, soft_wrap=True)
        for message, count in configuration["error_messages"].items():
            console.print(f"{count} run(s) ended in an error: {message}", highlight=False, soft_wrap=True)
        console.print()
        for plan in configuration["plans"]:
            plans.setdefault((Path(configuration["scenario"]).name, plan["id"]), plan["plan"])
    several = len({scenario for scenario, _ in plans}) > 1
    for (scenario, plan_id), text in sorted(plans.items()):
        where = f"{scenario} " if several else ""
        console.print(f"{where}plan {plan_id}: {text}", highlight=False, soft_wrap=True)
    runs = summary["runs"]
    console.print(f"{runs['finished']} of {runs['planned']} runs recorded ({runs['errors']} errors)", highlight=False)
