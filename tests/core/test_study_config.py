"""Study settings, overrides, the run journal and the statistics, without physics."""

from __future__ import annotations

import json
import math
import multiprocessing
import os
import time
from pathlib import Path
from typing import Any

import physplan
import pytest
from physplan.cli._study import _flip_line
from physplan.errors import ScenarioError
from physplan.study import Journal, Study, StudyError, quartiles, read_records, read_study_file, wilson_interval
from physplan.study.config import parse_floats, parse_grid, parse_names, parse_perturb, parse_seeds, study_from
from physplan.study.overrides import load_with_overrides, merge_overrides, parse_override, perturbations
from physplan.study.summary import _flips

# --- statistics -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("successes", "trials", "low", "high"),
    [
        (0, 10, 0.0, 0.27753),
        (5, 10, 0.23659, 0.76341),
        (10, 10, 0.72247, 1.0),
        (1, 1, 0.20654, 1.0),
        (7, 20, 0.18119, 0.56715),
    ],
)
def test_wilson_interval_matches_the_closed_form(successes: int, trials: int, low: float, high: float) -> None:
    interval = wilson_interval(successes, trials)
    assert interval is not None
    assert interval[0] == pytest.approx(low, abs=1e-5)
    assert interval[1] == pytest.approx(high, abs=1e-5)


def test_wilson_interval_without_trials_and_bad_counts() -> None:
    assert wilson_interval(0, 0) is None
    with pytest.raises(ValueError, match="3 successes of 2 trials"):
        wilson_interval(3, 2)


def test_quartiles_are_numpy_linear_percentiles() -> None:
    assert quartiles([]) is None
    assert quartiles([4.0, 1.0, 3.0, 2.0]) == {
        "n": 4,
        "median": 2.5,
        "q1": 1.75,
        "q3": 3.25,
        "iqr": 1.5,
        "mean": 2.5,
        "cv": pytest.approx(0.5163977794943222),
    }
    assert quartiles([7.0]) == {"n": 1, "median": 7.0, "q1": 7.0, "q3": 7.0, "iqr": 0.0, "mean": 7.0, "cv": None}


def _entry(mu: float, shares: dict[int, float]) -> dict[str, object]:
    return {"mu": mu, "plans": [{"id": plan_id, "share": share} for plan_id, share in shares.items()]}


def test_the_flip_is_where_the_two_shares_cross() -> None:
    by_mu = [_entry(0.0, {1: 0.1, 2: 0.9}), _entry(0.5, {1: 0.3, 2: 0.7}), _entry(1.0, {1: 0.9, 2: 0.1})]
    (flip,) = _flips(by_mu)
    # shares of 2 minus 1: +0.4 at μ = 0.5, -0.8 at μ = 1: they cross a third of the way.
    assert flip == {"from": 2, "to": 1, "between": [0.5, 1.0], "mu": pytest.approx(0.5 + 0.5 * 0.4 / 1.2)}
    assert _flips([_entry(0.0, {1: 1.0, 2: 0.0}), _entry(1.0, {1: 0.8, 2: 0.2})]) == []
    # A tie is no leader: no flip is claimed through it.
    assert _flips([_entry(0.0, {1: 0.5, 2: 0.5}), _entry(1.0, {1: 0.0, 2: 1.0})]) == []


def _counted(mu: float, wins: dict[int, int]) -> dict[str, Any]:
    plans = [{"id": plan_id, "best": best, "share": best / 4} for plan_id, best in wins.items()]
    return {"mu": mu, "runs": 4, "plans": plans}


def test_the_flip_line_says_where_it_flips_or_why_it_does_not() -> None:
    flip = {"from": 2, "to": 1, "between": [0.5, 1.0], "mu": 0.6667}
    assert (
        _flip_line({"flips": [flip], "by_mu": []})
        == "choice flips from plan 2 to plan 1 at μ ≈ 0.667 (between 0.5 and 1)"
    )
    steady = [_counted(0.0, {1: 1, 2: 3}), _counted(1.0, {1: 0, 2: 4})]
    assert _flip_line({"flips": [], "by_mu": steady}) == "no flip: plan 2 is chosen most often at every μ"
    tied = [_counted(0.0, {1: 0, 2: 4}), _counted(1.0, {1: 2, 2: 2})]
    assert _flip_line({"flips": [], "by_mu": tied}).startswith("no clear flip (ties between plans")


