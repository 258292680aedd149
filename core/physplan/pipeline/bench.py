"""Benchmarks in OMPL's format: physplan runs as an OMPL benchmark log, and its database for Planner Arena.

One benchmark is one *experiment*: a set of problems (scenarios: bundled
names, scenario files, TAMP benchmark scenes with their PDDL files); each
problem × motion planner × physics engine is one *planner configuration*
(``hanoi3:rrtconnect+pybullet``; with one problem just ``rrtconnect+pybullet``),
so Planner Arena plots the problems side by side; each seed is one *run* of
:func:`physplan.run`. A run's properties are what :func:`run_measures` reads
from its :class:`~physplan.Report` (time and its split into task planning,
motion planning and physics, solved, propagations, motion-planner calls, the
chosen plan's length, costs and α, every plan's α, the chosen plan), and
:func:`summarise` turns them into one row per configuration: the success rate
with its 95 % Wilson interval and the means the TAMP literature compares
(:func:`summary_text` prints them). The log is the text
format OMPL's ``ompl::tools::Benchmark`` writes, so OMPL's own
``ompl_benchmark_statistics`` (shipped by the ``ompl`` wheel) turns it into
the SQLite database that Planner Arena (plannerarena.org) reads, with the
tables ``experiments``, ``plannerConfigs``, ``runs``, ``progress`` and ``enums``.

Files are written atomically (a temporary file in the same folder, then a
rename): an interrupted benchmark leaves the previous files as they were.
"""

from __future__ import annotations

import dataclasses
import json
import math
import platform
import socket
import subprocess
import sys
import time
import tomllib
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path

from physplan.errors import ComponentError, PhysicsError, PhysplanError, PlanningError
from physplan.files import check_outputs, write_atomically
from physplan.knowledge.load import load_scenario
from physplan.models import ActionStatus, Report, Scenario
from physplan.pipeline.intervals import wilson_interval
from physplan.pipeline.run import run
from physplan.plugin.lookup import select
from physplan.printable import printable
from physplan.work_limits import work_limit

__all__ = [
    "Benchmark",
    "ConfigSummary",
    "Measure",
    "PlannerConfig",
    "Problem",
    "check_output_paths",
    "convert_to_database",
    "errors",
    "log_text",
    "motion_planner_calls",
    "parse_names",
    "parse_seeds",
    "read_problems",
    "run_benchmark",
    "run_measures",
    "summarise",
    "summary_json",
    "summary_text",
    "time_split",
    "write_log",
    "write_summary",
]


@dataclass(frozen=True)
class Measure:
    """One run property: its name (words, no ``;``), its SQL type, its value (None: unknown or infinite)."""

    name: str
    type: str
    value: float | int | bool | str | None


def time_split(report: Report) -> tuple[float, float, float, float]:
    """``(total, task planning, motion planning, physics)`` wall times [s] of a run, from its ``timings``.

    Motion planning is the playing-out stage's time less the physics in it
    (the time spent inside the propagator's calls, ``timings["physics"]``);
    the three parts never add up to more than the total (setup, reading the
    scenario and pricing are the rest). A run whose task planner found no plan
    has no motion planning nor physics (0).
    """
    timings = dict(report.timings)
    total = timings.get("total", math.nan)
    task = timings.get("task planning", 0.0)
    playing = timings.get("motion planning", 0.0)
    physics = min(timings.get("physics", 0.0), playing)  # with workers, physics is summed over them
    return total, task, playing - physics, physics


def motion_planner_calls(report: Report) -> int:
    """How many times the core called the motion planner in the run: once per distinct action prefix it played.

    Plans that share a prefix share its play-out, so it counts once; skipped
    actions, actions without motion and actions their kind decided without
    planning (``too-heavy``) count none.
    """
    called: set[tuple[str, ...]] = set()
    for ev in report.evaluations:
        prefix: tuple[str, ...] = ()
        for outcome in ev.outcomes:
            prefix = (*prefix, str(outcome.action))
            if outcome.planner_called and outcome.status is not ActionStatus.SKIPPED:
                called.add(prefix)
    return len(called)


