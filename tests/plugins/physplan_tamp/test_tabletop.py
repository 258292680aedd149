"""``physplan run tabletop``: the Panda sets the blocker aside and puts the target in the tray, in physics."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from physplan.models import Scene

pytest.importorskip("pybullet")
pytest.importorskip("trimesh")

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("pybullet-cache")


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory, cache: Path) -> tuple[Any, dict[str, Any], Path]:
    from click.testing import CliRunner
    from physplan.cli import cli

    out = tmp_path_factory.mktemp("tabletop")
    report, plot = out / "report.json", out / "plot.png"
    result = CliRunner().invoke(
        cli,
        [
            "run",
            "tabletop",
            "--physics",
            "pybullet",
            "--seed",
            "1",
            "--json",
            str(report),
            "--details",
            "--plot",
            str(plot),
            "-q",
        ],
        env={"PHYSPLAN_CACHE_DIR": str(cache)},
    )
    return result, json.loads(report.read_text()), plot


def _resting_on(scene: Scene, state: list[float], body: str, support: str) -> bool:
    k = scene.object_offset(body)
    region = scene.body(support).placements[0]
    frame = scene.body(support).pose
    x, y, z = state[k] - frame.x, state[k + 1] - frame.y, state[k + 2] - frame.z
    inside = all(lo - 0.01 <= v <= hi + 0.01 for v, lo, hi in zip((x, y, z), region.lower, region.upper, strict=True))
    return inside and max(abs(v) for v in state[k + 7 : k + 13]) < 0.05


def test_both_plans_are_played_out_and_one_is_chosen(run: tuple[Any, dict[str, Any], Path]) -> None:
    result, report, _ = run
    assert result.exit_code == 0, result.output
    assert len(report["plans"]) == 2
    assert report["best"] in (1, 2)
    assert report["components"]["physics"]["name"] == "pybullet"
    assert report["components"]["motion"]["name"] == "rrtconnect"  # the default for a scene
    for plan in report["plans"]:
        assert [a["status"] for a in plan["actions"]] == ["solved"] * 4
        assert set(plan["costs"]) == {"move", "push"}


def test_each_placed_cube_rests_in_its_target_region(run: tuple[Any, dict[str, Any], Path]) -> None:
    _, report, _ = run
    scene = Scene.model_validate(report["world"])
    for plan in report["plans"]:
        actions = plan["actions"]
        aside = actions[1]["action"].split()[-1].rstrip(")")
        assert _resting_on(scene, actions[1]["end_state"], "blocker", aside)
        end = actions[3]["end_state"]
        assert _resting_on(scene, end, "target", "tray")
        assert _resting_on(scene, end, "blocker", aside)


def test_the_plot_shows_the_propagators_pictures(run: tuple[Any, dict[str, Any], Path]) -> None:
    result, _, plot = run
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "the propagator's renders" in result.output


def test_a_target_beyond_the_payload_ends_with_exit_1_naming_it(cache: Path) -> None:
    from click.testing import CliRunner
    from physplan.cli import cli

    result = CliRunner().invoke(
        cli,
        ["run", "tabletop", "--set", "target.mass=20", "-q"],
        env={"PHYSPLAN_CACHE_DIR": str(cache)},
    )
    assert result.exit_code == 1, result.output
    assert "too-heavy" in result.output
    assert "payload 20 kg" in result.output
    assert "rated payload of 3 kg" in result.output
