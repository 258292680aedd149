"""``physplan sim``: a constant force on the robot of a scenario, by hand."""

from __future__ import annotations

import json
import math

import pytest

pytest.importorskip("pymunk")


def test_sim_json_reports_the_state(physplan_cli):
    result = physplan_cli("sim", "two-rooms", "--force", "20,0", "--seconds", "1", "--json")
    assert result.exit_code == 0, result.stderr
    data = json.loads(result.stdout)
    assert data["physics"] == "pymunk"
    assert data["force"] == [20.0, 0.0]
    state = data["state"]
    robot = data["bodies"]["robot"]
    assert robot["x"] == state[0]
    assert robot["vx"] > 0
    assert set(data["bodies"]) == {"robot", "box_a", "box_b", "box_c"}
    assert len(state) == 4 + 6 * 3
    assert data["robot_distance"] == pytest.approx(abs(state[0] - 1.5), abs=1e-6)


def test_sim_table_and_both_engines_agree(physplan_cli):
    outputs = {}
    for engine in ("pymunk", "pybullet"):
        result = physplan_cli("sim", "two-rooms", "--physics", engine, "--force=0,-30", "--seconds", "0.5", "--json")
        assert result.exit_code == 0, result.stderr
        outputs[engine] = json.loads(result.stdout)["state"]
    assert all(math.isclose(a, b, abs_tol=0.05) for a, b in zip(outputs["pymunk"], outputs["pybullet"], strict=True))
    table = physplan_cli("sim", "two-rooms", "--force", "10,5", "--seconds", "0.3")
    assert table.exit_code == 0
    assert "box_a" in table.stdout
    assert "x (m)" in table.stdout
    assert "touched a fixed obstacle: no" in table.stdout


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--force", "1,nan", "--seconds", "1"], "control force must be finite"),
        (
            ["--force", "1,1", "--seconds", "-1"],
            "Invalid value for '--seconds': -1.0 is not in the range 0.0<x<=3600.0",
        ),
        (["--force", "1,1", "--seconds", "1e308"], "Invalid value for '--seconds': 1e+308 is not in the range"),
        (["--force", "1,1", "--seconds", "nan"], "--seconds must be a positive number of seconds, got nan"),
        (["--force", "1,1", "--seconds", "1", "--substep", "0"], "Invalid value for '--substep'"),
        (["--force", "1,1", "--seconds", "1", "--physics", ""], "unknown propagator ''"),
        (["--force", "1,1", "--seconds", "1", "--physics", "nope"], "unknown propagator 'nope'"),
    ],
)
def test_sim_bad_input_is_one_line_exit_2(physplan_cli, args, message):
    result = physplan_cli("sim", "two-rooms", *args)
    assert result.exit_code == 2
    assert result.stderr.startswith("physplan: error: ")
    assert message in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_sim_rejects_a_malformed_force(physplan_cli):
    result = physplan_cli("sim", "two-rooms", "--force", "12", "--seconds", "1")
    assert result.exit_code == 2
    assert "FX,FY" in result.stderr


def test_sim_needs_a_physical_world(physplan_cli):
    from pathlib import Path

    problem = Path(__file__).parents[2] / "fixtures" / "pddl" / "two-rooms" / "problem.pddl"
    result = physplan_cli("sim", str(problem), "--force", "1,1", "--seconds", "1")
    assert result.exit_code == 2
    assert "has no physical world" in result.stderr