def run_measures(report: Report) -> list[Measure]:
    """The numbers a benchmark records for one run: everything it knows comes from here.

    ``time`` is the run's wall time [s], split (:func:`time_split`) into
    ``task planning time``, ``motion planning time`` and ``physics time``;
    ``solved`` whether a feasible plan was chosen; ``propagations`` the
    propagator calls of every action of every plan; ``motion planner calls``
    (:func:`motion_planner_calls`); ``plan length`` the chosen plan's number of
    actions; then, for the chosen plan, one ``NAME cost`` per component the cost
    model declares (the paper's: ``move cost`` [N·m·s], ``push cost`` [J/s])
    and its score under the score's name (the paper's ``alpha``); ``plan N
    alpha`` each plan's score (empty when infeasible); ``chosen plan`` its id
    and ``chosen actions`` its actions.
    """
    best = report.best
    score = report.cost.score.name if report.cost.score is not None else None
    costs = [
        Measure(f"{component.name} cost", "REAL", None if best is None else best.total(component.name))
        for component in report.cost.components
    ]
    total, task, motion, physics = time_split(report)
    measures = [
        Measure("time", "REAL", total),
        Measure("task planning time", "REAL", task),
        Measure("motion planning time", "REAL", motion),
        Measure("physics time", "REAL", physics),
        Measure("solved", "BOOLEAN", best is not None),
        Measure(
            "propagations",
            "INTEGER",
            sum(outcome.propagations for ev in report.evaluations for outcome in ev.outcomes),
        ),
        Measure("motion planner calls", "INTEGER", motion_planner_calls(report)),
        Measure("plans", "INTEGER", len(report.evaluations)),
        Measure("feasible plans", "INTEGER", sum(1 for ev in report.evaluations if ev.feasible)),
        Measure("plan length", "INTEGER", None if best is None else len(best.plan.actions)),
        *costs,
        Measure("chosen plan", "INTEGER", None if best is None else best.plan_id),
        Measure("chosen actions", "VARCHAR(2048)", "" if best is None else str(best.plan)),
    ]
    if score is not None:
        measures.insert(len(costs) + 10, Measure(score, "REAL", None if best is None else best.score))
        measures += [Measure(f"plan {ev.plan_id} {score}", "REAL", ev.score) for ev in report.evaluations]
    return measures


@dataclass(frozen=True)
class Problem:
    """One problem of a benchmark: a scenario (bundled name or file), with the task files of a scene that has them.

    :param scenario: ``"two-rooms"``, a scenario file, or a TAMP benchmark scene
        (``hanoi3.xml``; its PDDL files are found beside it as ``physplan run`` finds them).
    :param pddl: the PDDL domain and problem files of a scene, when not laid out beside it.
    :param meshes: the folder of the scene's meshes, when not where its knowledge source looks.
    :param overrides: what-if changes applied when it is read (``"panda.x=0"``: a base pose given).
    """

    scenario: str | Path
    pddl: tuple[str | Path, str | Path] | tuple[()] = ()
    meshes: str | Path | None = None
    overrides: tuple[str, ...] = ()


@dataclass
class PlannerConfig:
    """One problem × motion planner × physics engine, with a row of measures per seed."""

    motion: str
    physics: str
    settings: dict[str, str] = field(default_factory=dict)
    runs: list[list[Measure]] = field(default_factory=list)
    problem: str = ""
    """The problem's scenario id; '' in a benchmark of one problem (the experiment names it)."""
    score: str | None = None
    """The name of the cost model's score (the paper's ``alpha``), once a run has been made."""
    costs: tuple[str, ...] = ()
    """The runs' cost measures (``move cost``, ...), once a run has been made."""
    named: bool = False
    """Whether the components, score and costs have been filled in from a run's report."""

    @property
    def name(self) -> str:
        """The configuration's name in the log and the database (``kpiece1+pymunk``, ``hanoi3:rrtconnect+pybullet``)."""
        planners = f"{self.motion}+{self.physics}"
        return f"{self.problem}:{planners}" if self.problem else planners


@dataclass
class Benchmark:
    """One experiment: its problems, its seeds and every configuration's runs.

    ``scenario`` is the experiment's name: the problems' scenario ids, comma-separated (``two-rooms,hanoi3``).
    """

    scenario: str
    seeds: tuple[int, ...]
    properties: dict[str, str]
    configs: list[PlannerConfig]
    started: datetime
    total_time: float = 0.0
    problems: tuple[str, ...] = ()


