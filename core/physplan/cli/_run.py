"""``physplan run``: every plan played out in physics, priced, ranked and explained.

Exit status: 0 when a feasible plan was chosen; 1 when the scenario was read
but nothing feasible was found (no task plan, or every plan infeasible; the
report is still printed and written); 2 for bad input or usage; 130 when
interrupted.
"""

from __future__ import annotations

from typing import Any

import click

from physplan.cli import _terminal, cli, nothing_feasible
from physplan.cli._options import collect, run_options
from physplan.cli._outputs import check_drawings, drawing_options, write_drawings
from physplan.cli._progress import progress_display
from physplan.cli._tables import plan_table, print_report, verdict
from physplan.files import write_atomically
from physplan.pipeline.run import RunResult, run_with_scenario

__all__ = ["plan_table", "print_report", "verdict"]


@cli.command("run")
@click.argument("scenario")
@run_options()
@click.option("--json", "json_file", default=None, metavar="FILE", help="Write the report as JSON ('-': stdout).")
@click.option(
    "--keep-trajectories",
    is_flag=True,
    help="Keep every action's trajectory in the JSON report (to draw or animate it later; larger file).",
)
@click.option(
    "--details",
    is_flag=True,
    help="Keep every action's applications and end state in the JSON report (by default only the chosen "
    "plan's, so the file grows with the plans, not plans x steps x objects).",
)
@drawing_options
@click.option("-q", "--quiet", is_flag=True, help="No progress display or log lines.")
def run_command(
    scenario: str,
    *,
    json_file: str | None,
    keep_trajectories: bool,
    details: bool,
    plot_file: str | None,
    html_file: str | None,
    animate_file: str | None,
    animation_frames: int,
    quiet: bool,
    **values: Any,
) -> None:
    """Play every task plan of SCENARIO out in physics, price it and choose the best.

    SCENARIO is a bundled name (see 'physplan scenarios') or a scenario file.
    Exit status: 0 a feasible plan was chosen, 1 none was (the report is still
    written), 2 bad input, 130 interrupted.
    """
    options = collect(values, source=scenario)
    # Check every output before the long part, so a typo costs nothing.
    drawings = check_drawings(
        plot_file, html_file, animate_file, inputs=[scenario], frames=animation_frames, json_file=json_file
    )
    console = _terminal.console(width=120)  # off a terminal: wide enough for a table of push actions

    def stopped(partial: RunResult) -> None:
        """Ctrl-C or SIGTERM: write what was finished (the report says it is incomplete), then stop."""
        if drawings.json is not None:
            write_atomically(drawings.json, partial.report.to_json(trajectories=keep_trajectories, details=details))
            _terminal.echo(f"physplan: wrote the incomplete report to {drawings.json}", err=True)

    with progress_display(quiet=quiet) as progress:
        result = run_with_scenario(scenario, options, progress=progress, on_stop=stopped)
    report = result.report
    if json_file == "-":
        _terminal.echo_json(report.to_json(trajectories=keep_trajectories, details=details))
    else:
        print_report(report, console)
    if drawings.json is not None:
        write_atomically(drawings.json, report.to_json(trajectories=keep_trajectories, details=details))

    def say(line: str) -> None:
        if json_file != "-":
            console.print(line, highlight=False)

    write_drawings(report, drawings, say)
    if not report.feasible:
        nothing_feasible()
