"""Hanoi 3 solved in physics: every move played out on pybullet, the end state checked by geometry.

One run with a fixed seed and the default budget (collision checks per path query), never a time limit.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from physplan.models import Report
from physplan_tamp import BenchmarkFiles, load_tamp_problem, report_goal
from physplan_tamp.task import find_domain

pytest.importorskip("pybullet")
pytest.importorskip("trimesh")

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory, bundled: dict[str, BenchmarkFiles]) -> tuple[Any, Path]:
    from click.testing import CliRunner
    from physplan.cli import cli

    files = bundled["hanoi3"]
    domain = files.domain or str(find_domain(files.problem))
    out = tmp_path_factory.mktemp("hanoi3")
    report = out / "report.json"
    result = CliRunner().invoke(
        cli,
        ["run", files.xml, "--pddl", domain, "--pddl", files.problem, "--seed", "1", "--json", str(report)],
    )  # the default cache: the discs' convex decompositions take about 50 s once
    return result, report


def test_the_seven_moves_are_each_solved_in_physics(run: tuple[Any, Path]) -> None:
    result, path = run
    assert result.exit_code == 0, result.output
    report = json.loads(path.read_text())
    assert report["best"] == 1
    (plan,) = report["plans"]
    assert [a["status"] for a in plan["actions"]] == ["solved"] * 7
    assert report["components"]["physics"]["name"] == "pybullet"
    # Where the arm stands, and why, is printed.
    assert "arm panda: base at (1.200, -0.025, 0.191) m" in result.output
    assert "found by physplan's reach search" in result.output


def test_the_end_state_meets_the_goal_by_geometry(run: tuple[Any, Path], bundled: dict[str, BenchmarkFiles]) -> None:
    _, path = run
    files = bundled["hanoi3"]
    problem = load_tamp_problem(files.xml, files.problem, files.domain)
    verdict = report_goal(problem, Report.from_json(path))
    assert verdict is not None
    plan_id, check = verdict
    assert plan_id == 1
    assert check.satisfied, check
    reasons = [c.reason for c in check.alternatives[0]]
    assert all("rests centred on" in r for r in reasons), reasons
