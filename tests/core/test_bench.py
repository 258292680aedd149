"""physplan bench: OMPL's benchmark log, read by OMPL's own tools, and Planner Arena's database.

Runs are kept small (two seeds, a 2 000-propagation budget per action); the
figures in the log must be those physplan.run reports for the same seed.
"""

from __future__ import annotations

import sqlite3
from collections.abc import Callable
from pathlib import Path

import physplan
import pytest
from click.testing import Result
from physplan.pipeline.bench import Measure, parse_seeds, run_measures

pytest.importorskip("ompl")

BUDGET = "2000"


@pytest.fixture(scope="module")
def benched(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """``physplan bench two-rooms --motion kpiece1,rrt --physics pymunk --seeds 1-2 --db``, run once."""
    from click.testing import CliRunner
    from physplan.cli import cli

    folder = tmp_path_factory.mktemp("bench")
    args = ["bench", "two-rooms", "--motion", "kpiece1,rrt", "--physics", "pymunk", "--seeds", "1-2"]
    args += ["--budget", BUDGET, "--out", str(folder / "bench.log"), "--db", str(folder / "bench.db")]
    result = CliRunner().invoke(cli, args, catch_exceptions=False)
    assert result.exit_code == 0, result.output
    assert "wrote" in result.output
    return folder


def test_the_log_parses_with_ompl_tools(benched: Path, tmp_path: Path) -> None:
    from ompl.tools import readBenchmarkLog

    database = tmp_path / "parsed.db"
    readBenchmarkLog(str(database), [str(benched / "bench.log")], False)
    with sqlite3.connect(database) as db:
        assert db.execute("SELECT name, runcount, version FROM experiments").fetchall() == [
            ("two-rooms", 2, f"physplan {physplan.__version__}")
        ]
        names = [row[0] for row in db.execute("SELECT name FROM plannerConfigs ORDER BY id")]
        assert names == ["kpiece1+pymunk", "rrt+pymunk"]


def test_the_database_has_one_row_per_run_with_the_reports_numbers(benched: Path) -> None:
    with sqlite3.connect(benched / "bench.db") as db:
        tables = {row[0] for row in db.execute("SELECT name FROM sqlite_master WHERE type='table'")}
        assert {"experiments", "plannerConfigs", "runs", "progress", "enums"} <= tables
        columns = [row[1] for row in db.execute("PRAGMA table_info(runs)")]
        for column in ("seed", "time", "solved", "propagations", "push_cost", "move_cost", "alpha", "chosen_plan"):
            assert column in columns
        rows = db.execute(
            "SELECT c.name, r.seed, r.solved, r.propagations, r.alpha, r.chosen_plan, r.chosen_actions "
            "FROM runs r JOIN plannerConfigs c ON r.plannerid = c.id ORDER BY c.name, r.seed"
        ).fetchall()
    assert [(name, seed) for name, seed, *_ in rows] == [
        ("kpiece1+pymunk", 1),
        ("kpiece1+pymunk", 2),
        ("rrt+pymunk", 1),
        ("rrt+pymunk", 2),
    ]
    # the same run through the public API gives the same numbers
    report = physplan.run("two-rooms", motion="kpiece1", seed=2, budget=int(BUDGET))
    measures = {m.name: m.value for m in run_measures(report)}
    _, _, solved, propagations, alpha, chosen, actions = rows[1]
    assert propagations == measures["propagations"]
    assert bool(solved) == measures["solved"]
    assert alpha == measures["alpha"]
    assert chosen == measures["chosen plan"]
    assert (actions or "") == measures["chosen actions"]


def test_run_measures_reads_the_report() -> None:
    report = physplan.run("two-rooms", seed=1, budget=20000)
    measures = {m.name: m for m in run_measures(report)}
    best = report.best
    assert best is not None
    assert measures["solved"].value is True
    assert measures["push cost"] == Measure("push cost", "REAL", best.total("push"))
    assert measures["move cost"].value == best.total("move")
    assert measures["alpha"].value == report.ranking.score(best.plan_id)
    assert measures["chosen actions"].value == str(best.plan)
    assert measures["plans"].value == len(report.evaluations) == 2
    assert measures["plan 1 alpha"].value == report.ranking.score(1)
    assert all(";" not in m.name and m.name.replace(" ", "").isalnum() for m in measures.values())


@pytest.mark.parametrize(
    ("text", "seeds"),
    [("1-3", (1, 2, 3)), ("4", (4,)), ("1,4,9", (1, 4, 9)), ("1-2,2-3, 7", (1, 2, 3, 7))],
)
def test_seed_ranges(text: str, seeds: tuple[int, ...]) -> None:
    assert parse_seeds(text) == seeds


@pytest.mark.parametrize(
    ("text", "message"),
    [("0-3", "≥ 1"), ("5-1", "lower seed to the higher"), ("a-b", "not a seed"), ("1-999999999", "more than")],
)
def test_bad_seed_ranges(text: str, message: str) -> None:
    with pytest.raises((ValueError, physplan.WorkLimitError), match=message):
        parse_seeds(text)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--motion", "kpiece1,warp"], "unknown motion 'warp'"),
        (["--physics", "ode"], "unknown propagator 'ode'"),
        (["--motion", "sst"], "cannot construct ompl.control.SST"),
        (["--seeds", "3-1"], "Invalid value for '--seeds'"),
        (["--seeds", "x"], "not a seed"),
        (["--budget", "0"], "Invalid value for '--budget'"),
    ],
)
def test_bad_options_are_one_line_with_exit_2_and_nothing_written(
    physplan_cli: Callable[..., Result], tmp_path: Path, args: list[str], message: str
) -> None:
    out = tmp_path / "bench.log"
    result = physplan_cli("bench", "two-rooms", "--out", str(out), "--db", str(tmp_path / "b.db"), *args)
    assert result.exit_code == 2
    assert message in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert list(tmp_path.iterdir()) == []


def test_output_paths_are_checked_before_the_run(physplan_cli: Callable[..., Result], tmp_path: Path) -> None:
    out = tmp_path / "bench.log"
    out.write_text("keep")
    cases = [
        (["--out", str(out)], "already exists; use --force"),
        (
            ["--out", str(tmp_path / "a.log"), "--db", str(tmp_path / "a.log")],
            "given for both the benchmark log and the database",
        ),
        (["--out", str(tmp_path / "missing" / "a.log")], "does not exist"),
        (["--out", str(tmp_path)], "is a directory"),
    ]
    for args, message in cases:
        result = physplan_cli("bench", "two-rooms", "--seeds", "1", *args)
        assert result.exit_code == 2, args
        assert message in result.stderr
    scenario = tmp_path / "mine.ttl"
    scenario.write_text(physplan.bundled_scenarios()["two-rooms"].read_text())
    result = physplan_cli("bench", str(scenario), "--seeds", "1", "--out", str(scenario))
    assert result.exit_code == 2
    assert "refusing to overwrite an input file" in result.stderr
    assert out.read_text() == "keep"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bench.log", "mine.ttl"]  # no temporary left


def test_force_replaces_the_files_atomically(physplan_cli: Callable[..., Result], tmp_path: Path) -> None:
    out = tmp_path / "bench.log"
    out.write_text("old")
    result = physplan_cli("bench", "two-rooms", "--seeds", "1", "--budget", "500", "--out", str(out), "--force")
    assert result.exit_code == 0, result.stderr
    assert out.read_text().startswith(f"physplan version {physplan.__version__}\nExperiment two-rooms\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bench.log"]
