"""Drawing a run: the world and each plan's executed trajectories (like the paper's Figs. 5–6).

matplotlib is imported when a plot is drawn, never at import time, and drawn
on a bare :class:`matplotlib.figure.Figure` (no pyplot, no backend switch), so
it needs no display and leaves the host program's matplotlib settings alone.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from physplan.errors import PhysplanError
from physplan.files import output_file
from physplan.models import ActionStatus, MotionKind, PlanEvaluation, Report, World, footprint

__all__ = ["PLOT_SUFFIXES", "check_plot_path", "plot_report"]

PLOT_SUFFIXES = (".png", ".svg")
"""File types :func:`plot_report` writes, chosen by the file's suffix."""

_ROBOT_COLOURS = ("tab:green", "tab:blue", "tab:purple", "tab:olive", "tab:cyan", "tab:brown")
_REGION_COLOURS = {
    "initial": "#cfe8cf",
    "goal": "#f6d6a8",
    "manipulatable": "#d6e4f5",
    "critical": "#f5d0d0",
    "corridor": "#eeeeee",
}


def check_plot_path(path: str | Path) -> Path:
    """``path`` as a :class:`~pathlib.Path`, if its suffix is one :func:`plot_report` writes.

    :raises PhysplanError: naming the file and the supported suffixes.
    """
    path = Path(path)
    if path.suffix.lower() not in PLOT_SUFFIXES:
        kind = path.suffix or "suffix-less"
        raise PhysplanError(f"{path}: cannot draw a {kind} file; use {' or '.join(PLOT_SUFFIXES)}")
    return path


def _patch(patches: Any, points: tuple[tuple[float, float], ...], **style: Any) -> Any:
    return patches.Polygon(points, closed=True, **style)


def _draw_world(ax: Any, patches: Any, world: World) -> None:
    b = world.bounds
    ax.add_patch(patches.Rectangle((b.x_min, b.y_min), b.x_max - b.x_min, b.y_max - b.y_min, fill=False, lw=1.5))
    for region in world.regions:
        colour = _REGION_COLOURS.get(region.kinds[0].value, "#eeeeee")
        ax.add_patch(_patch(patches, footprint(region.shape, region.pose), fc=colour, ec="none", alpha=0.7, zorder=0))
        ax.annotate(
            region.name, (region.pose.x, region.pose.y), fontsize=6, ha="center", va="center", color="#555555", zorder=1
        )
    for body in world.fixed:
        ax.add_patch(_patch(patches, footprint(body.shape, body.pose), fc="#999999", ec="#555555", zorder=2))


def _draw_plan(ax: Any, patches: Any, world: World, evaluation: PlanEvaluation, *, score: str, best: bool) -> None:
    _draw_world(ax, patches, world)
    moved: set[int] = set()
    for position, outcome in enumerate(evaluation.outcomes):
        states = outcome.trajectory.states
        if outcome.status is not ActionStatus.SOLVED or len(states) < 2:
            continue
        colour = _ROBOT_COLOURS[position % len(_ROBOT_COLOURS)]
        ax.plot(
            [s[0] for s in states],
            [s[1] for s in states],
            color=colour,
            lw=1.2,
            zorder=4,
            label=f"{position + 1} {outcome.action}",
        )
        if outcome.kind is MotionKind.PUSH and outcome.object_index is not None:
            o = world.object_offset(outcome.object_index)
            ax.plot([s[o] for s in states], [s[o + 1] for s in states], color="tab:red", lw=1.0, ls="--", zorder=4)
            moved.add(outcome.object_index)
    end = evaluation.outcomes[-1].end_state if evaluation.outcomes else world.initial_state()
    for i, body in enumerate(world.movable):
        ax.add_patch(
            _patch(patches, footprint(body.shape, body.pose), fill=False, ec="tab:red", ls=":", lw=0.8, zorder=3)
        )
        o = world.object_offset(i)
        if len(end) > o + 2:
            pose = body.pose.model_copy(update={"x": end[o], "y": end[o + 1], "yaw": end[o + 2]})
            face = "#e8a0a0" if i in moved else "#f0c8c8"
            ax.add_patch(_patch(patches, footprint(body.shape, pose), fc=face, ec="tab:red", lw=0.8, zorder=3))
    robot = world.robot
    ax.add_patch(patches.Circle((robot.pose.x, robot.pose.y), robot.shape.radius, fc="none", ec="tab:green", zorder=5))
    if len(end) >= 2:
        ax.add_patch(patches.Circle((end[0], end[1]), robot.shape.radius, fc="tab:green", ec="darkgreen", zorder=5))
    if evaluation.feasible:
        verdict = score or "feasible"
        if best:
            verdict += " (chosen)"
    else:
        failed = next((o for o in evaluation.outcomes if o.status is not ActionStatus.SOLVED), None)
        verdict = f"infeasible: {failed.action} {failed.status.value}" if failed else "infeasible"
    ax.set_title(f"plan {evaluation.plan_id}: {verdict}", fontsize=8, fontweight="bold" if best else "normal")
    ax.set_aspect("equal")
    b = world.bounds
    ax.set_xlim(b.x_min - 0.1, b.x_max + 0.1)
    ax.set_ylim(b.y_min - 0.1, b.y_max + 0.1)
    ax.tick_params(labelsize=6)
    if any(line.get_label()[:1] != "_" for line in ax.get_lines()):
        ax.legend(fontsize=5, loc="lower left", framealpha=0.8)


def plot_report(world: World, report: Report, path: str | Path) -> Path:
    """Draw ``world`` once per plan of ``report`` with the robot's and pushed objects' paths.

    The robot's path is drawn per action in its own colour, pushed objects'
    paths dashed red; boxes are dotted where they started and filled where the
    plan left them. The format follows the suffix (``.png`` or ``.svg``).

    :returns: the file written.
    :raises PhysplanError: for an unsupported suffix.
    """
    path = check_plot_path(path)
    from matplotlib import patches
    from matplotlib.figure import Figure

    count = max(1, len(report.evaluations))
    cols = min(count, 3)
    rows = math.ceil(count / cols)
    b = world.bounds
    aspect = (b.y_max - b.y_min) / (b.x_max - b.x_min)
    fig = Figure(figsize=(4.2 * cols, 4.2 * rows * aspect + 0.6))
    axes = fig.subplots(rows, cols, squeeze=False)
    for ax in axes.flat[count:]:
        ax.set_visible(False)
    symbol = report.cost.score.symbol if report.cost.score is not None else ""
    for ax, evaluation in zip(axes.flat, report.evaluations, strict=False):
        score = f"{symbol} = {evaluation.score:.5f}" if symbol and evaluation.score is not None else ""
        _draw_plan(ax, patches, world, evaluation, score=score, best=evaluation.plan_id == report.ranking.best)
    settings = ", ".join([f"seed {report.seed}", *(f"{sym} = {value}" for sym, value in report.cost.parameters)])
    fig.suptitle(f"{report.scenario}: {settings}", fontsize=9)
    fig.tight_layout()
    # A fixed date keeps SVG output reproducible for the same report.
    metadata = {"Date": None} if path.suffix.lower() == ".svg" else {"Software": "physplan"}
    with output_file(path) as temporary:
        fig.savefig(temporary, dpi=150, metadata=metadata, format=path.suffix.lower().lstrip("."))
    return path
