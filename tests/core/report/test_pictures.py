"""The pictures of a run: a readable plot (labels that do not collide, axes in metres, a caption) and the animation."""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import Any

import physplan
import pytest
from matplotlib import animation
from physplan.report.animate import animate_report, check_animation_path
from physplan.report.plot import CAPTION, draw_report
from PIL import Image, ImageChops

from .conftest import FRAMES, CliRun


@pytest.fixture(scope="module")
def figure(report: physplan.Report) -> Any:
    assert report.world is not None
    fig = draw_report(report.world, report)
    fig.canvas.draw()
    return fig


def _labels(ax: Any) -> list[Any]:
    """The name labels drawn on a panel (the texts with a box around them)."""
    return [t for t in ax.texts if t.get_bbox_patch() is not None]


def test_regions_and_boxes_are_named_and_labels_do_not_collide(figure: Any, report: physplan.Report) -> None:
    renderer = figure.canvas.get_renderer()
    world = report.world
    assert world is not None
    panels = [ax for ax in figure.axes if ax.get_title().startswith("plan ")]
    assert len(panels) == 2
    names = {r.name for r in world.regions} | {b.name for b in world.movable}
    for ax in panels:
        labels = _labels(ax)
        assert {t.get_text() for t in labels} == names
        boxes = [t.get_bbox_patch().get_window_extent(renderer) for t in labels]
        for (a, ta), (b, tb) in itertools.combinations(zip(boxes, labels, strict=True), 2):
            assert not a.overlaps(b), f"labels {ta.get_text()!r} and {tb.get_text()!r} overlap"
        axes_box = ax.get_window_extent(renderer)
        for box, text in zip(boxes, labels, strict=True):
            assert axes_box.contains(box.x0, box.y0), text.get_text()
            assert axes_box.contains(box.x1, box.y1), text.get_text()
        walls = [p.get_window_extent(renderer) for p in ax.patches if p.get_facecolor()[:3] == (0.6, 0.6, 0.6)]
        assert len(walls) == len(world.fixed)
        for box, text in zip(boxes, labels, strict=True):
            assert not any(box.overlaps(w) for w in walls), f"label {text.get_text()!r} hides a wall"


def test_axes_are_in_metres_legends_sit_outside_the_world_and_a_caption_explains(figure: Any) -> None:
    renderer = figure.canvas.get_renderer()
    for ax in (ax for ax in figure.axes if ax.get_title().startswith("plan ")):
        assert ax.get_xlabel() == "x (m)"
        assert ax.get_ylabel() == "y (m)"
        legend = ax.get_legend()
        assert legend is not None
        assert legend.get_window_extent(renderer).y1 < ax.get_window_extent(renderer).y0
        assert all(t.get_text()[0].isdigit() for t in legend.get_texts())
    texts = [t.get_text() for t in figure.texts]
    assert CAPTION in texts
    assert "Dashed red: the path of a pushed box" in CAPTION
    assert "Dotted outline: a box where it started" in CAPTION
    key = figure.legends[0]
    assert {"wall", "box at start", "pushed box's path", "robot start"} <= {t.get_text() for t in key.get_texts()}


def test_the_run_animated_every_plan(cli_run: CliRun) -> None:
    with Image.open(cli_run.gif) as gif:
        assert gif.n_frames == FRAMES
        gif.seek(0)
        first = gif.convert("RGB")
        gif.seek(FRAMES - 1)
        last = gif.convert("RGB")
    assert ImageChops.difference(first, last).getbbox() is not None  # the robot moved


def test_animation_needs_trajectories_and_a_writer(report: physplan.Report, tmp_path: Path) -> None:
    lean = physplan.Report.from_dict(report.to_dict())
    with pytest.raises(physplan.PhysplanError, match="has no trajectories to replay"):
        animate_report(lean, tmp_path / "a.gif")
    with pytest.raises(physplan.PhysplanError, match=r"a\.avi: cannot animate into a \.avi file; use \.gif or \.mp4"):
        check_animation_path(tmp_path / "a.avi")
    if animation.writers.is_available("ffmpeg"):
        assert check_animation_path(tmp_path / "a.mp4") == tmp_path / "a.mp4"
    else:
        with pytest.raises(physplan.PhysplanError, match=r"cannot write an \.mp4 here: matplotlib's 'ffmpeg' writer"):
            check_animation_path(tmp_path / "a.mp4")
