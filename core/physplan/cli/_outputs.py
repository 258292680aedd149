"""The drawings a report can be written as: ``--plot``, ``--html`` and ``--animate``, for ``run`` and ``show-report``.

Every output is checked before the long part of a command (:func:`check_drawings`)
and written atomically once the report exists (:func:`write_drawings`).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

import click

from physplan.files import check_outputs
from physplan.models import Report, Scene, World

__all__ = ["Drawings", "check_drawings", "drawing_options", "write_drawings"]

F = TypeVar("F", bound=Callable[..., Any])


def drawing_options(function: F) -> F:
    """Add ``--plot``, ``--html``, ``--animate`` and ``--frames`` to a command."""
    function = click.option(
        "--frames",
        "animation_frames",
        type=click.IntRange(min=2, max=2000),
        default=90,
        show_default=True,
        metavar="N",
        help="Frames of the --animate file, spread over the longest plan's simulated time (10 per second).",
    )(function)
    function = click.option(
        "--animate",
        "animate_file",
        default=None,
        metavar="FILE",
        help="Replay every plan's trajectories as an animation (.gif; .mp4 with ffmpeg).",
    )(function)
    function = click.option(
        "--html",
        "html_file",
        default=None,
        metavar="FILE",
        help="Write one self-contained HTML report (tables, chosen plan, plot, provenance).",
    )(function)
    return click.option(
        "--plot", "plot_file", default=None, metavar="FILE", help="Draw each plan's trajectories (.png/.svg)."
    )(function)


@dataclass(frozen=True)
class Drawings:
    """The checked output paths of a command (``None``: not asked for)."""

    plot: Path | None = None
    html: Path | None = None
    animation: Path | None = None
    frames: int = 90
    json: Path | None = None
    """The JSON report (``run --json``), checked with the drawings."""


def check_drawings(
    plot_file: str | None,
    html_file: str | None,
    animate_file: str | None,
    *,
    inputs: Iterable[str | Path],
    frames: int = 90,
    json_file: str | None = None,
) -> Drawings:
    """Check every asked-for output before any work: suffix, folder, not a link, not an input, no two the same.

    :param json_file: the JSON report's path too (``-``: standard output, not a file).
    :raises PhysplanError: in one line naming the file.
    """
    from physplan.report.animate import check_animation_path
    from physplan.report.html import check_html_path
    from physplan.report.plot import check_plot_path

    sources = list(inputs)
    plot = check_plot_path(plot_file) if plot_file is not None else None
    html = check_html_path(html_file) if html_file is not None else None
    animation = check_animation_path(animate_file) if animate_file is not None else None
    json = json_file if json_file not in (None, "-") else None
    checked = check_outputs(
        [(json, "JSON report"), (plot, "plot"), (html, "HTML report"), (animation, "animation")], inputs=sources
    )
    return Drawings(plot=plot, html=html, animation=animation, frames=frames, json=checked[0])


def write_drawings(report: Report, drawings: Drawings, say: Callable[[str], None]) -> None:
    """Write what ``drawings`` asks for from ``report``, telling ``say`` each file and how long it took.

    :raises PhysplanError: for an animation of a report without trajectories.
    """
    from physplan.report.animate import animate_report
    from physplan.report.html import write_html
    from physplan.report.plot import plot_report

    if drawings.plot is not None and isinstance(report.world, World) and report.evaluations:
        began = time.perf_counter()
        plot_report(report.world, report, drawings.plot)
        say(f"plot written to {drawings.plot} ({time.perf_counter() - began:.1f} s)")
    elif drawings.plot is not None and isinstance(report.world, Scene):
        from physplan.report.scene import plot_scene_report

        began = time.perf_counter()
        plot_scene_report(report, drawings.plot)
        say(f"plot written to {drawings.plot} ({time.perf_counter() - began:.1f} s, the propagator's renders)")
    if drawings.html is not None:
        began = time.perf_counter()
        write_html(report, drawings.html)
        size = drawings.html.stat().st_size
        say(f"HTML report written to {drawings.html} ({size / 1024:.0f} KiB, {time.perf_counter() - began:.1f} s)")
    if drawings.animation is not None:
        began = time.perf_counter()
        animate_report(report, drawings.animation, frames=drawings.frames)
        say(f"animation written to {drawings.animation} ({time.perf_counter() - began:.1f} s)")
