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


# -- several problems, the TAMP metrics ---------------------------------------------------------------------------

HANOI3 = Path(physplan.bundled_scenarios()["two-rooms"]).parent / "tamp" / "problem1" / "hanoi_xml" / "hanoi3.xml"
SPLIT = ("task_planning_time", "motion_planning_time", "physics_time")


FAR = ["panda.x=3", "panda.y=3", "panda.z=0", "panda.yaw=0"]
"""A base out of the arm's reach: Hanoi 3's first pick fails at once (a real run, kept short)."""


@pytest.fixture(scope="module")
def two_problems(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    """``physplan bench --problems`` two-rooms and Hanoi 3, seeds 1-2, small budgets: each problem's components."""
    from click.testing import CliRunner
    from physplan.cli import cli

    folder = tmp_path_factory.mktemp("problems")
    listing = folder / "problems.toml"
    listing.write_text(f'[[problem]]\nscenario = "two-rooms"\n\n[[problem]]\nscenario = "{HANOI3}"\nset = {FAR!r}\n')
    args = ["bench", "--problems", str(listing), "--seeds", "1-2", "--budget", "300", "--max-plans", "1"]
    args += ["--out", str(folder / "bench.log"), "--db", str(folder / "bench.db"), "--summary", str(folder / "s.json")]
    result = CliRunner().invoke(cli, args, catch_exceptions=False)
    assert result.exit_code == 0, result.output
    return folder, result.output


@pytest.mark.slow
def test_each_problem_is_a_planner_configuration_that_ompl_reads(two_problems: tuple[Path, str]) -> None:
    folder, output = two_problems
    with sqlite3.connect(folder / "bench.db") as db:  # written by ompl_benchmark_statistics
        ((experiment, runcount),) = db.execute("SELECT name, runcount FROM experiments").fetchall()
        names = [row[0] for row in db.execute("SELECT name FROM plannerConfigs ORDER BY id")]
        columns = {row[1] for row in db.execute("PRAGMA table_info(runs)")}
        ((settings,),) = db.execute("SELECT settings FROM plannerConfigs WHERE name LIKE 'hanoi3:%'").fetchall()
    assert experiment == "two-rooms,hanoi3"
    assert runcount == 2
    # no --physics, no --motion: each problem is played with the components physplan run picks for it
    assert names == ["two-rooms:track+pymunk", "hanoi3:rrtconnect+pybullet"]
    assert {*SPLIT, "motion_planner_calls", "plan_length", "solved", "time"} <= columns
    assert "problem = hanoi3" in settings
    lines = output.splitlines()
    assert lines[0].split()[:3] == ["problem", "config", "solved"]
    assert lines[1].startswith("two-rooms  track+pymunk")
    assert "2/2 100% [34%–100%]" in lines[1]
    assert lines[2].startswith("hanoi3     rrtconnect+pybullet")


@pytest.mark.slow
def test_the_time_split_sums_within_the_total(two_problems: tuple[Path, str]) -> None:
    folder, _ = two_problems
    with sqlite3.connect(folder / "bench.db") as db:
        rows = db.execute(
            f"SELECT c.name, r.time, {', '.join(SPLIT)}, r.motion_planner_calls, r.solved, r.plan_length "
            "FROM runs r JOIN plannerConfigs c ON r.plannerid = c.id"
        ).fetchall()
    assert len(rows) == 4
    for name, total, task, motion, physics, calls, solved, length in rows:
        assert min(task, motion, physics) >= 0
        assert task + motion + physics <= total
        assert physics > 0, name  # every engine's time inside the propagator is measured, the arm's too
        assert calls >= 1
        assert (length is not None) == bool(solved)
    two_rooms = [row for row in rows if row[0].startswith("two-rooms")]
    assert all(row[-1] == 3 and row[-3] == 3 for row in two_rooms)  # --max-plans 1: plan 1, three actions


def test_the_physics_time_is_the_propagators_share_of_motion_planning() -> None:
    from physplan.pipeline.bench import motion_planner_calls, time_split

    report = physplan.run("two-rooms", seed=1, budget=int(BUDGET))
    timings = dict(report.timings)
    distinct = {}
    for ev in report.evaluations:
        for k, outcome in enumerate(ev.outcomes):
            distinct[tuple(str(o.action) for o in ev.outcomes[: k + 1])] = outcome
    assert timings["physics"] == pytest.approx(sum(o.physics_time for o in distinct.values()))
    assert 0 < timings["physics"] <= timings["motion planning"]
    assert all(o.planner_called for o in distinct.values())
    assert motion_planner_calls(report) == len(distinct) == 8  # the plans share no prefix
    total, task, motion, physics = time_split(report)
    assert (task, motion + physics, physics) == pytest.approx(
        (timings["task planning"], timings["motion planning"], timings["physics"])
    )
    assert total == timings["total"]


def test_the_physics_clock_counts_nested_calls_once() -> None:
    import time

    from physplan.physics.clock import measure, simulating, timed, timed_propagator

    propagator = timed_propagator(physplan.component("propagator", "pymunk").create())
    world = physplan.load_scenario("two-rooms").world
    assert world is not None
    propagator.reset(world)
    with measure() as outer:
        began = time.perf_counter()
        with simulating():  # an engine's stepping inside a timed propagator call
            for _ in range(200):
                propagator.step((10.0, 0.0), 0.05)
                timed(propagator.get_state)()
        elapsed = time.perf_counter() - began
    assert 0 < outer.seconds <= elapsed  # counted twice, it would be about twice the block's time
    with measure() as none:
        sum(range(1000))
    assert none.seconds == 0.0


def test_the_summary_has_the_wilson_interval_of_the_success_rate() -> None:
    from datetime import datetime, timezone

    from physplan.pipeline.bench import Benchmark, PlannerConfig, summarise, summary_text
    from physplan.study import wilson_interval

    def row(seed: int, solved: bool) -> list[Measure]:
        return [
            Measure("seed", "INTEGER", seed),
            Measure("time", "REAL", 10.0),
            Measure("task planning time", "REAL", 1.0),
            Measure("motion planning time", "REAL", 5.0),
            Measure("physics time", "REAL", 3.0),
            Measure("solved", "BOOLEAN", solved),
            Measure("motion planner calls", "INTEGER", 7),
            Measure("plan length", "INTEGER", 7 if solved else None),
            Measure("move cost", "REAL", 2.0 if solved else None),
            Measure("alpha", "REAL", 1.0 if solved else None),
        ]

    config = PlannerConfig(motion="rrtconnect", physics="pybullet", problem="hanoi3", score="alpha")
    config.costs = ("move cost",)
    config.runs = [row(seed, seed != 3) for seed in range(1, 6)]
    bench = Benchmark("hanoi3", (1, 2, 3, 4, 5), {}, [config], datetime.now(timezone.utc))  # noqa: UP017
    (summary,) = summarise(bench)
    assert (summary.solved, summary.runs, summary.rate) == (4, 5, 0.8)
    assert (summary.low, summary.high) == wilson_interval(4, 5)
    assert (summary.low, summary.high) == pytest.approx((0.3755, 0.9638), abs=1e-4)  # the closed form
    assert (summary.plan_length, summary.score, dict(summary.costs)) == (7.0, 1.0, {"move cost": 2.0})
    parts = (summary.task_planning, summary.motion_planning, summary.physics)
    assert parts == (1.0, 5.0, 3.0)
    assert sum(parts) <= summary.time
    text = summary_text([summary])
    assert "4/5 80% [38%–96%]" in text.splitlines()[1]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["two-rooms", "nowhere.xml"], "nowhere.xml"),
        (["two-rooms", "two-rooms"], "problem 'two-rooms' is named twice"),
        (["two-rooms", str(HANOI3), "--pddl", "a.pddl", "--pddl", "b.pddl"], "one scene; 2 were given"),
        ([str(HANOI3), "--pddl", str(HANOI3)], "--pddl takes a domain and a problem file, got 1"),
    ],
)
def test_bad_problems_are_one_line_with_exit_2_and_nothing_written(
    physplan_cli: Callable[..., Result], tmp_path: Path, args: list[str], message: str
) -> None:
    out = tmp_path / "bench.log"
    result = physplan_cli("bench", *args, "--seeds", "1", "--budget", "50", "--out", str(out))
    assert result.exit_code == 2, result.output
    assert message in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert list(tmp_path.iterdir()) == []


