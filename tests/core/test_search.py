"""The two search modes on generated worlds, with the bundled components (graphplan, pymunk, track, paper).

Oracle tests: best-first must choose what exhaustive evaluation chooses, with
the same cost model, on every world and seed tried; every plan it leaves
unplayed must say why; physically identical actions must be played once and
give what replaying them alone gives; nogoods must prune without playing.
Runs are bounded by propagation budgets, never by wall-clock limits.
"""

from __future__ import annotations

import json
from pathlib import Path

import physplan
import pytest
from physplan.knowledge.families import generate_scenario, write_scenario
from physplan.models import ActionStatus, Report
from physplan.physics.playout import execute_plan

FLOOR = (("cost", "normaliser", "floor"),)
"""The paper's α normalised by the plans' floors: the ranking a search can be exact for."""


def _world(tmp_path: Path, *, seed: int = 1, **parameters: object) -> Path:
    defaults: dict[str, object] = {"rooms": 3, "corridors": 3, "boxes": 1, "heavy": 0.0, "blocked": 0.0}
    defaults.update(parameters)
    return write_scenario("corridors", tmp_path / f"world-{seed}.ttl", seed, **defaults)


def _run(path: Path, search: str, **options: object) -> Report:
    fields: dict[str, object] = {"seed": 1, "search": search, "component_options": FLOOR}
    fields.update(options)
    return physplan.run(str(path), **fields)


@pytest.mark.parametrize("seed", [1, 2])
def test_best_first_chooses_what_exhaustive_chooses_with_fewer_propagations(tmp_path: Path, seed: int) -> None:
    world = _world(tmp_path, seed=seed)
    exhaustive, best_first = _run(world, "exhaustive"), _run(world, "best-first")
    assert exhaustive.ranking.best is not None
    assert best_first.ranking.best == exhaustive.ranking.best
    assert best_first.search.proven
    assert exhaustive.search.proven
    assert best_first.search.floor_violations == () == exhaustive.search.floor_violations
    assert best_first.search.propagations < exhaustive.search.propagations
    # The chosen plan's costs and score are the same numbers in both modes.
    chosen = {r.search.mode: r.best for r in (exhaustive, best_first)}
    assert chosen["best-first"] is not None
    assert chosen["exhaustive"] is not None
    assert chosen["best-first"].totals == chosen["exhaustive"].totals
    assert chosen["best-first"].score == chosen["exhaustive"].score


@pytest.mark.slow
@pytest.mark.parametrize("seed", [3, 4, 5])
def test_best_first_agrees_on_more_worlds(tmp_path: Path, seed: int) -> None:
    world = _world(tmp_path, seed=seed, corridors=4, heavy=0.15, blocked=0.0)
    assert _run(world, "best-first").ranking.best == _run(world, "exhaustive").ranking.best


def test_every_pruned_plan_names_its_bound_or_nogood(tmp_path: Path) -> None:
    world = _world(tmp_path, seed=1)
    # box_w1c2 too heavy for the robot: a nogood for every plan through the second corridor of wall 1.
    report = physplan.run(
        str(world), seed=1, search="best-first", component_options=FLOOR, overrides=["box_w1c2.mass=50"]
    )
    pruned = [ev for ev in report.evaluations if ev.pruned is not None]
    assert pruned
    reasons = dict(report.ranking.reasons)
    for ev in pruned:
        assert ev.pruned.startswith(("pruned by its bound:", "pruned by a nogood:")), ev.pruned
        assert reasons[ev.plan_id] == ev.pruned
        assert not ev.feasible
    nogoods = [ev for ev in pruned if ev.pruned.startswith("pruned by a nogood")]
    assert len(nogoods) == 3  # the three plans through corridor w1c2
    for ev in nogoods:
        assert "box_w1c2" in ev.pruned
        assert "too-heavy" in ev.pruned
        assert "push robot box_w1c2" in " ".join(str(a) for a in ev.plan.actions)
    assert report.search.nogood == 3
    assert report.search.bound == len(pruned) - 3
    # The file says the same, plan by plan.
    data = json.loads(report.to_json())
    by_id = {plan["id"]: plan for plan in data["plans"]}
    for ev in pruned:
        assert by_id[ev.plan_id]["pruned"] == ev.pruned
        assert by_id[ev.plan_id]["feasible"] is False
    assert data["search"]["mode"] == "best-first"