def parse_seeds(text: str) -> tuple[int, ...]:
    """``"1-20"``, ``"3"``, ``"1,4,9"`` or ``"1-3,10-12"`` → the seeds in order, each once.

    :raises ValueError: naming the bad part (seeds are integers ≥ 1; a range goes up).
    """
    seeds: dict[int, None] = {}
    for part in text.split(","):
        piece = part.strip()
        low, sep, high = piece.partition("-")
        try:
            first = int(low)
            last = int(high) if sep else first
        except ValueError:
            raise ValueError(f"{piece!r} is not a seed or a range like 1-20") from None
        if first < 1 or last < 1:
            raise ValueError(f"{piece!r}: seeds are integers ≥ 1 (OMPL rejects 0)")
        if last < first:
            raise ValueError(f"{piece!r}: a range goes from the lower seed to the higher")
        # A typo such as 1-2000000 would run for days: one run per seed at least, within the documented limit.
        work_limit("runs").check(last - first + 1 + len(seeds), f"--seeds {text}")
        seeds.update(dict.fromkeys(range(first, last + 1)))
    if not seeds:
        raise ValueError(f"{text!r} names no seed")
    return tuple(seeds)


def parse_names(text: str) -> tuple[str, ...]:
    """``"kpiece1,rrt"`` → ``("kpiece1", "rrt")`` (blanks dropped, each once)."""
    return tuple(dict.fromkeys(n.strip() for n in text.split(",") if n.strip()))


def check_output_paths(out: Path, database: Path | None, *, inputs: Iterable[Path] = (), force: bool = False) -> None:
    """Refuse output paths that cannot be written, before any work (:func:`physplan.files.check_outputs`).

    :raises PhysplanError: when a folder is missing or not writable, a path is
        a directory, a symbolic link, an input file or the other output, or a
        file exists and ``force`` is false.
    """
    targets = check_outputs([(out, "benchmark log"), (database, "database")], inputs=inputs)
    for target in targets:
        if target is not None and target.exists() and not force:
            raise PhysplanError(f"{target}: already exists; use --force to overwrite")


def _check_components(motion: Sequence[str], physics: Sequence[str]) -> dict[str, str]:
    """Look every component up and build each motion planner once; their versions by name."""
    versions = {}
    for name in physics:
        versions[f"physics {name}"] = select("propagator", name).version
    for name in motion:
        planner = select("motion", name)  # an unavailable one (OMPL bindings without SST) fails here
        planner.create()
        versions[f"motion {name}"] = planner.version
    return versions


def _failed_run(seed: int, seconds: float, error: PhysplanError) -> list[Measure]:
    """The measures of a run that ended in ``error``: unsolved, its wall time, the error's message."""
    message = " ".join(str(error).replace(";", ",").split())
    return [
        Measure("seed", "INTEGER", seed),
        Measure("time", "REAL", seconds),
        Measure("solved", "BOOLEAN", False),
        Measure("error", "VARCHAR(2048)", message),
    ]


def _name_config(config: PlannerConfig, report: Report, problem: str, versions: dict[str, str]) -> None:
    """Fill ``config`` in from its first run: the components the run used (a default is each problem's own)."""
    used = dict(report.components)
    config.motion = used["motion"].name if "motion" in used else config.motion
    config.physics = used["physics"].name if "physics" in used else config.physics
    config.settings = {
        "problem": problem,
        "motion planner": config.motion,
        "physics engine": config.physics,
        "motion version": versions.get(f"motion {config.motion}", used["motion"].version if "motion" in used else ""),
        "physics version": versions.get(
            f"physics {config.physics}", used["physics"].version if "physics" in used else ""
        ),
    }
    config.score = report.cost.score.name if report.cost.score is not None else None
    config.costs = tuple(f"{component.name} cost" for component in report.cost.components)
    config.named = True


PROBLEM_KEYS = ("scenario", "pddl", "meshes", "set")
"""The keys of a ``[[problem]]`` table of a problems file."""


