"""Pictures of a run in a scene in space: the propagator's own renders, one row per plan.

A planar world is drawn by physplan (:mod:`physplan.report.plot`); a scene in
space (an arm, bodies with 3D shapes) is drawn by the propagator that simulated
it, through :class:`~physplan.plugin.protocols.Rendering` (pybullet's
TinyRenderer, no display needed): the propagator named in the report is built
again, set to each state and asked for a picture. Each plan's row shows the
start and the world after each of its actions: the object an action picks or
places in orange, carried in the hand after a pick; a failed action's panel is
where physics left the world, titled with its status.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from physplan.errors import PhysplanError
from physplan.files import output_file
from physplan.models import ActionStatus, Report, Scene

if TYPE_CHECKING:
    import numpy as np
    import numpy.typing as npt
    from matplotlib.figure import Figure

__all__ = ["draw_scene_report", "plot_scene_report", "scene_frames"]

WIDTH, HEIGHT = 320, 240
"""Pixels of one picture."""


def _renderer(report: Report) -> Any:
    from physplan.plugin.manager import get_plugin_manager
    from physplan.plugin.protocols import Rendering

    info = report.component("physics")
    component = get_plugin_manager().component("propagator", info.name)
    propagator = component.create(**{k: v for k, v in info.options if v is not None})
    if not isinstance(propagator, Rendering):
        raise PhysplanError(f"{component.label} draws no pictures of a scene (it has no render(width, height))")
    return propagator


def scene_frames(
    report: Report, *, width: int = WIDTH, height: int = HEIGHT
) -> list[list[tuple[str, npt.NDArray[np.uint8], bool]]]:
    """Per plan (the start only when there is none): (title, picture, whether it failed) per panel.

    :raises PhysplanError: for a report that is not of a scene, or a propagator that cannot draw.
    """
    scene = report.world
    if not isinstance(scene, Scene):
        raise PhysplanError(f"the report of {report.scenario!r} is not of a scene in space")
    propagator = _renderer(report)
    cache: dict[tuple[tuple[float, ...], tuple[str, ...]], npt.NDArray[np.uint8]] = {}

    def picture(state: Sequence[float], highlight: tuple[str, ...]) -> npt.NDArray[np.uint8]:
        key = (tuple(state), highlight)
        if key not in cache:
            propagator.set_state(state)
            cache[key] = propagator.render(width, height, highlight=highlight)
        return cache[key]

    try:
        propagator.reset(scene)
        start = scene.initial_state()
        rows = []
        for evaluation in report.evaluations or (None,):
            row = [("start", picture(start, ()), False)]
            for position, outcome in enumerate(evaluation.outcomes if evaluation else (), start=1):
                if outcome.status is ActionStatus.SKIPPED:
                    break
                moved = {g.object for g in outcome.held} | ({outcome.object} if outcome.object else set())
                highlight = tuple(sorted(moved))
                failed = outcome.status is not ActionStatus.SOLVED
                title = f"{position}. {outcome.action}" + (f": {outcome.status.value}" if failed else "")
                row.append((title, picture(outcome.end_state, highlight), failed))
            rows.append(row)
    finally:
        close = getattr(propagator, "close", None)
        if callable(close):
            close()
    return rows


def draw_scene_report(report: Report) -> Figure:
    """A figure of the run: one row of pictures per plan (:func:`scene_frames`), its α in the row's label."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    rows = scene_frames(report)
    cols = max(len(row) for row in rows)
    fig = Figure(figsize=(2.6 * cols, 2.25 * len(rows) + 0.5))
    FigureCanvasAgg(fig)
    symbol = report.cost.score.symbol if report.cost.score is not None else ""
    for r, row in enumerate(rows):
        evaluation = report.evaluations[r] if report.evaluations else None
        for c, (title, image, failed) in enumerate(row):
            ax = fig.add_subplot(len(rows), cols, r * cols + c + 1)
            ax.imshow(image)
            ax.set_xticks([])
            ax.set_yticks([])
            ax.set_title(title, fontsize=7, color="tab:red" if failed else "black")
            if c == 0 and evaluation is not None:
                best = " (chosen)" if evaluation.plan_id == report.ranking.best else ""
                score = f", {symbol} = {evaluation.score:.4f}" if symbol and evaluation.score is not None else ""
                ax.set_ylabel(f"plan {evaluation.plan_id}{best}{score}", fontsize=7)
    fig.suptitle(f"{report.scenario}: seed {report.seed}", fontsize=9)
    fig.tight_layout()
    return fig


def plot_scene_report(report: Report, path: str | Path) -> Path:
    """Draw :func:`draw_scene_report` into ``path`` (``.png`` or ``.svg``)."""
    from physplan.report.plot import check_plot_path

    path = check_plot_path(path)
    fig = draw_scene_report(report)
    metadata = {"Date": None} if path.suffix.lower() == ".svg" else {"Software": "physplan"}
    with output_file(path) as temporary:
        fig.savefig(temporary, dpi=150, metadata=metadata, format=path.suffix.lower().lstrip("."))
    return path