def test_nogoods_prune_without_playing_and_exhaustive_plays_to_the_refusal(tmp_path: Path) -> None:
    world = _world(tmp_path, rooms=2, corridors=2)
    heavy = ["box_w1c1.mass=50", "box_w1c2.mass=50"]
    best_first = physplan.run(str(world), seed=1, search="best-first", overrides=heavy)
    assert best_first.ranking.best is None
    assert best_first.search.nogood == 2
    assert best_first.search.played == 0
    assert best_first.search.propagations == 0
    exhaustive = physplan.run(str(world), seed=1, overrides=heavy)
    assert exhaustive.ranking.best is None
    statuses = {o.status for ev in exhaustive.evaluations for o in ev.outcomes}
    assert ActionStatus.TOO_HEAVY in statuses
    assert exhaustive.search.played > 0  # the moves to the boxes were played


def test_shared_outcomes_are_what_replaying_each_plan_alone_gives(tmp_path: Path) -> None:
    world = _world(tmp_path, seed=2)
    report = physplan.run(str(world), seed=1)
    # Each push through wall 1 has one grounding per path it opens (3): played once, reused twice.
    assert report.search.shared == 6
    assert report.search.played + report.search.shared == report.search.actions
    scenario = physplan.load_scenario(str(world))
    for ev in report.evaluations[:4]:
        alone = execute_plan(scenario, ev.plan.actions, physics="pymunk", motion="track", seed=1)
        assert [o.model_dump(exclude={"planning_time", "physics_time"}) for o in alone] == [
            o.model_dump(exclude={"planning_time", "physics_time"}) for o in ev.outcomes
        ]


def test_a_failure_from_one_state_is_played_once_for_every_plan_reaching_it(tmp_path: Path) -> None:
    # Two corridors per wall, one blocked by a pillar: its push fails after the fallback's whole budget.
    world = _world(tmp_path, rooms=3, corridors=2, blocked=1.0)
    report = physplan.run(str(world), seed=1, budget=2000)
    failed = [ev for ev in report.evaluations if not ev.feasible]
    assert failed
    first_failures = {
        (i, str(o.action)) for ev in failed for i, o in enumerate(ev.outcomes) if o.status is ActionStatus.NO_PATH
    }
    assert len(first_failures) >= 2  # the same push under two groundings (the paths it would open)
    assert report.search.shared >= 1
    messages = {o.message for ev in failed for o in ev.outcomes if o.status is ActionStatus.NO_PATH}
    assert len(messages) >= 1


def test_a_search_budget_ends_the_search_with_the_best_so_far_not_proven(tmp_path: Path) -> None:
    world = _world(tmp_path, seed=1)
    report = _run(world, "best-first", search_budget=250)
    search = report.search
    assert not search.complete
    assert not search.proven
    assert "search budget of 250 propagations" in search.stopped
    assert search.not_reached > 0
    assert "not proven" in search.note
    undecided = [ev for ev in report.evaluations if ev.pruned is not None and ev.pruned.startswith("not decided")]
    assert len(undecided) == search.not_reached
    # Exhaustive evaluation stops the same way.
    stopped = _run(world, "exhaustive", search_budget=250)
    assert not stopped.search.complete
    assert stopped.search.not_reached > 0


def test_the_anytime_record_improves_and_ends_at_the_chosen_plan(tmp_path: Path) -> None:
    report = _run(_world(tmp_path, seed=3), "best-first")
    record = report.search.record
    assert record, "the first complete plan starts the record"
    scores = [point.score for point in record]
    assert all(s is not None for s in scores)
    assert scores == sorted(scores, reverse=True)
    assert record[-1].plan == report.ranking.best