def read_problems(path: str | Path) -> list[Problem]:
    """The problems of a TOML problems file: one ``[[problem]]`` table each.

    ::

        [[problem]]
        scenario = "problem2/blocksworld_xml/blocksworldC.xml"   # a file (from this file's folder) or a name
        pddl = ["problem2/blocksworld.pddl", "problem2/blocksworld_pb_C.pddl"]   # optional
        meshes = "problem2/blocksworld_meshes"                                   # optional
        set = ["panda.x=0", "panda.y=0", "panda.z=-0.5", "panda.yaw=0"]          # optional

    :raises PhysplanError: naming the file and the table, for a file that
        cannot be read or is not TOML, no problem, an unknown key or a malformed value.
    """
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise PhysplanError(f"{path}: cannot read the problems file: {exc.strerror or exc}") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise PhysplanError(f"{path}: not a TOML problems file: {exc}") from None
    unknown = [key for key in data if key != "problem"]
    tables = data.get("problem")
    if unknown or not isinstance(tables, list) or not tables:
        raise PhysplanError(f"{path}: expected [[problem]] tables (keys: {', '.join(PROBLEM_KEYS)})")
    folder = path.parent

    def file(value: object, where: str) -> Path:
        if not isinstance(value, str) or not value:
            raise PhysplanError(f"{path}: {where}: expected a file name, got {value!r}")
        given = Path(value)
        return given if given.is_absolute() else folder / given

    problems = []
    for number, table in enumerate(tables, start=1):
        where = f"problem {number}"
        if not isinstance(table, dict):
            raise PhysplanError(f"{path}: {where}: expected a table")
        extra = [key for key in table if key not in PROBLEM_KEYS]
        if extra:
            raise PhysplanError(f"{path}: {where}: unknown key {extra[0]!r}; keys: {', '.join(PROBLEM_KEYS)}")
        if "scenario" not in table:
            raise PhysplanError(f"{path}: {where}: no scenario")
        name = table["scenario"]
        if not isinstance(name, str) or not name:
            raise PhysplanError(f"{path}: {where}: scenario: expected a name or a file, got {name!r}")
        bundled = "/" not in name and not Path(name).suffix
        scenario: str | Path = name if bundled else file(name, f"{where}: scenario")
        pddl = table.get("pddl", [])
        if not isinstance(pddl, list) or len(pddl) not in (0, 2):
            raise PhysplanError(f"{path}: {where}: pddl: expected a domain and a problem file, got {pddl!r}")
        files = tuple(file(item, f"{where}: pddl") for item in pddl)
        settings = table.get("set", [])
        if not isinstance(settings, list) or not all(isinstance(item, str) for item in settings):
            raise PhysplanError(f'{path}: {where}: set: expected a list like ["panda.x=0"], got {settings!r}')
        problems.append(
            Problem(
                scenario,
                pddl=(files[0], files[1]) if files else (),
                meshes=file(table["meshes"], f"{where}: meshes") if "meshes" in table else None,
                overrides=tuple(settings),
            )
        )
    return problems


ProblemLike = Scenario | str | Path | Problem
"""What names a benchmark problem: a loaded scenario, a bundled name, a scenario file or a :class:`Problem`."""


def _load(problem: ProblemLike) -> Scenario:
    if isinstance(problem, Scenario):
        return problem
    if isinstance(problem, Problem):
        return load_scenario(
            problem.scenario, pddl=problem.pddl, meshes=problem.meshes, overrides=list(problem.overrides) or None
        )
    return load_scenario(problem)


