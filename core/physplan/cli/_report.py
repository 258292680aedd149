"""``physplan show-report FILE``: a JSON report read back, shown as ``physplan run`` showed it, and drawn again."""

from __future__ import annotations

import click

from physplan.cli import _terminal, cli
from physplan.cli._outputs import check_drawings, drawing_options, write_drawings
from physplan.cli._tables import print_report
from physplan.errors import PhysplanError
from physplan.models import Report

__all__ = ["provenance_lines"]


def provenance_lines(report: Report) -> list[str]:
    """How the report was made, in a few lines: inputs, components, software, machine, start."""
    p = report.provenance
    sha = report.scenario_sha256[:16] + "…" if report.scenario_sha256 else "not from a file"
    components = ", ".join(
        f"{stage} {c.name} ({c.distribution or c.plugin} {c.version})" for stage, c in report.components
    )
    libraries = ", ".join(f"{name} {version}" for name, version in p.libraries)
    horizon = "" if report.horizon is None else f", horizon {report.horizon}"
    lines = [
        f"scenario {report.scenario} (sha256 {sha}), seed {report.seed}, budget {report.budget}{horizon}",
        f"components: {components}",
    ]
    if p.physplan:
        lines.append(f"made with physplan {p.physplan} on {p.python}, {p.platform}, started {p.started}")
    if libraries:
        lines.append(f"libraries: {libraries}")
    return lines


@cli.command("show-report")
@click.argument("report_file", metavar="FILE")
@drawing_options
def show_report(
    report_file: str,
    *,
    plot_file: str | None,
    html_file: str | None,
    animate_file: str | None,
    animation_frames: int,
) -> None:
    """Print the tables of the JSON report FILE (from 'physplan run --json') and how it was made.

    With --plot, --html or --animate it draws the report again; an animation
    needs a report written with --keep-trajectories.
    """
    drawings = check_drawings(plot_file, html_file, animate_file, inputs=[report_file], frames=animation_frames)
    report = Report.from_json(report_file)
    if drawings.animation is not None and not report.has_trajectories:
        raise PhysplanError(
            f"{report_file}: has no trajectories to animate (write it with 'physplan run --keep-trajectories')"
        )
    console = _terminal.console(width=120)
    print_report(report, console)
    console.print()
    for line in provenance_lines(report):
        console.print(line, highlight=False, soft_wrap=True)
    write_drawings(report, drawings, lambda line: console.print(line, highlight=False))
