"""Drawing a run: the world and each plan's executed trajectories (like the paper's Figs. 5–6).

Every panel is one plan in the world, with axes in metres. Regions and boxes
are labelled by name where the label overlaps nothing else (or beside the
thing with a thin leader line); each plan's actions are listed in a legend
under its panel, and a key and a caption under the figure say what each mark
means.

matplotlib is imported when a plot is drawn, never at import time, and drawn
on a bare :class:`matplotlib.figure.Figure` (no pyplot, no backend switch), so
it needs no display and leaves the host program's matplotlib settings alone.
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from physplan.errors import PhysplanError
from physplan.files import output_file
from physplan.models import ActionStatus, PlanEvaluation, Report, World, footprint
from physplan.printable import printable

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "CAPTION",
    "PLOT_SUFFIXES",
    "add_key",
    "check_plot_path",
    "draw_report",
    "draw_world",
    "draw_world_background",
    "figure_png",
    "figure_svg",
    "label_world",
    "panel_axes",
    "plot_report",
]

PLOT_SUFFIXES = (".png", ".svg")
"""File types :func:`plot_report` writes, chosen by the file's suffix."""

CAPTION = (
    "Solid lines: the robot's path, one colour per action, numbered as in the legend under each plan.  "
    "Dashed red: the path of a pushed box.\n"
    "Dotted outline: a box where it started; filled: where the plan left it (darker if pushed).  "
    "Open circle: the robot's start; filled: where it ended.  Grey: walls."
)
"""What the marks of a plot mean; printed under every figure :func:`draw_report` draws."""

ROBOT_COLOURS = ("tab:green", "tab:blue", "tab:purple", "tab:olive", "tab:cyan", "tab:brown", "tab:pink", "tab:gray")
"""The colour of the robot's path in a plan's i-th action (cycling)."""

REGION_COLOURS = {
    "initial": "#cfe8cf",
    "goal": "#f6d6a8",
    "manipulatable": "#d6e4f5",
    "critical": "#f5d0d0",
    "corridor": "#eeeeee",
}
"""Fill of a region by its first kind."""

_PANEL_WIDTH = 4.6  # inches of world per panel: 10 m floors read at ~0.45 in/m
_FONT = 7.5


def check_plot_path(path: str | Path) -> Path:
    """``path`` as a :class:`~pathlib.Path`, if its suffix is one :func:`plot_report` writes.

    :raises PhysplanError: naming the file and the supported suffixes.
    """
    path = Path(path)
    if path.suffix.lower() not in PLOT_SUFFIXES:
        kind = path.suffix or "suffix-less"
        raise PhysplanError(f"{path}: cannot draw a {kind} file; use {' or '.join(PLOT_SUFFIXES)}")
    return path


def _polygon(points: Sequence[tuple[float, float]], **style: Any) -> Any:
    from matplotlib import patches

    return patches.Polygon(points, closed=True, **style)


def draw_world_background(ax: Axes, world: World) -> None:
    """The floor's bounds, the regions (shaded) and the fixed obstacles (grey), axes in metres."""
    b = world.bounds
    from matplotlib import patches

    ax.add_patch(patches.Rectangle((b.x_min, b.y_min), b.x_max - b.x_min, b.y_max - b.y_min, fill=False, lw=1.5))
    for region in world.regions:
        colour = REGION_COLOURS.get(region.kinds[0].value, "#eeeeee")
        ax.add_patch(_polygon(footprint(region.shape, region.pose), fc=colour, ec="none", alpha=0.8, zorder=0))
    for body in world.fixed:
        ax.add_patch(_polygon(footprint(body.shape, body.pose), fc="#999999", ec="#555555", zorder=2))
    ax.set_aspect("equal")
    ax.set_xlim(b.x_min - 0.1, b.x_max + 0.1)
    ax.set_ylim(b.y_min - 0.1, b.y_max + 0.1)
    ax.set_xlabel("x (m)", fontsize=_FONT)
    ax.set_ylabel("y (m)", fontsize=_FONT)
    ax.tick_params(labelsize=_FONT - 1)


@dataclass
class _Thing:
    """Something on the floor to label: its name and its extent [m]."""

    name: str
    points: tuple[tuple[float, float], ...]
    colour: str
    inside: bool  # the label may sit on the thing itself when it fits