# --- flags and study files --------------------------------------------------------------------


def test_parsers() -> None:
    assert parse_seeds("1-3,7") == (1, 2, 3, 7)
    assert parse_seeds([4, "5-6"]) == (4, 5, 6)
    assert parse_seeds(9) == (9,)
    assert parse_names("pymunk, pybullet") == ("pymunk", "pybullet")
    assert parse_floats("0,0.5,1") == (0.0, 0.5, 1.0)
    assert parse_grid("box_c.mass=1,2,4,6") == ("box_c.mass", (1.0, 2.0, 4.0, 6.0))
    assert parse_perturb("mass=10%,friction=0.2") == (("mass", 0.1), ("friction", 0.2))
    assert parse_perturb({"mass": "10%"}) == (("mass", 0.1),)


@pytest.mark.parametrize(
    ("parse", "text", "message"),
    [
        (parse_seeds, "3-1", "expected seeds like 1-20"),
        (parse_seeds, "one", "expected seeds like 1-20"),
        (parse_floats, "0,x", "expected a number, got 'x'"),
        (parse_grid, "box_c.mass", "expected ENTITY.PROPERTY=V1,V2"),
        (parse_perturb, "mass", "expected PROPERTY=SPREAD"),
        (parse_names, " , ", "no names given"),
    ],
)
def test_parsers_reject_malformed_text(parse: object, text: str, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        parse(text)  # type: ignore[operator]


@pytest.mark.parametrize(
    ("settings", "message"),
    [
        ({"seeds": (0,)}, "seeds: seed 0: seeds are ≥ 1"),
        ({"seeds": (1, 1)}, "seeds: seeds repeat"),
        ({"mu": (1.5,)}, "mu: μ 1.5: not in [0, 1]"),
        ({"grid": (("box_c", (1.0,)),)}, "set: --set box_c: expected ENTITY.PROPERTY"),
        ({"grid": (("box_c.mass", (1.0, 1.0)),)}, "set: --set box_c.mass: values repeat"),
        (
            {"perturb": (("colour", 0.1),)},
            "perturb: --perturb colour: properties that can be perturbed: friction, mass",
        ),
        ({"perturb": (("mass", 1.0),)}, "perturb: --perturb mass: the spread must be in [0 %, 100 %)"),
        ({"samples": 3}, "samples=3 without perturb"),
        ({"workers": 0}, "workers: Input should be greater than or equal to 1 (got 0)"),
        ({"colour": "red"}, "colour: unknown setting"),
    ],
)
def test_bad_studies_are_one_line(settings: dict[str, object], message: str) -> None:
    with pytest.raises(StudyError) as caught:
        study_from({"scenarios": ("two-rooms",), **settings}, origin="s.toml")
    assert str(caught.value).startswith("s.toml: ")
    assert message in str(caught.value)
    assert "\n" not in str(caught.value)


def test_a_study_file_says_what_the_flags_say(tmp_path: Path) -> None:
    (tmp_path / "worlds").mkdir()
    path = tmp_path / "s.toml"
    path.write_text(
        'scenarios = ["two-rooms", "worlds/mine.ttl"]\nseeds = "1-3"\nphysics = ["pymunk", "pybullet"]\n'
        'mu = [1, 0, 0.5]\nworkers = 2\nout = "results"\n[set]\n"box_c.mass" = [1, 2]\n'
        '[perturb]\nmass = "10%"\nfriction = 0.2\n[options]\n"physics.substep" = 0.01\n',
        encoding="utf-8",
    )
    settings = read_study_file(path)
    assert settings["scenarios"] == ("two-rooms", str(tmp_path / "worlds" / "mine.ttl"))
    assert settings.pop("out") == "results"
    study = study_from(settings)
    assert study.seeds == (1, 2, 3)
    assert study.mu == (0.0, 0.5, 1.0)
    assert study.grid == (("box_c.mass", (1.0, 2.0)),)
    assert study.perturb == (("friction", 0.2), ("mass", 0.1))
    assert study.component_options == (("propagator", "substep", 0.01),)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("scenarios = [", "not a TOML study file"),
        ("seed = 3", "unknown key 'seed'; keys: scenarios, seeds"),
        ('seeds = "x"', "key 'seeds': expected seeds like 1-20"),
        ("set = 3", "key 'set': expected a table"),
        ('[options]\n"engine.x" = 1', "key 'options': expected KIND.NAME keys"),
    ],
)
def test_bad_study_files_name_the_file_and_key(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "s.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(StudyError) as caught:
        read_study_file(path)
    assert str(caught.value).startswith(f"{path}: ")
    assert message in str(caught.value)


def test_a_missing_study_file(tmp_path: Path) -> None:
    with pytest.raises(StudyError, match="none.toml: no such file"):
        read_study_file(tmp_path / "none.toml")


# --- overrides --------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def two_rooms() -> physplan.Scenario:
    return physplan.load_scenario("two-rooms")


def test_overrides_change_only_the_named_property(two_rooms: physplan.Scenario) -> None:
    changed = load_with_overrides("two-rooms", ["box_c.mass=2", "box_a.pp:friction=0.3", "robot.maxForce=55"])
    assert changed.world is not None
    assert two_rooms.world is not None
    assert changed.world.movable[2].mass == 2.0
    assert changed.world.movable[0].friction == 0.3
    assert changed.world.robot.max_force == 55.0
    restored = changed.world.model_copy(update={"movable": two_rooms.world.movable, "robot": two_rooms.world.robot})
    assert restored == two_rooms.world
    assert load_with_overrides("two-rooms", []) == two_rooms


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("box_z.mass=2", "box_z: pp:mass: --set box_z.mass=2.0: the scenario has no individual called 'box_z'"),
        ("box_c.colour=2", "box_c: pp:colour: --set box_c.colour=2.0:"),
        ("box_c.mass=-1", "box_c: pp:mass must be positive (mass [kg], positive), got -1.0"),
        ("box_c.mass=heavy", "the value of --set box_c.mass=heavy must be a number, got 'heavy'"),
        ("box_c.mass=nan", "must be a finite number"),
        ("box_c=2", "expected ENTITY.PROPERTY=VALUE"),
    ],
)
def test_bad_overrides_are_one_line(override: str, message: str) -> None:
    with pytest.raises(ScenarioError) as caught:
        load_with_overrides("two-rooms", [override])
    assert message in str(caught.value)
    assert "\n" not in str(caught.value)
    assert str(caught.value).split(": ")[0].endswith("two-rooms.ttl")


