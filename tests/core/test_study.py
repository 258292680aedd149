"""``physplan study`` and :func:`physplan.study.run_study` end to end, with real physics runs.

Runs are few and budget-bounded (the motion request's propagation budget):
one two-seed study on pymunk shared by most tests (resuming it costs no
physics), one --set grid on both engines, one perturbation study. The error
cases stop before any physics.
"""

from __future__ import annotations

import itertools
import json
import shutil
from pathlib import Path
from typing import Any

import physplan
import pytest
from physplan.models.report import NOT_REPRODUCIBLE
from physplan.plugin.defaults import default_component
from physplan.study import Study, StudyOutcome, plan_study, read_records, reproducible_record, run_study
from physplan.study.overrides import parse_override

STUDY = Study(scenarios=("two-rooms",), seeds=(1, 2), mu=(0.0, 0.5, 1.0))
PLAN_B = "(move robot m_c p3) (push robot box_c m_c corridor2 p5 p3) (move robot goal p5)"


def _pure(record: dict[str, Any]) -> dict[str, Any]:
    """A record without what depends on where, when and how fast it ran."""
    return reproducible_record(record)


@pytest.fixture(scope="module")
def finished(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, StudyOutcome]:
    out = tmp_path_factory.mktemp("study") / "s"
    return out, run_study(STUDY, out)


def test_each_run_is_one_line_with_its_report_configuration_and_a_ranking_per_mu(
    finished: tuple[Path, StudyOutcome],
) -> None:
    out, outcome = finished
    records = read_records(out / "runs.jsonl")
    assert [r["key"] for r in records] == [task.key for task in plan_study(STUDY).tasks]
    assert outcome.ran == 2
    assert outcome.resumed == 0
    for record, seed in zip(records, (1, 2), strict=True):
        assert record["seed"] == seed
        assert record["error"] is None
        assert record["configuration"]["physics"] == "pymunk"
        assert record["configuration"]["scenario"] == "two-rooms"
        assert record["report"]["schema_version"] == 5
        assert record["report"]["seed"] == seed
        assert [r["mu"] for r in record["rankings"]] == [0.0, 0.5, 1.0]
        assert record["execution"]["executor"] == "local"


def test_the_ranking_at_each_mu_is_that_of_a_run_with_that_mu(finished: tuple[Path, StudyOutcome]) -> None:
    out, _ = finished
    record = read_records(out / "runs.jsonl")[0]
    for mu in (0.0, 1.0):
        # a study names every component it runs (the default motion planner too)
        motion = default_component("motion")
        report = physplan.run(
            "two-rooms", seed=1, mu=mu, planner="graphplan", physics="pymunk", motion=motion, cost="paper"
        )
        ranking = next(r for r in record["rankings"] if r["mu"] == mu)
        assert ranking["best"] == report.ranking.best
        assert ranking["order"] == list(report.ranking.order)
        assert ranking["scores"] == {str(plan_id): score for plan_id, score in report.ranking.scores}
        if mu == 0.0:  # the recorded report is the run at the study's first μ
            direct = report.to_dict()
            for key in NOT_REPRODUCIBLE:
                direct.pop(key, None)
            assert _pure(record)["report"] == direct