def run_benchmark(
    scenario: ProblemLike | Sequence[ProblemLike],
    *,
    motion: Sequence[str],
    physics: Sequence[str],
    seeds: Sequence[int],
    budget: int | None = None,
    mu: float | None = None,
    planner: str | None = None,
    cost: str | None = None,
    max_plans: int | None = None,
    progress: Callable[[int, int, str], None] | None = None,
    reports: Callable[[PlannerConfig, int, Report | PhysplanError], None] | None = None,
) -> Benchmark:
    """Run ``physplan.run`` for every problem × motion planner × physics engine × seed.

    :param scenario: one problem or several (each read once, before any run).
    :param max_plans: evaluate at most this many task plans per run (the first in the planner's order).
    :param progress: ``progress(done, total, what)`` after each run.
    :param reports: ``reports(config, seed, report)`` with each run's whole report (why a plan failed, ...),
        or the error that ended the run.

    A run that ends in a :class:`~physplan.errors.PhysicsError` (a world the
    engine refuses: the robot overlapping a body at its start) or a
    :class:`~physplan.errors.ComponentError` (a component that raised) is
    recorded as unsolved with the error's message (``error``) and its wall
    time, and the benchmark goes on; any other error (bad options, a planner
    that cannot play the problem's actions) ends it.
    :raises ComponentNotFound: for an unknown component, before any run.
    :raises NotAvailableError: for a motion planner the installed bindings cannot build, before any run.
    :raises ScenarioError: for a problem that cannot be read, before any run.
    :raises PlanningError: for bad options or two problems with the same scenario id.
    """
    if not seeds or any(s < 1 for s in seeds):
        raise PlanningError(f"seeds must be integers ≥ 1, got {list(seeds)}")
    given: list[ProblemLike] = (
        list(scenario) if isinstance(scenario, Sequence) and not isinstance(scenario, str) else [scenario]
    )
    if not given:
        raise PlanningError("name at least one problem")
    versions = _check_components(motion, physics)
    problems = [_load(problem) for problem in given]
    ids = [loaded.id for loaded in problems]
    twice = sorted({i for i in ids if ids.count(i) > 1})
    if twice:
        raise PlanningError(f"problem {twice[0]!r} is named twice; each problem runs once per configuration")
    several = len(problems) > 1
    from physplan._version import __version__

    properties = {
        "scenario": ", ".join(ids),
        "physplan version": __version__,
        "mu": "default" if mu is None else repr(mu),
        "budget": "default" if budget is None else str(budget),
        "task planner": planner or "default",
        "cost model": cost or "default",
        "max plans": "all" if max_plans is None else str(max_plans),
    }
    started = datetime.now(timezone.utc)  # noqa: UP017  (the log's date, in UTC)
    clock = time.perf_counter()
    configs = []
    motions: Sequence[str | None] = motion or (None,)
    engines: Sequence[str | None] = physics or (None,)
    total = len(problems) * len(motions) * len(engines) * len(seeds)
    done = 0
    for loaded in problems:
        for motion_name in motions:
            for physics_name in engines:
                config = PlannerConfig(
                    motion=motion_name or "default",
                    physics=physics_name or "default",
                    settings={"problem": loaded.id},
                    problem=loaded.id if several else "",
                )
                for seed in seeds:
                    began = time.perf_counter()
                    try:
                        report = run(
                            loaded, physics=physics_name, motion=motion_name, seed=seed, budget=budget, mu=mu,
                            planner=planner, cost=cost, max_plans=max_plans,
                        )  # fmt: skip
                    except (PhysicsError, ComponentError) as exc:
                        config.runs.append(_failed_run(seed, time.perf_counter() - began, exc))
                        if reports is not None:
                            reports(config, seed, exc)
                    else:
                        if not config.named:
                            _name_config(config, report, loaded.id, versions)
                        config.runs.append([Measure("seed", "INTEGER", seed), *run_measures(report)])
                        if reports is not None:
                            reports(config, seed, report)
                    done += 1
                    if progress is not None:
                        progress(done, total, f"{config.name} seed {seed}")
                configs.append(config)
    return Benchmark(
        scenario=",".join(ids),  # one word: ompl_benchmark_statistics reads the name's last word
        seeds=tuple(seeds),
        properties=properties,
        configs=configs,
        started=started,
        total_time=time.perf_counter() - clock,
        problems=tuple(ids),
    )


def errors(benchmark: Benchmark) -> list[tuple[PlannerConfig, int, str]]:
    """(configuration, seed, message) of every run that ended in an error, in the benchmark's order."""
    found = []
    for config in benchmark.configs:
        for row in config.runs:
            values = {m.name: m.value for m in row}
            if values.get("error"):
                found.append((config, int(values["seed"] or 0), str(values["error"])))
    return found


@dataclass(frozen=True)
class ConfigSummary:
    """One configuration's runs in the figures TAMP papers compare.

    Times [s] and motion-planner calls are means over every run (the split and
    the calls over the runs that ended without an error: None when none did);
    plan length, score and costs are means over the solved runs (None when none was solved).
    ``rate`` is ``solved / runs`` with its 95 % Wilson interval ``(low, high)``.
    """

    problem: str
    config: str
    runs: int
    solved: int
    low: float
    high: float
    time: float
    task_planning: float | None
    motion_planning: float | None
    physics: float | None
    motion_calls: float | None
    plan_length: float | None
    score_name: str | None
    score: float | None
    costs: tuple[tuple[str, float | None], ...]

    @property
    def rate(self) -> float:
        """The share of solved runs."""
        return self.solved / self.runs if self.runs else 0.0