def _extent(points: Sequence[tuple[float, float]]) -> tuple[float, float, float, float]:
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    return min(xs), min(ys), max(xs), max(ys)


def _overlap(a: Any, b: Any) -> float:
    """Area [px²] two display bounding boxes share."""
    w = min(a.x1, b.x1) - max(a.x0, b.x0)
    h = min(a.y1, b.y1) - max(a.y0, b.y0)
    return w * h if w > 0 and h > 0 else 0.0


def _place_labels(ax: Axes, things: Sequence[_Thing], obstacles: Sequence[tuple[Any, float]]) -> None:
    """Put each thing's name where it overlaps the least: on it if it fits, else beside it with a leader line.

    ``obstacles`` are (display bbox, weight) of marks a label should not hide;
    every placed label becomes one for the next. The placement is greedy and
    deterministic: the same world gives the same picture.
    """
    from matplotlib.transforms import Bbox

    renderer = ax.figure.canvas.get_renderer()  # type: ignore[attr-defined]
    axes_box = ax.get_window_extent(renderer)
    placed: list[tuple[Any, float]] = list(obstacles)
    to_display = ax.transData.transform
    for thing in things:
        x0, y0, x1, y1 = _extent(thing.points)
        cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
        own = Bbox(to_display([(x0, y0), (x1, y1)]))
        candidates: list[tuple[float, float, str, str, bool]] = []
        if thing.inside:
            candidates.append((cx, cy, "center", "center", False))
        for gap, leader in ((0.08, False), (0.55, True), (1.1, True)):
            candidates += [
                (cx, y1 + gap, "center", "bottom", leader),
                (cx, y0 - gap, "center", "top", leader),
                (x1 + gap, cy, "left", "center", leader),
                (x0 - gap, cy, "right", "center", leader),
                (x1 + gap, y1 + gap, "left", "bottom", leader),
                (x0 - gap, y1 + gap, "right", "bottom", leader),
                (x1 + gap, y0 - gap, "left", "top", leader),
                (x0 - gap, y0 - gap, "right", "top", leader),
            ]
        best: tuple[float, int, Any, Any, tuple[float, float, str, str, bool]] | None = None
        for order, candidate in enumerate(candidates):
            x, y, ha, va, leader = candidate
            text = ax.text(x, y, thing.name, ha=ha, va=va, fontsize=_FONT - 0.5, color="#333333", zorder=7)
            box = text.get_window_extent(renderer).expanded(1.08, 1.2)
            text.remove()
            if thing.inside and not leader and not (own.contains(box.x0, box.y0) and own.contains(box.x1, box.y1)):
                continue  # on the thing only when it fits inside
            cost = sum(weight * _overlap(box, other) for other, weight in placed if other is not own)
            outside = box.width * box.height - _overlap(box, axes_box)
            cost += 10 * outside + (0.5 * box.width * box.height if leader else 0.0)
            if best is None or cost < best[0] - 1e-9:
                best = (cost, order, box, own, candidate)
            if cost == 0:
                break
        if best is None:
            continue
        _, _, box, _, (x, y, ha, va, leader) = best
        ax.text(
            x,
            y,
            thing.name,
            ha=ha,
            va=va,
            fontsize=_FONT - 0.5,
            color="#333333",
            zorder=7,
            bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": thing.colour, "lw": 0.5, "alpha": 0.85},
        )
        if leader:
            tx = min(max(x, x0), x1)
            ty = min(max(y, y0), y1)
            ax.plot([x, tx], [y, ty], color="#777777", lw=0.5, zorder=6)
        placed.append((box, 1.0))