def test_a_problems_file_names_each_problem_with_its_files_and_settings(tmp_path: Path) -> None:
    from physplan.pipeline.bench import Problem, read_problems

    listing = tmp_path / "problems.toml"
    listing.write_text(
        '[[problem]]\nscenario = "two-rooms"\n\n'
        '[[problem]]\nscenario = "scenes/bw.xml"\npddl = ["d.pddl", "p.pddl"]\nmeshes = "m"\n'
        'set = ["panda.x=0", "panda.yaw=0"]\n'
    )
    assert read_problems(listing) == [
        Problem("two-rooms"),
        Problem(
            tmp_path / "scenes" / "bw.xml",
            pddl=(tmp_path / "d.pddl", tmp_path / "p.pddl"),
            meshes=tmp_path / "m",
            overrides=("panda.x=0", "panda.yaw=0"),
        ),
    ]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("scenario = 'two-rooms'", "expected [[problem]] tables"),
        ("[[problem]]\nscene = 'two-rooms'", "problem 1: unknown key 'scene'"),
        ("[[problem]]\nscenario = 'two-rooms'\n[[problem]]\npddl = []", "problem 2: no scenario"),
        ("[[problem]]\nscenario = 'a.xml'\npddl = ['d.pddl']", "problem 1: pddl: expected a domain and a problem"),
        ("[[problem]]\nscenario = 'two-rooms'\nset = 'box_c.mass=1'", "problem 1: set: expected a list"),
        ("[[problem", "not a TOML problems file"),
    ],
)
def test_a_bad_problems_file_is_one_line_naming_it(
    physplan_cli: Callable[..., Result], tmp_path: Path, text: str, message: str
) -> None:
    listing = tmp_path / "problems.toml"
    listing.write_text(text)
    result = physplan_cli("bench", "--problems", str(listing), "--seeds", "1", "--out", str(tmp_path / "b.log"))
    assert result.exit_code == 2, result.output
    assert f"{listing}: " in result.stderr
    assert message in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["problems.toml"]