def _mean(values: Iterable[float | int | bool | str | None]) -> float | None:
    numbers = [float(v) for v in values if isinstance(v, (int, float)) and not isinstance(v, bool)]
    return sum(numbers) / len(numbers) if numbers else None


def summarise(benchmark: Benchmark) -> list[ConfigSummary]:
    """One :class:`ConfigSummary` per configuration, in the benchmark's order."""
    rows = []
    for config in benchmark.configs:
        runs = [{m.name: m.value for m in row} for row in config.runs]
        won = [r for r in runs if r.get("solved") is True]
        interval = wilson_interval(len(won), len(runs)) or (0.0, 1.0)
        rows.append(
            ConfigSummary(
                problem=config.settings.get("problem", config.problem or benchmark.scenario),
                config=f"{config.motion}+{config.physics}",
                runs=len(runs),
                solved=len(won),
                low=interval[0],
                high=interval[1],
                time=_mean(r.get("time") for r in runs) or 0.0,
                task_planning=_mean(r.get("task planning time") for r in runs),
                motion_planning=_mean(r.get("motion planning time") for r in runs),
                physics=_mean(r.get("physics time") for r in runs),
                motion_calls=_mean(r.get("motion planner calls") for r in runs),
                plan_length=_mean(r.get("plan length") for r in won),
                score_name=config.score,
                score=None if config.score is None else _mean(r.get(config.score) for r in won),
                costs=tuple((n, _mean(r.get(n) for r in won)) for n in config.costs),
            )
        )
    return rows


def _seconds(value: float) -> str:
    return f"{value:.2f}" if value < 100 else f"{value:.0f}"


def _figure(value: float | None) -> str:
    return "–" if value is None else f"{value:.4g}"


def summary_text(rows: Sequence[ConfigSummary]) -> str:
    """The summary as a plain-text table, one line per configuration (what ``physplan bench`` prints).

    Columns: problem, configuration, solved runs of all with the success rate
    and its 95 % Wilson interval, then means over all runs of the time [s],
    its task planning, motion planning and physics parts [s] and the
    motion-planner calls, then means over the solved runs of the plan length
    [actions], the score and each cost component.
    """
    costs = list(dict.fromkeys(name for row in rows for name, _ in row.costs))
    scores = list(dict.fromkeys(row.score_name for row in rows if row.score_name is not None))
    head = ["problem", "config", "solved [95 % CI]", "time s", "task s", "motion s", "physics s", "MP calls", "length"]
    head += scores + costs
    body = []
    for row in rows:
        line = [
            row.problem,
            row.config,
            f"{row.solved}/{row.runs} {row.rate:.0%} [{row.low:.0%}–{row.high:.0%}]",
            _seconds(row.time),
            "–" if row.task_planning is None else _seconds(row.task_planning),
            "–" if row.motion_planning is None else _seconds(row.motion_planning),
            "–" if row.physics is None else _seconds(row.physics),
            "–" if row.motion_calls is None else f"{row.motion_calls:.1f}",
            _figure(row.plan_length),
        ]
        line += [_figure(row.score) if row.score_name == s else "" for s in scores]
        by_name = dict(row.costs)
        line += [_figure(by_name.get(c)) for c in costs]
        body.append(line)
    widths = [max(len(cell) for cell in column) for column in zip(head, *body, strict=True)]

    def aligned(line: list[str]) -> str:
        cells = (c.ljust(w) if i < 2 else c.rjust(w) for i, (c, w) in enumerate(zip(line, widths, strict=True)))
        return "  ".join(cells).rstrip()

    return "".join(f"{aligned(line)}\n" for line in [head, *body])


def _value(measure: Measure) -> str:
    value = measure.value
    if value is None:
        return ""
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, float):
        return "inf" if math.isinf(value) else repr(value)
    # ';' separates a run's values: one inside a value (an object's name) is written as its escape.
    return printable(str(value)).replace(";", "\\x3b")


def _columns(config: PlannerConfig) -> list[tuple[str, str]]:
    """Every property any run of ``config`` has, in first-seen order."""
    found: dict[str, str] = {}
    for row in config.runs:
        for measure in row:
            found.setdefault(measure.name, measure.type)
    return list(found.items())