def label_world(
    ax: Axes, world: World, boxes: Sequence[tuple[str, tuple[tuple[float, float], ...]]], *, name_boxes: bool = True
) -> None:
    """Label the regions and (with ``name_boxes``) the boxes at ``boxes``' outlines by name.

    Labels avoid the walls, the boxes, the robot's start and each other; call
    it once the figure's layout is final.
    """
    from matplotlib.transforms import Bbox

    to_display = ax.transData.transform

    def bbox(points: Sequence[tuple[float, float]]) -> Any:
        x0, y0, x1, y1 = _extent(points)
        return Bbox(to_display([(x0, y0), (x1, y1)]))

    obstacles: list[tuple[Any, float]] = [(bbox(footprint(f.shape, f.pose)), 1.0) for f in world.fixed]
    obstacles += [(bbox(points), 1.0) for _, points in boxes]
    obstacles += [(bbox(footprint(body.shape, body.pose)), 0.6) for body in world.movable]
    robot = world.robot
    obstacles.append((bbox(footprint(robot.shape, robot.pose)), 1.0))
    regions = [
        _Thing(r.name, footprint(r.shape, r.pose), "#999999", inside=True)
        for r in sorted(world.regions, key=lambda r: _area(footprint(r.shape, r.pose)))
    ]
    # A label over another region is allowed but not preferred.
    obstacles += [(bbox(t.points), 0.15) for t in regions]
    things = [_Thing(name, points, "tab:red", inside=False) for name, points in boxes] if name_boxes else []
    things += regions
    _place_labels(ax, things, obstacles)


def _area(points: Sequence[tuple[float, float]]) -> float:
    x0, y0, x1, y1 = _extent(points)
    return (x1 - x0) * (y1 - y0)


def _end_state(world: World, evaluation: PlanEvaluation) -> tuple[float, ...]:
    return evaluation.outcomes[-1].end_state if evaluation.outcomes else world.initial_state()


def _box_outline(world: World, index: int, state: Sequence[float]) -> tuple[tuple[float, float], ...]:
    body = world.movable[index]
    o = world.object_offset(index)
    pose = body.pose.model_copy(update={"x": state[o], "y": state[o + 1], "yaw": state[o + 2]})
    return footprint(body.shape, pose)


def _draw_plan(ax: Axes, world: World, evaluation: PlanEvaluation, *, score: str, best: bool) -> None:
    from matplotlib import patches

    draw_world_background(ax, world)
    moved: set[int] = set()
    for position, outcome in enumerate(evaluation.outcomes):
        states = outcome.trajectory.states
        if outcome.status is not ActionStatus.SOLVED or len(states) < 2:
            continue
        colour = ROBOT_COLOURS[position % len(ROBOT_COLOURS)]
        ax.plot(
            [s[0] for s in states],
            [s[1] for s in states],
            color=colour,
            lw=1.2,
            zorder=4,
            label=f"{position + 1} {outcome.action}",
        )
        if outcome.object_index is not None:
            o = world.object_offset(outcome.object_index)
            ax.plot([s[o] for s in states], [s[o + 1] for s in states], color="tab:red", lw=1.0, ls="--", zorder=4)
            moved.add(outcome.object_index)
    end = _end_state(world, evaluation)
    boxes: list[tuple[str, tuple[tuple[float, float], ...]]] = []
    for i, body in enumerate(world.movable):
        ax.add_patch(_polygon(footprint(body.shape, body.pose), fill=False, ec="tab:red", ls=":", lw=0.9, zorder=3))
        outline = _box_outline(world, i, end) if len(end) >= world.state_size else footprint(body.shape, body.pose)
        face = "#e08080" if i in moved else "#f0c8c8"
        ax.add_patch(_polygon(outline, fc=face, ec="tab:red", lw=0.8, zorder=3))
        boxes.append((body.name, outline))
    robot = world.robot
    radius = robot.shape.radius
    ax.add_patch(patches.Circle((robot.pose.x, robot.pose.y), radius, fc="none", ec="darkgreen", lw=1.0, zorder=5))
    if len(end) >= 2:
        ax.add_patch(patches.Circle((end[0], end[1]), radius, fc="tab:green", ec="darkgreen", zorder=5))
    if evaluation.feasible:
        verdict = score or "feasible"
        if best:
            verdict += " (chosen)"
    else:
        failed = next((o for o in evaluation.outcomes if o.status is not ActionStatus.SOLVED), None)
        verdict = f"infeasible: {failed.action} {failed.status.value}" if failed else "infeasible"
    ax.set_title(f"plan {evaluation.plan_id}: {verdict}", fontsize=_FONT + 1, fontweight="bold" if best else "normal")
    if any(not str(line.get_label()).startswith("_") for line in ax.get_lines()):
        ax.legend(
            fontsize=_FONT - 0.5,
            loc="upper left",
            bbox_to_anchor=(0.0, -_AXIS_BELOW / _world_size(world)[1]),
            borderaxespad=0.0,
            frameon=False,
            title="actions",
            title_fontsize=_FONT - 0.5,
            alignment="left",
        )
    elif evaluation.outcomes and not any(len(o.trajectory.states) > 1 for o in evaluation.outcomes):
        ax.text(
            0.0,
            -_AXIS_BELOW / _world_size(world)[1],
            "(no trajectories: the report was written without --keep-trajectories)",
            transform=ax.transAxes,
            fontsize=_FONT - 1,
            va="top",
            color="#555555",
        )
    ax._physplan_boxes = boxes  # type: ignore[attr-defined]  # labelled once the layout is final


