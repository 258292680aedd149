"""Replaying a run: every plan's executed trajectories as an animation (``physplan run --animate FILE``).

Each plan is one panel, as in the plot; the robot and the boxes move along
the states the motion planner's solution paths went through, in simulated
time (all panels share one clock, so a longer plan keeps moving after a
shorter one has arrived), the robot leaving a trail in its action's colour.

A ``.gif`` is written with Pillow (which matplotlib brings); an ``.mp4`` needs
matplotlib's ``ffmpeg`` writer, that is the ``ffmpeg`` program on ``PATH``.
"""

from __future__ import annotations

import bisect
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from physplan.errors import PhysplanError
from physplan.files import output_file
from physplan.models import ActionStatus, PlanEvaluation, Report, World, footprint

__all__ = ["ANIMATION_SUFFIXES", "animate_report", "check_animation_path"]

ANIMATION_SUFFIXES = (".gif", ".mp4")
"""File types :func:`animate_report` writes, chosen by the file's suffix."""

_WRITERS = {".gif": "pillow", ".mp4": "ffmpeg"}


def check_animation_path(path: str | Path) -> Path:
    """``path`` as a :class:`~pathlib.Path`, if this installation can write its kind of animation.

    :raises PhysplanError: for another suffix, or an ``.mp4`` without the ``ffmpeg`` program, in one line.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in ANIMATION_SUFFIXES:
        kind = path.suffix or "suffix-less"
        raise PhysplanError(f"{path}: cannot animate into a {kind} file; use {' or '.join(ANIMATION_SUFFIXES)}")
    from matplotlib import animation

    if not animation.writers.is_available(_WRITERS[suffix]):
        raise PhysplanError(
            f"{path}: cannot write an .mp4 here: matplotlib's 'ffmpeg' writer needs the ffmpeg program, "
            "which is not on PATH (install ffmpeg, or write a .gif)"
        )
    return path


@dataclass(frozen=True)
class _Timeline:
    """A plan's world states over simulated time: ``states[i]`` at ``times[i]`` [s]."""

    times: tuple[float, ...]
    states: tuple[tuple[float, ...], ...]
    actions: tuple[int, ...]  # the plan position of the action each segment belongs to

    @property
    def duration(self) -> float:
        return self.times[-1]

    def at(self, t: float) -> tuple[tuple[float, ...], int]:
        """The state at time ``t`` (linear between samples, the last one after the end) and its action."""
        if t >= self.times[-1]:
            return self.states[-1], self.actions[-1]
        i = max(0, bisect.bisect_right(self.times, t) - 1)
        t0, t1 = self.times[i], self.times[i + 1]
        w = 0.0 if t1 <= t0 else (t - t0) / (t1 - t0)
        a, b = self.states[i], self.states[i + 1]
        return tuple(x + w * (y - x) for x, y in zip(a, b, strict=True)), self.actions[i]


def _timeline(world: World, evaluation: PlanEvaluation) -> _Timeline:
    times = [0.0]
    states: list[tuple[float, ...]] = [world.initial_state()]
    actions = [0]
    for position, outcome in enumerate(evaluation.outcomes):
        trajectory = outcome.trajectory
        if outcome.status is not ActionStatus.SOLVED:
            break
        for state, duration in zip(trajectory.states[1:], trajectory.durations, strict=False):
            if len(state) != world.state_size:
                continue
            times.append(times[-1] + duration)
            states.append(tuple(state))
            actions.append(position)
        if not trajectory.states and len(outcome.end_state) == world.state_size:
            times.append(times[-1])
            states.append(outcome.end_state)
            actions.append(position)
    return _Timeline(tuple(times), tuple(states), tuple(actions))


def _box_outline(world: World, index: int, state: Sequence[float]) -> tuple[tuple[float, float], ...]:
    body = world.movable[index]
    o = world.object_offset(index)
    return footprint(body.shape, body.pose.model_copy(update={"x": state[o], "y": state[o + 1], "yaw": state[o + 2]}))


