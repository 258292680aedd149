"""``physplan run`` end to end with the bundled components, and its errors.

Physics runs are budget-bounded and few: one full two-rooms run per engine,
the too-heavy scenario (whose heavy push is decided without planning) with 1
and 2 workers. The error cases stop before any physics.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import physplan
import pytest
from physplan.report.plot import plot_report

PLAN_A = (
    "(move robot m_a p1) (push robot box_a m_a m_b1 p2 p1) (move robot m_b1 p2) "
    "(push robot box_b m_b1 corridor1 p4 p2) (move robot goal p4)"
)
PLAN_B = "(move robot m_c p3) (push robot box_c m_c corridor2 p5 p3) (move robot goal p5)"


def _one_error_line(result: Any) -> str:
    assert result.exit_code == 2, (result.stdout, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("physplan: error: ")
    assert "Traceback" not in result.stderr
    return lines[0]


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (("--physics", "ode"), "unknown propagator 'ode'; installed:"),
        (("--motion", "prm"), "unknown motion 'prm'; installed:"),
        (("--cost", "cheap"), "unknown cost 'cheap'; installed: "),
        (("--planner", "ff"), "unknown planner 'ff'; installed:"),
        (("--mu", "1.5"), "Invalid value for '--mu': 1.5 is not in the range 0.0<=x<=1.0"),
        (("--mu", "-0.1"), "Invalid value for '--mu': -0.1 is not in the range 0.0<=x<=1.0"),
        (("--seed", "0"), "Invalid value for '--seed': 0 is not in the range x>=1"),
        (("--workers", "0"), "Invalid value for '--workers': 0 is not in the range x>=1"),
        (("--horizon", "-1"), "Invalid value for '--horizon': -1 is not in the range x>=0"),
        (("--extra-levels", "-1"), "Invalid value for '--extra-levels': -1 is not in the range x>=0"),
        (("--max-plans", "0"), "Invalid value for '--max-plans': 0 is not in the range x>=1"),
        (("--budget", "0"), "Invalid value for '--budget': 0 is not in the range x>=1"),
        (("--json", ""), "the JSON report file name is empty"),
        (("--json", "missing/x.json"), "missing/x.json: the folder missing does not exist"),
        (("--json", "."), ".: is a directory; give a file name for the JSON report"),
        (("--plot", "missing/x.png"), "missing/x.png: the folder missing does not exist"),
        (("-o", "physics"), "expected KIND.NAME=VALUE"),
        (("-o", "engine.x=1"), "unknown component kind 'engine'"),
        (("-o", "motion.cells=2"), "motion 'track' (plugin 'tracking'): no option 'cells'; its options: nominal_speed"),
        (
            ("--motion", "kpiece1", "-o", "motion.cell_size=-1"),
            "motion 'kpiece1' (plugin 'ompl'): option cell_size: Input should be greater",
        ),
        (("-o", "motion.control_period=-1"), "motion 'track' (plugin 'tracking'): option control_period"),
        (("--physics", ""), "unknown propagator ''"),
        (("--plot", "runs.gif"), "runs.gif: cannot draw a .gif file; use .png or .svg"),
    ],
)
def test_bad_options_are_one_line_exit_2(
    physplan_cli: Any, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, args: tuple[str, ...], expected: str
) -> None:
    monkeypatch.chdir(tmp_path)  # relative output paths land here, and nothing may
    result = physplan_cli("run", "two-rooms", *args, "--quiet")
    assert expected in _one_error_line(result)
    assert list(tmp_path.iterdir()) == []


def test_unknown_scenario(physplan_cli: Any) -> None:
    line = _one_error_line(physplan_cli("run", "four-rooms", "--quiet"))
    assert "four-rooms" in line
    assert "installed: " in line


def test_scenario_without_a_plan_exits_1(physplan_cli: Any) -> None:
    # No goal alternative is reachable in one level.
    result = physplan_cli("run", "two-rooms", "--horizon", "1", "--quiet")
    assert result.exit_code == 1
    assert result.stderr == ""
    assert "no feasible plan (μ = 0.5, seed 1): no task plan reaches the goal within 1 level" in result.stdout


@pytest.fixture(scope="module")
def two_rooms_pymunk(tmp_path_factory: pytest.TempPathFactory) -> tuple[Any, dict[str, Any], Path]:
    """One full CLI run of two-rooms on pymunk with 2 workers, JSON and a PNG plot."""
    from click.testing import CliRunner
    from physplan.cli import cli

    out = tmp_path_factory.mktemp("two-rooms")
    report_file, plot_file = out / "report.json", out / "runs.png"
    result = CliRunner().invoke(
        cli,
        [
            "run",
            "two-rooms",
            "--physics",
            "pymunk",
            "--seed",
            "1",
            "--workers",
            "2",
            "--json",
            str(report_file),
            "--plot",
            str(plot_file),
        ],
    )
    assert result.exit_code == 0, result.stderr
    return result, json.loads(report_file.read_text()), plot_file


@pytest.fixture(scope="module")
def two_rooms_pybullet() -> physplan.Report:
    """One full two-rooms run on pybullet through the Python API."""
    return physplan.run("two-rooms", physics="pybullet", seed=1)


def _check_two_rooms(plans: dict[int, dict[str, Any]], best: int | None) -> None:
    assert " ".join(a["action"] for a in plans[2]["actions"]) == PLAN_A
    assert " ".join(a["action"] for a in plans[1]["actions"]) == PLAN_B
    feasible = {pid: p for pid, p in plans.items() if p["feasible"]}
    assert feasible, "no plan of two-rooms solved"
    assert best == min(feasible, key=lambda pid: feasible[pid]["score"])
    for pid, plan in feasible.items():
        assert 0.0 <= plan["score"] <= 1.0
        for action in plan["actions"]:
            assert action["status"] == "solved"
            assert all(value >= 0.0 for value in action["costs"].values())
            if pid == best:  # the file keeps the chosen plan's per-step details (--details keeps all)
                assert all(app["duration"] > 0 for app in action["applications"])
            else:
                assert action["applications"] is None
                assert action["end_state"] is None


@pytest.mark.slow
def test_two_rooms_pymunk_run(two_rooms_pymunk: Any) -> None:
    result, data, plot_file = two_rooms_pymunk
    out = result.stdout
    # The Table I layout: per-action move and push costs, totals, α, the verdict and why the other lost.
    for text in ("move (N·m·s)", "push (J/s)", "total", "task-feasibility α", f"chosen: plan {data['best']}"):
        assert text in out, out
    other = 3 - data["best"]
    assert f"plan {other}: " in out
    _check_two_rooms({p["id"]: p for p in data["plans"]}, data["best"])
    assert data["components"]["physics"]["name"] == "pymunk"
    assert plot_file.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.slow
def test_two_rooms_pybullet_run(two_rooms_pybullet: physplan.Report) -> None:
    data = json.loads(two_rooms_pybullet.to_json())
    _check_two_rooms({p["id"]: p for p in data["plans"]}, data["best"])
    assert data["components"]["physics"]["name"] == "pybullet"


@pytest.mark.slow
def test_two_rooms_pymunk_chooses_plan_a(two_rooms_pymunk: Any) -> None:
    """The paper's result: plan A (two pushes) beats plan B at mu = 0.5 (seeds 1-5: benchmarks/two_rooms_seeds.py)."""
    data = two_rooms_pymunk[1]
    assert data["best"] == 2
    assert "chosen: plan 2" in two_rooms_pymunk[0].stdout