def test_set_and_a_problems_file_reach_the_runs(physplan_cli: Callable[..., Result], tmp_path: Path) -> None:
    listing = tmp_path / "problems.toml"
    listing.write_text('[[problem]]\nscenario = "balanced-rooms"\nset = ["box_c.mass=1.0"]\n')
    out = tmp_path / "b.log"
    args = ["two-rooms", "--set", "box_c.mass=1.0", "--problems", str(listing), "--seeds", "1", "--budget", "2000"]
    result = physplan_cli("bench", *args, "--out", str(out))
    assert result.exit_code == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[1].startswith("two-rooms ")
    assert lines[2].startswith("balanced-rooms ")
    # plan 1 pushes box C: its α is that of the run with the light box, not the one without
    light = physplan.run("two-rooms", seed=1, budget=2000, overrides=["box_c.mass=1.0"]).ranking.score(1)
    heavy = physplan.run("two-rooms", seed=1, budget=2000).ranking.score(1)
    assert light is not None
    assert heavy is not None
    assert light != heavy
    log = out.read_text()
    two_rooms = log[log.index("\ntwo-rooms:track+pymunk\n") : log.index("\nbalanced-rooms:")]
    assert f"; {light!r}; " in two_rooms
    assert f"; {heavy!r}; " not in two_rooms
    result = physplan_cli(
        "bench", "two-rooms", "--set", "box_z.mass=1", "--seeds", "1", "--out", str(tmp_path / "c.log")
    )
    assert result.exit_code == 2
    assert "box_z" in result.stderr