def test_the_summary_counts_shares_with_intervals_costs_and_flips(finished: tuple[Path, StudyOutcome]) -> None:
    out, outcome = finished
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary == json.loads(json.dumps(outcome.summary))
    assert summary["runs"] == {"planned": 2, "finished": 2, "errors": 0, "missing": 0}
    (configuration,) = summary["configurations"]
    assert next(plan["plan"] for plan in configuration["plans"]) == PLAN_B
    records = read_records(out / "runs.jsonl")
    for index, entry in enumerate(configuration["by_mu"]):
        assert entry["runs"] == 2
        assert sum(plan["best"] for plan in entry["plans"]) + entry["none"] == 2
        for plan in entry["plans"]:
            wins = sum(r["rankings"][index]["best"] == plan["id"] for r in records)
            assert plan["best"] == wins
            assert plan["low"] <= plan["share"] <= plan["high"]
    for plan in configuration["plans"]:
        pushes = sorted(
            p["costs"]["push"] for r in records for p in r["report"]["plans"] if p["id"] == plan["id"] and p["feasible"]
        )
        if pushes:
            assert plan["costs"]["push"]["n"] == len(pushes)
            assert plan["costs"]["push"]["median"] == pytest.approx(sum(pushes) / len(pushes))
    # At μ = 0 only the move cost counts: plan B's long detour loses. At μ = 1 only the pushes
    # count: each run's winner is its plan with the cheaper pushes (one heavy box against two
    # light ones, which way it goes depends on the seed's trajectories).
    assert configuration["by_mu"][0]["plans"][1]["share"] == 1.0
    for record in records:
        push = {p["id"]: p["costs"]["push"] for p in record["report"]["plans"] if p["feasible"]}
        assert record["rankings"][-1]["best"] == min(push, key=push.__getitem__)
    # A flip is claimed only between two μ values that each have one most chosen plan.
    flips = [(flip["from"], flip["to"]) for flip in configuration["flips"]]
    assert flips == _expected_flips(records, [entry["mu"] for entry in configuration["by_mu"]])
    for flip in configuration["flips"]:
        assert flip["between"][0] <= flip["mu"] <= flip["between"][1]


def _leaders(records: list[dict[str, Any]], index: int) -> list[int]:
    wins: dict[int, int] = {}
    for record in records:
        best = record["rankings"][index]["best"]
        if best is not None:
            wins[best] = wins.get(best, 0) + 1
    return [plan for plan, count in wins.items() if wins and count == max(wins.values())]


def _expected_flips(records: list[dict[str, Any]], mus: list[float]) -> list[tuple[int, int]]:
    """(from, to) of each change of the one most chosen plan, counted from the runs' own rankings."""
    modal = [leaders[0] for index in range(len(mus)) if len(leaders := _leaders(records, index)) == 1]
    return [(a, b) for a, b in itertools.pairwise(modal) if a != b]