def test_merge_keeps_one_value_per_property_the_last() -> None:
    assert merge_overrides(["box_c.mass=2", "box_a.mass=1"], ["box_c.mass=3.5"]) == (
        "box_a.mass=1.0",
        "box_c.mass=3.5",
    )
    assert parse_override("box_c.pp:mass = 2") == ("box_c", "mass", 2.0)


def test_perturbations_are_seeded_uniform_draws_within_the_spread(two_rooms: physplan.Scenario) -> None:
    assert two_rooms.world is not None
    spreads = (("friction", 0.2), ("mass", 0.1))
    first = perturbations(two_rooms.world, spreads, seed=1, sample=1)
    assert first == perturbations(two_rooms.world, spreads, seed=1, sample=1)
    assert first != perturbations(two_rooms.world, spreads, seed=1, sample=2)
    assert first != perturbations(two_rooms.world, spreads, seed=2, sample=1)
    assert [text.split("=")[0] for text in first] == [
        f"{body.name}.{prop}" for body in two_rooms.world.movable for prop in ("friction", "mass")
    ]
    factors = []
    for sample in range(1, 201):
        for text in perturbations(two_rooms.world, spreads, seed=3, sample=sample):
            entity, prop, value = parse_override(text)
            body = next(b for b in two_rooms.world.movable if b.name == entity)
            factors.append((prop, value / getattr(body, prop)))
    for prop, spread in spreads:
        drawn = [f for p, f in factors if p == prop]
        assert min(drawn) >= 1 - spread
        assert max(drawn) <= 1 + spread
        # Uniform: about a quarter of the draws in each quarter of the range.
        assert 0.15 < sum(f < 1 - spread / 2 for f in drawn) / len(drawn) < 0.35
        assert math.isclose(sum(drawn) / len(drawn), 1.0, abs_tol=spread / 10)