def test_the_papers_alpha_gets_no_bound_pruning_in_best_first(tmp_path: Path) -> None:
    world = _world(tmp_path, rooms=2, corridors=3)
    best_first = physplan.run(str(world), seed=1, search="best-first")
    exhaustive = physplan.run(str(world), seed=1)
    assert best_first.search.ranking == "all plans"
    assert best_first.search.bound == 0
    assert "no bound prunes" in best_first.search.note
    assert best_first.ranking == exhaustive.ranking


def test_a_floor_above_the_measured_cost_is_reported_and_the_verdict_not_proven(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from physplan_tracking import floors

    monkeypatch.setattr(floors, "MOVE_FACTOR", 50.0)
    report = _run(_world(tmp_path, rooms=2, corridors=2), "best-first")
    assert report.search.floor_violations
    assert "below its floor" in report.search.floor_violations[0]
    assert not report.search.proven


def test_the_report_keeps_per_step_details_of_the_chosen_plan_only(tmp_path: Path) -> None:
    report = physplan.run(str(_world(tmp_path, rooms=2, corridors=3)), seed=1)
    compact = json.loads(report.to_json())
    full = json.loads(report.to_json(details=True))
    for plan in compact["plans"]:
        for action in plan["actions"]:
            kept = plan["id"] == compact["best"]
            assert (action["applications"] is not None) == kept
            assert (action["end_state"] is not None) == kept
    assert all(a["applications"] is not None for plan in full["plans"] for a in plan["actions"])
    assert len(report.to_json()) < len(report.to_json(details=True))
    # A compact report reads back and reprices without physics.
    path = tmp_path / "r.json"
    path.write_text(report.to_json())
    again = Report.from_json(path)
    assert physplan.reprice(again).ranking.best == report.ranking.best


def test_generated_scenarios_are_a_pure_function_of_parameters_and_seed(tmp_path: Path) -> None:
    first = generate_scenario("corridors", 3, rooms=3, corridors=4, boxes=2)
    assert first == generate_scenario("corridors", 3, rooms=3, corridors=4, boxes=2)
    assert first != generate_scenario("corridors", 4, rooms=3, corridors=4, boxes=2)
    path = write_scenario("corridors", tmp_path / "w", 3, rooms=3, corridors=4, boxes=2)
    assert path.suffix == ".ttl"
    assert physplan.load_scenario(str(path)).world is not None


@pytest.mark.parametrize("seed", [1])
def test_best_first_agrees_where_traps_cost_a_whole_budget(tmp_path: Path, seed: int) -> None:
    # Blocked corridors behind the first wall: their pushes search the whole budget and fail (the tracker
    # hands them to KPIECE1; best-first plays those costly actions last). The choice must not change.
    world = _world(tmp_path, seed=seed, blocked=0.5)
    exhaustive = _run(world, "exhaustive", budget=5000)
    best_first = _run(world, "best-first", budget=5000)
    assert any(o.status is ActionStatus.NO_PATH for ev in exhaustive.evaluations for o in ev.outcomes)
    assert best_first.ranking.best == exhaustive.ranking.best is not None
    assert best_first.search.proven
    assert best_first.search.propagations <= exhaustive.search.propagations


def test_progress_shows_the_best_plan_and_the_open_bound_once_per_change(tmp_path: Path) -> None:
    import subprocess
    import sys

    world = _world(tmp_path, seed=2, rooms=2, corridors=4)
    proc = subprocess.run(
        [sys.executable, "-m", "physplan", "run", str(world), "--search", "best-first", "-o", "cost.normaliser=floor"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    lines = [line for line in proc.stderr.splitlines() if line.startswith("physplan: search:")]
    assert lines, proc.stderr
    assert all(line.endswith(" s)") for line in lines)  # one line each, never wrapped
    assert len(lines) == len(set(lines))
    assert lines[-1].startswith("physplan: search: 4/4 plans decided, best plan ")
    assert sum(1 for line in lines if "4/4 plans decided" in line) == 1