def _key_handles() -> list[Any]:
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles: list[Any] = [
        Patch(fc=colour, ec="none", label=f"{kind} region") for kind, colour in REGION_COLOURS.items()
    ]
    handles += [
        Patch(fc="#999999", ec="#555555", label="wall"),
        Patch(fill=False, ec="tab:red", ls=":", label="box at start"),
        Patch(fc="#e08080", ec="tab:red", label="box at end (pushed)"),
        Line2D([], [], color="tab:red", ls="--", label="pushed box's path"),
        Line2D([], [], marker="o", ls="none", mfc="none", mec="darkgreen", label="robot start"),
        Line2D([], [], marker="o", ls="none", mfc="tab:green", mec="darkgreen", label="robot end"),
    ]
    return handles


_MARGIN_LEFT = 0.75  # inches: the y ticks and label
_MARGIN_RIGHT = 0.25
_TITLE = 0.5  # the figure's title
_KEY = 0.5  # the key of marks, two rows
_PANEL_TITLE = 0.35
_AXIS_BELOW = 0.5  # the x ticks and label
_CAPTION = 0.55


def _world_size(world: World) -> tuple[float, float]:
    """Width and height [in] of a world panel's axes (the data limits at equal aspect)."""
    b = world.bounds
    aspect = (b.y_max - b.y_min + 0.2) / (b.x_max - b.x_min + 0.2)
    return _PANEL_WIDTH, _PANEL_WIDTH * aspect


def panel_axes(fig: Figure, world: World, count: int, cols: int, legend: float, *, caption: bool) -> list[Axes]:
    """Axes for ``count`` world panels in rows of ``cols``, placed in inches so nothing overlaps.

    Each panel has its title above, its x axis and a legend of ``legend``
    inches below; the figure has its title and key on top and the caption at the bottom.
    """
    width, height = _world_size(world)
    rows = math.ceil(count / cols)
    cell_w = _MARGIN_LEFT + width + _MARGIN_RIGHT
    cell_h = _PANEL_TITLE + height + _AXIS_BELOW + legend
    fig_w = cols * cell_w
    fig_h = _TITLE + _KEY + rows * cell_h + (_CAPTION if caption else 0.15)
    fig.set_size_inches(fig_w, fig_h)
    axes = []
    for i in range(count):
        row, col = divmod(i, cols)
        left = col * cell_w + _MARGIN_LEFT
        top = _TITLE + _KEY + row * cell_h + _PANEL_TITLE
        axes.append(fig.add_axes((left / fig_w, 1 - (top + height) / fig_h, width / fig_w, height / fig_h)))
    return axes