# --- the journal ------------------------------------------------------------------------------


def _record(key: str) -> dict[str, object]:
    return {"key": key, "report": None, "rankings": [], "error": "x"}


def test_the_journal_appends_whole_lines_and_drops_an_incomplete_last_one(tmp_path: Path) -> None:
    with Journal(tmp_path) as journal:
        journal.append(_record("a"))
        journal.append(_record("b"))
    path = tmp_path / "runs.jsonl"
    intact = path.read_bytes()
    assert [json.loads(line)["key"] for line in intact.splitlines()] == ["a", "b"]
    with open(path, "ab") as stream:  # a crash in the middle of a write
        stream.write(b'{"key": "c", "rep')
    assert [r["key"] for r in read_records(path)] == ["a", "b"]
    with Journal(tmp_path) as journal:
        assert journal.dropped
        assert journal.keys() == {"a", "b"}
        assert path.read_bytes() == intact
        journal.append(_record("c"))
    assert [json.loads(line)["key"] for line in path.read_bytes().splitlines()] == ["a", "b", "c"]


def test_a_malformed_line_before_the_last_is_an_error_and_the_file_is_kept(tmp_path: Path) -> None:
    path = tmp_path / "runs.jsonl"
    record = '"report": null, "rankings": [], "error": "x"'
    text = f'{{"key": "a", {record}}}\nnot json\n{{"key": "b", {record}}}\n'
    path.write_text(text, encoding="utf-8")
    with pytest.raises(StudyError, match=r"runs.jsonl: line 2 is not a study run record"):
        Journal(tmp_path)
    assert path.read_text(encoding="utf-8") == text


def test_one_study_at_a_time_per_folder(tmp_path: Path) -> None:
    with Journal(tmp_path), pytest.raises(StudyError, match="another physplan study is writing to this folder"):
        Journal(tmp_path)
    with Journal(tmp_path):  # released when the first closed
        pass


def test_a_failed_append_leaves_no_partial_line(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import errno

    from physplan.study import journal as journal_module

    with Journal(tmp_path) as journal:
        journal.append(_record("a"))
        real_write = os.write

        def disk_full_halfway(fd: int, data: bytes) -> int:
            real_write(fd, bytes(data[: len(data) // 2]))
            raise OSError(errno.ENOSPC, "No space left on device")

        monkeypatch.setattr(journal_module.os, "write", disk_full_halfway)
        with pytest.raises(StudyError, match="cannot append a run: No space left on device"):
            journal.append(_record("b"))
        monkeypatch.undo()
        journal.append(_record("c"))
    assert [r["key"] for r in read_records(tmp_path / "runs.jsonl")] == ["a", "c"]


def _hold(started: Any, seconds: float) -> None:
    started.set()  # the fork handlers have run by now
    time.sleep(seconds)


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs fork")
def test_a_forked_worker_does_not_keep_the_folder_locked(tmp_path: Path) -> None:
    context = multiprocessing.get_context("fork")
    started = context.Event()
    with Journal(tmp_path):
        child = context.Process(target=_hold, args=(started, 30.0))
        child.start()
        assert started.wait(30)
    try:
        with Journal(tmp_path):  # the child still runs, and holds no lock
            pass
    finally:
        child.kill()
        child.join()


def test_study_defaults() -> None:
    study = Study(scenarios=("two-rooms",))
    assert study.seeds == (1,)
    assert study.mu == ()
    assert study.workers == 1
