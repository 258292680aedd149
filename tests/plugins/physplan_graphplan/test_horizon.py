"""The default horizon never drops a plan silently: it grows while longer plans to the same goals appear."""

from __future__ import annotations

from pathlib import Path

import physplan
import pytest
from physplan.knowledge.families import generate_scenario
from physplan.planning.plans import plan_all


def _mixed(tmp_path: Path) -> physplan.Scenario:
    # Corridors of one and of two boxes in the same wall: plans of different lengths to the same goals.
    path = tmp_path / "mixed.ttl"
    path.write_text(generate_scenario("corridors", 1, rooms=3, corridors=3, boxes=2, mixed=True))
    return physplan.load_scenario(str(path))


def test_the_default_horizon_keeps_the_longer_plans(tmp_path: Path) -> None:
    scenario = _mixed(tmp_path)
    paper = plan_all(scenario, horizon=7)
    grown = plan_all(scenario)
    assert len(paper.plans) == 10
    assert len(grown.plans) == 16
    assert grown.horizon == 9
    assert "the paper's rule gave 7 (10 plans)" in grown.note
    assert "grow to 9 (16 plans)" in grown.note


def test_a_given_horizon_says_what_it_cuts(tmp_path: Path) -> None:
    cut = plan_all(_mixed(tmp_path), horizon=7)
    assert "cuts at least 6 plans" in cut.note
    assert "--horizon 9" in cut.note


def test_max_plans_says_how_many_it_kept(tmp_path: Path) -> None:
    kept = plan_all(_mixed(tmp_path), max_plans=4)
    assert "--max-plans 4 kept the first 4 plans, and there are more" in kept.note
    assert "there are more" not in plan_all(_mixed(tmp_path), max_plans=16).note


def test_two_rooms_keeps_the_papers_horizon() -> None:
    plans = plan_all(physplan.load_scenario("two-rooms"))
    assert plans.horizon == 5
    assert len(plans.plans) == 2
    assert plans.note.startswith("horizon 5 (the paper's rule)")


def test_a_domain_that_deletes_what_it_adds_keeps_the_papers_rule_and_says_so() -> None:
    from physplan.knowledge.pairs import load_domain_problem

    docs = Path(__file__).resolve().parents[3] / "docs" / "examples"
    gripper = load_domain_problem(docs / "gripper-domain.pddl", docs / "gripper-problem.pddl")
    plans = plan_all(gripper)
    assert "longer plans may exist" in plans.note


def test_the_growing_horizon_stops_at_the_work_limit_and_says_so(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("PHYSPLAN_LIMIT_GRAPH_LEVELS", "8")
    plans = plan_all(_mixed(tmp_path))
    assert plans.horizon == 7
    assert len(plans.plans) == 10
    assert "stopped growing at the work limit of 8 planning-graph levels" in plans.note
    assert "PHYSPLAN_LIMIT_GRAPH_LEVELS" in plans.note
