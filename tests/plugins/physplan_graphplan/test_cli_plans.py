"""``physplan plans`` and ``physplan graph``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

FIXTURES = Path(__file__).parents[2] / "fixtures" / "pddl"
TWO_ROOMS = (str(FIXTURES / "two-rooms" / "domain.pddl"), str(FIXTURES / "two-rooms" / "problem.pddl"))
PLAN_A = [
    "(move robot m_a p1)",
    "(push robot box_a m_a m_b1 p2 p1)",
    "(move robot m_b1 p2)",
    "(push robot box_b m_b1 corridor1 p4 p2)",
    "(move robot goal p4)",
]
PLAN_B = ["(move robot m_c p3)", "(push robot box_c m_c corridor2 p5 p3)", "(move robot goal p5)"]


def plans_json(physplan_cli, *args: str, status: int = 0) -> dict:  # type: ignore[no-untyped-def]
    result = physplan_cli("plans", *args, "--json")
    assert result.exit_code == status, result.stderr  # 1: no plan (the JSON is written all the same)
    return json.loads(result.stdout)  # type: ignore[no-any-return]


def test_two_file_form_json(physplan_cli) -> None:  # type: ignore[no-untyped-def]
    data = plans_json(physplan_cli, *TWO_ROOMS)
    assert data["horizon"] == 5
    assert data["status"] == "solved"
    assert [p["actions"] for p in data["plans"]] == [PLAN_B, PLAN_A]
    assert [p["goal"] for p in data["plans"]] == [1, 0]
    assert data["plans"][0]["steps"] == [[a] for a in PLAN_B]
    data = plans_json(physplan_cli, *TWO_ROOMS, "--horizon", "3")
    assert [p["actions"] for p in data["plans"]] == [PLAN_B]


def test_json_one_plan_per_line(physplan_cli) -> None:  # type: ignore[no-untyped-def]
    """Each plan is one line of the indented document, in order, and the document is one JSON value."""
    result = physplan_cli("plans", *TWO_ROOMS, "--json")
    lines = result.stdout.splitlines()
    assert lines[:4] == ["{", '  "horizon": 5,', '  "status": "solved",', '  "plans": [']
    assert lines[-2:] == ["  ]", "}"]
    plans = [json.loads(line.strip().rstrip(",")) for line in lines[4:-2]]
    assert [p["actions"] for p in plans] == [PLAN_B, PLAN_A]
    assert json.loads(result.stdout)["plans"] == plans


def test_bundled_two_rooms(physplan_cli) -> None:  # type: ignore[no-untyped-def]
    data = plans_json(physplan_cli, "two-rooms")
    assert data["horizon"] == 5
    assert [p["actions"] for p in data["plans"]] == [PLAN_B, PLAN_A]
    data = plans_json(physplan_cli, "two-rooms", "--horizon", "3")
    assert [p["actions"] for p in data["plans"]] == [PLAN_B]


def test_flags(physplan_cli) -> None:  # type: ignore[no-untyped-def]
    problem = TWO_ROOMS[1]
    assert len(plans_json(physplan_cli, problem, "--max-plans", "1")["plans"]) == 1
    data = plans_json(physplan_cli, problem, "--extra-levels", "1")
    assert data["horizon"] == 6
    data = plans_json(physplan_cli, problem, "--shortest")
    assert data["horizon"] == 3
    assert [p["actions"] for p in data["plans"]] == [PLAN_B]
    data = plans_json(physplan_cli, problem, "--horizon", "2", status=1)
    assert data == {"horizon": 2, "status": "unsolvable", "plans": []}
    data = plans_json(physplan_cli, str(FIXTURES / "pigeons" / "problem.pddl"), status=1)
    assert data["status"] == "unsolvable"


def test_readable_listing(physplan_cli) -> None:  # type: ignore[no-untyped-def]
    result = physplan_cli("plans", *TWO_ROOMS)
    assert result.exit_code == 0
    assert "solved, horizon 5, 2 plans" in result.stdout
    assert "plan 1: 3 actions, 3 steps, goal alternative 2" in result.stdout  # numbered from 1, as plans are
    assert "(push robot box_b m_b1 corridor1 p4 p2)" in result.stdout


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("nope.pddl",), "nope.pddl: no such file"),
        (("--planner", "nope"), "unknown planner 'nope'"),
        (("a.pddl", "b.pddl", "c.pddl"), "give SCENARIO or DOMAIN.pddl PROBLEM.pddl"),
    ],
)
def test_bad_input_is_one_line(physplan_cli, args: tuple[str, ...], message: str) -> None:  # type: ignore[no-untyped-def]
    argv = list(args)
    if argv[0] == "--planner":
        argv = [TWO_ROOMS[1], *argv]
    result = physplan_cli("plans", *argv)
    assert result.exit_code == 2
    assert message in result.stderr
    assert "Traceback" not in result.stderr


def test_parse_error_is_one_line_with_file_and_line(physplan_cli, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    domain = tmp_path / "domain.pddl"
    domain.write_text(Path(TWO_ROOMS[0]).read_text().replace("(in ?o ?c) (at", "(inn ?o ?c) (at"))
    problem = tmp_path / "problem.pddl"
    problem.write_text(Path(TWO_ROOMS[1]).read_text())
    result = physplan_cli("plans", str(domain), str(problem))
    assert result.exit_code == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1
    assert lines[0].startswith(f"physplan: error: {domain}: line ")
    assert "unknown predicate inn" in lines[0]


def test_graph_dot(physplan_cli, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    target = tmp_path / "graph.dot"
    result = physplan_cli("graph", TWO_ROOMS[1], "--dot", str(target))
    assert result.exit_code == 0, result.stderr
    text = target.read_text()
    assert text.startswith("digraph planning_graph {")
    assert text.rstrip().endswith("}")
    assert text.count("subgraph cluster_f") == 6  # fact levels 0..5
    assert (
        '[shape=box, label="(push robot box_b m_b1 corridor1 p4 p2)\\n4,11 → 12", style=bold, color="#1f5fbf"' in text
    )
    assert "noop" in text
    assert "style=dashed, color=red" not in text
    result = physplan_cli("graph", TWO_ROOMS[1], "--dot", str(target), "--no-noops", "--mutexes", "--horizon", "3")
    assert result.exit_code == 0, result.stderr
    text = target.read_text()
    assert "noop" not in text
    assert "style=dashed, color=red" in text
    assert text.count("subgraph cluster_f") == 4
    assert text.count("{") == text.count("}")


def test_graph_to_stdout_and_refuses_to_overwrite_input(physplan_cli, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    result = physplan_cli("graph", TWO_ROOMS[1], "--dot", "-")
    assert result.exit_code == 0
    assert result.stdout.startswith("digraph")
    copy = tmp_path / "problem.pddl"
    copy.write_text(Path(TWO_ROOMS[1]).read_text())
    (tmp_path / "domain.pddl").write_text(Path(TWO_ROOMS[0]).read_text())
    before = copy.read_text()
    result = physplan_cli("graph", str(copy), "--dot", str(copy))
    assert result.exit_code == 2
    assert copy.read_text() == before