@pytest.mark.slow
def test_two_rooms_pybullet_chooses_plan_a(two_rooms_pybullet: physplan.Report) -> None:
    assert two_rooms_pybullet.ranking.best == 2
    assert two_rooms_pybullet.best is not None
    assert str(two_rooms_pybullet.best.plan) == PLAN_A


@pytest.fixture(scope="module")
def too_heavy() -> tuple[physplan.Scenario, physplan.Report, physplan.Report]:
    scenario = physplan.load_scenario("too-heavy")
    one = physplan.run(scenario, physics="pymunk", seed=2, workers=1)
    two = physplan.run(scenario, physics="pymunk", seed=2, workers=2)
    return scenario, one, two


def _without_timings(report: physplan.Report) -> str:
    data = json.loads(report.to_json())
    assert set(data["timings"]) == {
        "setup",
        "knowledge",
        "task planning",
        "motion planning",
        "physics",
        "costs",
        "total",
    }
    return json.dumps(report.reproducible_dict(), indent=2, sort_keys=True)


def test_too_heavy_plan_is_infeasible_and_another_is_chosen(too_heavy: Any) -> None:
    _, report, _ = too_heavy
    by_text = {str(ev.plan): ev for ev in report.evaluations}
    heavy = by_text[PLAN_B]
    assert not heavy.feasible
    assert [o.status.value for o in heavy.outcomes] == ["solved", "too-heavy", "skipped"]
    assert heavy.score is None
    assert report.ranking.best == by_text[PLAN_A].plan_id
    why = dict(report.ranking.reasons)[heavy.plan_id]
    assert "too-heavy" in why
    assert "box_c" in why


def test_workers_give_byte_identical_reports(too_heavy: Any) -> None:
    _, one, two = too_heavy
    assert _without_timings(one) == _without_timings(two)


def test_plot_svg(too_heavy: Any, tmp_path: Path) -> None:
    scenario, report, _ = too_heavy
    path = plot_report(scenario.world, report, tmp_path / "runs.svg")
    text = path.read_text()
    assert text.lstrip().startswith("<?xml")
    assert "<svg" in text