def animate_report(report: Report, path: str | Path, *, frames: int = 90, fps: int = 10, dpi: int = 80) -> Path:
    """Write an animation of every plan of ``report`` replaying its trajectories, into ``path`` (.gif or .mp4).

    :param frames: number of frames, spread evenly over the longest plan's simulated duration.
    :param fps: frames per second of the file.
    :raises PhysplanError: when the report has no world or no trajectories
        (a file written without ``--keep-trajectories``), or for a file type
        this installation cannot write.
    """
    path = check_animation_path(path)
    world = report.world
    if world is None:
        raise PhysplanError(f"{path}: the report of {report.scenario!r} has no world to animate")
    if not isinstance(world, World):
        raise PhysplanError(
            f"{path}: the report of {report.scenario!r} is of a scene in space, which physplan does not animate; "
            "--plot and --html show the propagator's pictures of it after every action"
        )
    if not report.evaluations:
        raise PhysplanError(f"{path}: the report of {report.scenario!r} has no plan to animate ({report.message})")
    if not report.has_trajectories:
        raise PhysplanError(
            f"{path}: the report of {report.scenario!r} has no trajectories to replay "
            "(it was written without --keep-trajectories)"
        )
    from matplotlib import animation, patches
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from physplan.report.plot import ROBOT_COLOURS, add_key, draw_world_background, label_world, panel_axes, plain_text

    count = len(report.evaluations)
    cols = min(count, 3)
    fig = Figure()
    FigureCanvasAgg(fig)
    axes = panel_axes(fig, world, count, cols, 0.35, caption=False)
    timelines = [_timeline(world, ev) for ev in report.evaluations]
    longest = max(t.duration for t in timelines) or 1.0
    movers: list[dict[str, Any]] = []
    for ax, evaluation, timeline in zip(axes, report.evaluations, timelines, strict=True):
        draw_world_background(ax, world)
        chosen = evaluation.plan_id == report.ranking.best
        ax.set_title(
            f"plan {evaluation.plan_id}" + (" (chosen)" if chosen else ""),
            fontsize=9,
            fontweight="bold" if chosen else None,
        )
        start = timeline.states[0]
        outlines = [_box_outline(world, i, start) for i in range(len(world.movable))]
        for outline in outlines:
            ax.add_patch(patches.Polygon(outline, closed=True, fill=False, ec="tab:red", ls=":", lw=0.8, zorder=3))
        boxes = [
            ax.add_patch(patches.Polygon(o, closed=True, fc="#e08080", ec="tab:red", lw=0.8, zorder=3))
            for o in outlines
        ]
        robot = ax.add_patch(
            patches.Circle((start[0], start[1]), world.robot.shape.radius, fc="tab:green", ec="darkgreen", zorder=5)
        )
        trails = [
            ax.plot([], [], color=ROBOT_COLOURS[i % len(ROBOT_COLOURS)], lw=1.1, zorder=4)[0]
            for i in range(len(evaluation.outcomes))
        ]
        names = [
            ax.text(0, 0, body.name, fontsize=6.5, ha="center", va="bottom", color="#8b0000", zorder=6)
            for body in world.movable
        ]
        caption = ax.text(0.0, -0.09, "", transform=ax.transAxes, fontsize=7, va="top")
        ax._physplan_boxes = list(zip((b.name for b in world.movable), outlines, strict=True))  # type: ignore[attr-defined]
        movers.append(
            {"boxes": boxes, "names": names, "robot": robot, "trails": trails, "caption": caption, "timeline": timeline}
        )
    fig.suptitle(f"{report.scenario}: seed {report.seed}, every plan replayed in simulated time", fontsize=10)
    add_key(fig)
    for ax in axes:
        label_world(ax, world, getattr(ax, "_physplan_boxes", []), name_boxes=False)
    total = max(2, frames)
    times = [longest * k / (total - 1) for k in range(total)]

    def advance(t: float) -> None:
        for mover, evaluation in zip(movers, report.evaluations, strict=True):
            _show(world, evaluation, mover, t)
        plain_text(fig)  # the captions name actions: shown as written

    if path.suffix.lower() == ".gif":
        _write_gif(fig, movers, times, advance, path, fps=fps, dpi=dpi)
        return path
    writer = animation.writers[_WRITERS[path.suffix.lower()]](fps=fps)
    with output_file(path) as temporary, writer.saving(fig, str(temporary), dpi):
        for t in times:
            advance(t)
            writer.grab_frame()
    return path


def _write_gif(
    fig: Any, movers: Sequence[dict[str, Any]], times: Sequence[float], advance: Any, path: Path, *, fps: int, dpi: int
) -> None:
    """Frames by blitting (the still world drawn once, only the moving artists per frame), saved with Pillow."""
    from PIL import Image

    fig.set_dpi(dpi)
    moving = [artist for mover in movers for key in ("boxes", "names", "trails") for artist in mover[key]]
    moving += [mover[key] for mover in movers for key in ("robot", "caption")]
    for artist in moving:
        artist.set_animated(True)
    from physplan.report.plot import plain_text

    plain_text(fig)  # the titles and names of the still background, shown as written
    canvas = fig.canvas
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)
    images = []
    for t in times:
        advance(t)
        canvas.restore_region(background)
        for artist in moving:
            artist.axes.draw_artist(artist)
        width, height = canvas.get_width_height()
        frame = Image.frombuffer("RGBA", (width, height), bytes(canvas.buffer_rgba()), "raw", "RGBA", 0, 1)
        images.append(frame.convert("RGB").quantize(colors=128, method=Image.Quantize.MEDIANCUT))
    with output_file(path) as temporary:
        images[0].save(
            temporary,
            format="GIF",
            save_all=True,
            append_images=images[1:],
            duration=round(1000 / fps),
            loop=0,
            optimize=True,
        )


def _show(world: World, evaluation: PlanEvaluation, mover: dict[str, Any], t: float) -> None:
    """Move one panel's robot, boxes and trails to simulated time ``t`` [s]."""
    timeline: _Timeline = mover["timeline"]
    state, action = timeline.at(t)
    mover["robot"].set_center((state[0], state[1]))
    for i, (box, name) in enumerate(zip(mover["boxes"], mover["names"], strict=True)):
        outline = _box_outline(world, i, state)
        box.set_xy(outline)
        name.set_position((sum(x for x, _ in outline) / len(outline), max(y for _, y in outline) + 0.08))
    cut = bisect.bisect_right(timeline.times, t)
    for position, trail in enumerate(mover["trails"]):
        xs = [s[0] for s, a in zip(timeline.states[:cut], timeline.actions[:cut], strict=True) if a == position]
        ys = [s[1] for s, a in zip(timeline.states[:cut], timeline.actions[:cut], strict=True) if a == position]
        trail.set_data(xs, ys)
    done = t >= timeline.duration
    outcome = evaluation.outcomes[action] if evaluation.outcomes else None
    if done:
        failed = next((o for o in evaluation.outcomes if o.status is not ActionStatus.SOLVED), None)
        what = f"stopped: {failed.action} {failed.status.value}" if failed else "done"
    else:
        what = f"{action + 1} {outcome.action}" if outcome is not None else ""
    mover["caption"].set_text(f"t = {min(t, timeline.duration):5.1f} s  {what}")