def draw_report(world: World, report: Report) -> Figure:
    """A figure of ``world`` once per plan of ``report``, with the robot's and pushed boxes' paths.

    The robot's path is drawn per action in its own colour (legend under the
    panel), pushed boxes' paths dashed red; boxes are dotted where they
    started and filled where the plan left them; regions and boxes carry
    their names; a key and :data:`CAPTION` explain the marks.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    count = max(1, len(report.evaluations))
    cols = min(count, 3)
    longest = max((len(ev.outcomes) for ev in report.evaluations), default=0)
    fig = Figure()
    FigureCanvasAgg(fig)
    axes = panel_axes(fig, world, count, cols, 0.3 + 0.16 * longest, caption=True)
    symbol = report.cost.score.symbol if report.cost.score is not None else ""
    for ax, evaluation in zip(axes, report.evaluations, strict=False):
        score = f"{symbol} = {evaluation.score:.5f}" if symbol and evaluation.score is not None else ""
        _draw_plan(ax, world, evaluation, score=score, best=evaluation.plan_id == report.ranking.best)
    if not report.evaluations:
        draw_world_background(axes[0], world)
        axes[0].set_title(report.message or "no plan", fontsize=_FONT + 1)
    settings = ", ".join([f"seed {report.seed}", *(f"{sym} = {value}" for sym, value in report.cost.parameters)])
    _finish(fig, axes, world, f"{report.scenario}: {settings}", caption=True)
    return fig


def draw_world(world: World, title: str = "") -> Figure:
    """A figure of ``world`` alone: floor, regions, walls, boxes and the robot at their start, labelled."""
    from matplotlib import patches
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure()
    FigureCanvasAgg(fig)
    (ax,) = panel_axes(fig, world, 1, 1, 0.0, caption=False)
    draw_world_background(ax, world)
    boxes = []
    for body in world.movable:
        outline = footprint(body.shape, body.pose)
        ax.add_patch(_polygon(outline, fc="#f0c8c8", ec="tab:red", lw=0.8, zorder=3))
        boxes.append((body.name, outline))
    robot = world.robot
    ax.add_patch(patches.Circle((robot.pose.x, robot.pose.y), robot.shape.radius, fc="tab:green", ec="darkgreen"))
    ax._physplan_boxes = boxes  # type: ignore[attr-defined]
    _finish(fig, [ax], world, title, caption=False)
    return fig


def _finish(fig: Figure, axes: Sequence[Axes], world: World, title: str, *, caption: bool) -> None:
    """Title, key and caption; then label each panel's regions and boxes (where they fit needs the layout)."""
    _, fig_h = fig.get_size_inches()
    if title:
        fig.suptitle(title, fontsize=_FONT + 2.5, y=1 - 0.12 / fig_h, va="top")
    add_key(fig)
    if caption:
        fig.text(0.5, 0.08 / fig_h, CAPTION, ha="center", va="bottom", fontsize=_FONT - 1, color="#333333")
    for ax in axes:
        label_world(ax, world, getattr(ax, "_physplan_boxes", []))


def add_key(fig: Figure) -> None:
    """The key of marks (region kinds, walls, boxes, paths, robot) under the figure's title."""
    _, fig_h = fig.get_size_inches()
    fig.legend(
        handles=_key_handles(),
        loc="upper center",
        ncol=6,
        fontsize=_FONT - 1,
        frameon=False,
        bbox_to_anchor=(0.5, 1 - _TITLE / fig_h),
        handlelength=1.6,
        columnspacing=1.2,
    )


def plain_text(fig: Figure) -> None:
    """Every text of ``fig`` shown as written, before it is drawn: the one place drawings get their text right.

    Names come from the user (a scenario's file name, its objects, its
    actions): matplotlib would read ``$...$`` in one as mathtext (and fail on
    bad TeX), and cannot draw an undecodable byte of a file name (a lone
    surrogate). Math parsing is off, and control characters and undecodable
    bytes are shown as escapes (:func:`physplan.printable.printable`).
    """
    from matplotlib.text import Text

    for text in fig.findobj(Text):
        text.set_parse_math(False)
        shown = text.get_text()
        safe = printable(shown, newlines=True)
        if safe != shown:
            text.set_text(safe)


def figure_svg(fig: Figure) -> str:
    """The figure as SVG text (no XML prolog, no date), to embed in an HTML page."""
    plain_text(fig)
    buffer = io.StringIO()
    fig.savefig(buffer, format="svg", metadata={"Date": None})
    text = buffer.getvalue()
    return text[text.index("<svg") :]


def figure_png(fig: Figure, *, dpi: int = 110) -> bytes:
    """The figure as PNG bytes."""
    plain_text(fig)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi, metadata={"Software": "physplan"})
    return buffer.getvalue()


def plot_report(world: World, report: Report, path: str | Path) -> Path:
    """Draw :func:`draw_report` into ``path``; the format follows the suffix (``.png`` or ``.svg``).

    :returns: the file written.
    :raises PhysplanError: for an unsupported suffix.
    """
    path = check_plot_path(path)
    fig = draw_report(world, report)
    # A fixed date keeps SVG output reproducible for the same report.
    metadata = {"Date": None} if path.suffix.lower() == ".svg" else {"Software": "physplan"}
    plain_text(fig)
    with output_file(path) as temporary:
        fig.savefig(temporary, dpi=150, metadata=metadata, format=path.suffix.lower().lstrip("."))
    return path