def _cpu() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text(encoding="utf-8").splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def log_text(benchmark: Benchmark) -> str:
    """The benchmark as an OMPL benchmark log (the format of ``ompl::tools::Benchmark::saveResultsToStream``)."""
    from physplan._version import __version__

    lines = [
        f"physplan version {__version__}",
        f"Experiment {benchmark.scenario}",
        f"{len(benchmark.properties)} experiment properties",
    ]
    lines += [f"{name} VARCHAR(256) = {value}" for name, value in benchmark.properties.items()]
    lines += [
        f"Running on {socket.gethostname() or 'localhost'}",
        f"Starting at {benchmark.started.strftime('%Y-%m-%d %H:%M:%S')}",
        "<<<|",
        f"physplan bench {benchmark.scenario}: seeds {' '.join(map(str, benchmark.seeds))}; "
        + ", ".join(f"{k} {v}" for k, v in benchmark.properties.items()),
        "|>>>",
        "<<<|",
        _cpu(),
        "|>>>",
        f"{benchmark.seeds[0]} is the random seed",
        "0 seconds per run",  # runs are bounded by a propagation budget, not by time
        "0 MB per run",
        f"{len(benchmark.seeds)} runs per planner",
        f"{benchmark.total_time!r} seconds spent to collect the data",
        "0 enum types",
        f"{len(benchmark.configs)} planners",
    ]
    for config in benchmark.configs:
        columns = _columns(config)
        lines.append(config.name)
        lines.append(f"{len(config.settings)} common properties")
        lines += [f"{name} = {value}" for name, value in config.settings.items()]
        lines.append(f"{len(columns)} properties for each run")
        lines += [f"{name} {kind}" for name, kind in columns]
        lines.append(f"{len(config.runs)} runs")
        for row in config.runs:
            by_name = {m.name: m for m in row}
            values = [_value(by_name[name]) if name in by_name else "" for name, _ in columns]
            lines.append("".join(f"{v}; " for v in values))
        lines.append(".")
    # One record per line: a line break or a control character in a name (a scenario's file name) is escaped.
    return "\n".join(printable(line) for line in lines) + "\n"


def write_log(benchmark: Benchmark, path: Path) -> Path:
    """Write the OMPL benchmark log atomically.

    :raises PhysplanError: when the file cannot be written.
    """
    text = log_text(benchmark)

    write_atomically(path, text)
    return path


def convert_to_database(log: Path, database: Path) -> Path:
    """Turn an OMPL benchmark log into Planner Arena's SQLite database with OMPL's ``ompl_benchmark_statistics``.

    The command is run from the ``ompl`` package this Python has (``python -m
    ompl.ompl_benchmark_statistics``), writing a temporary database that then
    replaces ``database``.

    :raises PhysplanError: when the command fails (its last line of output is quoted).
    """

    def convert(temporary: Path) -> None:
        temporary.unlink()  # the command refuses to overwrite without --append; it creates the file
        command = [sys.executable, "-m", "ompl.ompl_benchmark_statistics", "-d", str(temporary), str(log)]
        done = subprocess.run(command, capture_output=True, text=True, check=False)
        if done.returncode != 0 or not temporary.exists():
            lines = (done.stderr or done.stdout).strip().splitlines()
            last = lines[-1] if lines else "no output"
            raise PhysplanError(f"{log}: ompl_benchmark_statistics failed (exit {done.returncode}): {last}")

    write_atomically(database, convert)
    return database


def summary_json(rows: Sequence[ConfigSummary]) -> str:
    """The summary rows as JSON: a list of objects with :class:`ConfigSummary`'s fields and ``rate``."""
    data = []
    for row in rows:
        item = dataclasses.asdict(row)
        item["costs"] = dict(row.costs)
        item["rate"] = row.rate
        data.append(item)
    return json.dumps(data, indent=2, ensure_ascii=False) + "\n"


def write_summary(rows: Sequence[ConfigSummary], path: Path) -> Path:
    """Write :func:`summary_json` atomically.

    :raises PhysplanError: when the file cannot be written.
    """
    write_atomically(path, summary_json(rows))  # an OutputError names the file and the reason
    return path