def test_the_plots_are_drawn(finished: tuple[Path, StudyOutcome]) -> None:
    out, outcome = finished
    assert {path.name for path in outcome.files} == {"summary.json", "alpha.png", "share-mu.png"}
    for name in ("alpha.png", "share-mu.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_rerun_skips_every_recorded_run(finished: tuple[Path, StudyOutcome], tmp_path: Path) -> None:
    out, outcome = finished
    copy = tmp_path / "s"
    shutil.copytree(out, copy)
    before = (copy / "runs.jsonl").read_bytes()
    again = run_study(STUDY, copy, plots=False)
    assert (again.ran, again.resumed, again.dropped) == (0, 2, False)
    assert (copy / "runs.jsonl").read_bytes() == before
    assert again.summary == outcome.summary


def test_a_run_cut_off_while_written_is_dropped_and_redone_identically(
    finished: tuple[Path, StudyOutcome], tmp_path: Path
) -> None:
    out, _ = finished
    copy = tmp_path / "s"
    shutil.copytree(out, copy)
    first, second = (copy / "runs.jsonl").read_bytes().splitlines(keepends=True)
    (copy / "runs.jsonl").write_bytes(first + second[: len(second) // 2])
    again = run_study(STUDY, copy, plots=False)
    assert (again.ran, again.resumed, again.dropped) == (1, 1, True)
    lines = (copy / "runs.jsonl").read_bytes().splitlines(keepends=True)
    assert lines[0] == first
    assert _pure(json.loads(lines[1])) == _pure(json.loads(second))


def test_a_grown_study_runs_only_the_new_seeds(finished: tuple[Path, StudyOutcome], tmp_path: Path) -> None:
    out, _ = finished
    copy = tmp_path / "s"
    shutil.copytree(out, copy)
    grown = STUDY.model_copy(update={"seeds": (1, 2, 3)})
    again = run_study(grown, copy, plots=False)
    assert (again.ran, again.resumed) == (1, 2)
    assert again.summary["runs"]["finished"] == 3


# --- the command line -------------------------------------------------------------------------


def test_the_command_prints_shares_with_intervals_and_the_flip(
    physplan_cli: Any, finished: tuple[Path, StudyOutcome], tmp_path: Path
) -> None:
    out, _ = finished
    copy = tmp_path / "s"
    shutil.copytree(out, copy)
    result = physplan_cli("study", "two-rooms", "--seeds", "1-2", "--mu", "0,0.5,1", "--out", str(copy))
    assert result.exit_code == 0, result.stderr
    assert result.stderr == ""  # not a terminal: no progress bar
    text = result.stdout
    assert "two-rooms · pymunk · track · paper (2 of 2 runs)" in text
    assert "chosen [95 % CI]" in text
    assert "100% [34%–100%]" in text  # 2 of 2 runs: the Wilson interval of 2/2
    records = read_records(copy / "runs.jsonl")
    leaders = [_leaders(records, index) for index in range(3)]
    if _expected_flips(records, [0.0, 0.5, 1.0]):
        assert "choice flips from plan" in text
    elif any(len(group) > 1 for group in leaders):
        assert "no clear flip (ties between plans" in text
    else:
        assert f"no flip: plan {leaders[0][0]} is chosen most often at every μ" in text
    assert f"plan 1: {PLAN_B}" in text
    assert "0 runs done now, 2 were recorded already" in text


def test_a_study_file_and_flags_over_it(physplan_cli: Any, finished: tuple[Path, StudyOutcome], tmp_path: Path) -> None:
    out, _ = finished
    shutil.copytree(out, tmp_path / "s")
    study_file = tmp_path / "study.toml"
    study_file.write_text('scenarios = ["two-rooms"]\nseeds = "1-5"\nmu = [0, 0.5, 1]\nout = "s"\n', encoding="utf-8")
    # --seeds on the command line wins over the file's 1-5: nothing is left to run.
    result = physplan_cli("study", "-f", str(study_file), "--seeds", "1,2", "--out", str(tmp_path / "s"), "--no-plots")
    assert result.exit_code == 0, result.stderr
    assert "0 runs done now, 2 were recorded already" in result.stdout


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (("--physics", "ode"), "unknown propagator 'ode'; installed:"),
        (("--motion", "prm"), "unknown motion 'prm'; installed:"),
        (("--executor", "ray"), "unknown executor 'ray'; installed:"),
        (("--set", "box_z.mass=1,2"), "two-rooms.ttl: box_z: pp:mass: --set box_z.mass=1.0: the scenario has no"),
        (("--set", "box_c.mass=1,-2"), "two-rooms.ttl: box_c: pp:mass must be positive"),
        (("--set", "box_c.mass"), "Invalid value for '--set': expected ENTITY.PROPERTY=V1,V2"),
        (("--samples", "2"), "samples=2 without perturb"),
        (("--perturb", "mass=150%"), "perturb: --perturb mass: the spread must be in [0 %, 100 %)"),
        (("--perturb", "colour=1%"), "--perturb colour: properties that can be perturbed: friction, mass"),
        (("--mu", "0,2"), "mu: μ 2.0: not in [0, 1]"),
        (("--seeds", "x"), "Invalid value for '--seeds': expected seeds like 1-20"),
        (("--seeds", "0-2"), "seeds: seed 0: seeds are ≥ 1"),
        (("--workers", "0"), "Invalid value for '--workers': 0 is not in the range x>=1"),
        (("-o", "motion.cells=2"), "motion 'track' (plugin 'tracking'): no option 'cells'"),
        (("--executor", "dask", "-o", "executor.timeout=-1"), "executor 'dask' (plugin 'dask'): option timeout"),
        (("--cost", "paper", "-o", "cost.mu=3"), "option mu"),
    ],
)
def test_bad_studies_are_one_line_exit_2_and_write_nothing(
    physplan_cli: Any, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, args: tuple[str, ...], expected: str
) -> None:
    monkeypatch.chdir(tmp_path)
    result = physplan_cli("study", "two-rooms", "--out", "s", "-q", *args)
    assert result.exit_code == 2, (result.stdout, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("physplan: error: ")
    assert expected in lines[0]
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (("two-rooms",), "give --out DIR"),
        (("--out", "s"), "give a SCENARIO"),
        (("four-rooms", "--out", "s"), "four-rooms: no such file or installed scenario"),
        (("two-rooms", "--out", "file.txt"), "file.txt: is a file; give a folder for the study's results"),
        (("two-rooms", "--out", "missing/s"), "missing/s: the folder missing does not exist"),
        (("-f", "none.toml", "--out", "s"), "none.toml: no such file"),
    ],
)
def test_usage_errors(
    physplan_cli: Any, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, args: tuple[str, ...], expected: str
) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "file.txt").write_text("mine", encoding="utf-8")
    result = physplan_cli("study", *args, "-q")
    assert result.exit_code == 2, (result.stdout, result.stderr)
    assert expected in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file.txt"]
    assert (tmp_path / "file.txt").read_text(encoding="utf-8") == "mine"


# --- what physics decides ---------------------------------------------------------------------


def test_a_mass_grid_changes_only_what_the_physics_says_on_both_engines(tmp_path: Path) -> None:
    # Box C needs μ·m·g = 0.6·m·9.81 N to slide and the robot has 40 N: at 10 kg it is too
    # heavy, at 1 kg it is not. Only plan B (id 1, the one that pushes box C) is played out.
    study = Study(
        scenarios=("two-rooms",),
        seeds=(1, 2),
        physics=("pymunk", "pybullet"),
        mu=(0.5,),
        grid=(("box_c.mass", (1.0, 10.0)),),
        max_plans=1,
    )
    outcome = run_study(study, tmp_path / "s")
    configurations = {(c["physics"], c["grid"][0]): c for c in outcome.summary["configurations"]}
    assert len(configurations) == 4
    for physics in ("pymunk", "pybullet"):
        light, heavy = configurations[(physics, "box_c.mass=1.0")], configurations[(physics, "box_c.mass=10.0")]
        assert [plan["plan"] for plan in light["plans"]] == [PLAN_B]
        assert light["plans"][0]["feasible"] == 2
        assert light["plans"][0]["failures"] == {}
        assert light["by_mu"][0]["plans"][0]["share"] == 1.0
        assert heavy["plans"][0]["failures"] == {"too-heavy": 2}
        assert heavy["by_mu"][0]["none"] == 2
    records = read_records(tmp_path / "s" / "runs.jsonl")
    assert {tuple(r["configuration"]["overrides"]) for r in records} == {("box_c.mass=1.0",), ("box_c.mass=10.0",)}


def test_perturbed_masses_make_box_c_too_heavy_exactly_when_the_drawn_mass_says_so(tmp_path: Path) -> None:
    # Only plan B (id 1), which pushes box C, is played out.
    study = Study(scenarios=("two-rooms",), seeds=(1,), mu=(0.5,), perturb=(("mass", 0.5),), samples=6, max_plans=1)
    outcome = run_study(study, tmp_path / "s", plots=False)
    (configuration,) = outcome.summary["configurations"]  # the samples pool into one configuration
    assert configuration["runs"] == 6
    world = physplan.load_scenario("two-rooms").world
    nominal = {box.name: box for box in world.movable}
    heavy = 0
    for record in read_records(tmp_path / "s" / "runs.jsonl"):
        masses = {e: v for e, p, v in map(parse_override, record["configuration"]["overrides"]) if p == "mass"}
        assert set(masses) == set(nominal)
        for name, mass in masses.items():  # ±50 % of the scenario's mass
            assert 0.5 * nominal[name].mass <= mass <= 1.5 * nominal[name].mass
        # Box C slides once the robot's force beats its friction μ·m·g.
        too_heavy = nominal["box_c"].friction * masses["box_c"] * world.gravity > world.robot.max_force
        heavy += too_heavy
        plan_b = next(p for p in record["report"]["plans"] if p["id"] == 1)
        statuses = [a["status"] for a in plan_b["actions"]]
        assert ("too-heavy" in statuses) == too_heavy, (masses, statuses)
    assert 0 < heavy < 6  # both kinds of world were drawn
    assert configuration["plans"][0]["failures"].get("too-heavy", 0) == heavy
