"""Benchmarks in OMPL's format: physplan runs as an OMPL benchmark log, and its database for Planner Arena.

One benchmark is one *experiment* (a scenario); each motion planner × physics
engine is one *planner configuration*; each seed is one *run* of
:func:`physplan.run`. A run's properties are what :func:`run_measures` reads
from its :class:`~physplan.Report` (time, solved, propagations, the chosen
plan's costs and α, every plan's α, the chosen plan). The log is the text
format OMPL's ``ompl::tools::Benchmark`` writes, so OMPL's own
``ompl_benchmark_statistics`` (shipped by the ``ompl`` wheel) turns it into
the SQLite database that Planner Arena (plannerarena.org) reads, with the
tables ``experiments``, ``plannerConfigs``, ``runs``, ``progress`` and ``enums``.

Files are written atomically (a temporary file in the same folder, then a
rename): an interrupted benchmark leaves the previous files as they were.
"""

from __future__ import annotations

import math
import platform
import socket
import subprocess
import sys
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path

from physplan.errors import PhysplanError, PlanningError
from physplan.files import check_outputs, write_atomically
from physplan.knowledge.load import load_scenario
from physplan.models import Report, Scenario
from physplan.pipeline.run import run
from physplan.plugin.lookup import select
from physplan.printable import printable
from physplan.work_limits import work_limit

__all__ = [
    "Benchmark",
    "Measure",
    "PlannerConfig",
    "check_output_paths",
    "convert_to_database",
    "log_text",
    "parse_names",
    "parse_seeds",
    "run_benchmark",
    "run_measures",
    "write_log",
]


@dataclass(frozen=True)
class Measure:
    """One run property: its name (words, no ``;``), its SQL type, its value (None: unknown or infinite)."""

    name: str
    type: str
    value: float | int | bool | str | None


def run_measures(report: Report) -> list[Measure]:
    """The numbers a benchmark records for one run: everything it knows comes from here.

    ``time`` is the run's wall time [s]; ``solved`` whether a feasible plan was
    chosen; ``propagations`` the propagator calls of every action of every
    plan; then, for the chosen plan, one ``NAME cost`` per component the cost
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
    measures = [
        Measure("time", "REAL", dict(report.timings).get("total", math.nan)),
        Measure("solved", "BOOLEAN", best is not None),
        Measure(
            "propagations",
            "INTEGER",
            sum(outcome.propagations for ev in report.evaluations for outcome in ev.outcomes),
        ),
        Measure("plans", "INTEGER", len(report.evaluations)),
        Measure("feasible plans", "INTEGER", sum(1 for ev in report.evaluations if ev.feasible)),
        *costs,
        Measure("chosen plan", "INTEGER", None if best is None else best.plan_id),
        Measure("chosen actions", "VARCHAR(2048)", "" if best is None else str(best.plan)),
    ]
    if score is not None:
        measures.insert(len(costs) + 5, Measure(score, "REAL", None if best is None else best.score))
        measures += [Measure(f"plan {ev.plan_id} {score}", "REAL", ev.score) for ev in report.evaluations]
    return measures


@dataclass
class PlannerConfig:
    """One motion planner × physics engine, with a row of measures per seed."""

    motion: str
    physics: str
    settings: dict[str, str] = field(default_factory=dict)
    runs: list[list[Measure]] = field(default_factory=list)

    @property
    def name(self) -> str:
        """The configuration's name in the log and the database (``kpiece1+pymunk``)."""
        return f"{self.motion}+{self.physics}"


@dataclass
class Benchmark:
    """One experiment: a scenario, its seeds and every configuration's runs."""

    scenario: str
    seeds: tuple[int, ...]
    properties: dict[str, str]
    configs: list[PlannerConfig]
    started: datetime
    total_time: float = 0.0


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
    if not motion or not physics:
        raise PlanningError("name at least one motion planner and one physics engine")
    versions = {}
    for name in physics:
        versions[f"physics {name}"] = select("propagator", name).version
    for name in motion:
        planner = select("motion", name)  # an unavailable one (OMPL bindings without SST) fails here
        planner.create()
        versions[f"motion {name}"] = planner.version
    return versions


def run_benchmark(
    scenario: Scenario | str | Path,
    *,
    motion: Sequence[str],
    physics: Sequence[str],
    seeds: Sequence[int],
    budget: int | None = None,
    mu: float | None = None,
    planner: str | None = None,
    cost: str | None = None,
    progress: Callable[[int, int, str], None] | None = None,
) -> Benchmark:
    """Run ``physplan.run`` for every motion planner × physics engine × seed.

    :param progress: ``progress(done, total, what)`` after each run.
    :raises ComponentNotFound: for an unknown component, before any run.
    :raises NotAvailableError: for a motion planner the installed bindings cannot build, before any run.
    :raises PlanningError: for bad options or a scenario without any plan.
    """
    if not seeds or any(s < 1 for s in seeds):
        raise PlanningError(f"seeds must be integers ≥ 1, got {list(seeds)}")
    versions = _check_components(motion, physics)
    loaded = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    from physplan._version import __version__

    properties = {
        "scenario": loaded.id,
        "physplan version": __version__,
        "mu": "default" if mu is None else repr(mu),
        "budget": "default" if budget is None else str(budget),
        "task planner": planner or "default",
        "cost model": cost or "default",
    }
    started = datetime.now(timezone.utc)  # noqa: UP017  (the log's date, in UTC)
    clock = time.perf_counter()
    configs = []
    total = len(motion) * len(physics) * len(seeds)
    done = 0
    for motion_name in motion:
        for physics_name in physics:
            config = PlannerConfig(
                motion=motion_name,
                physics=physics_name,
                settings={
                    "motion planner": motion_name,
                    "physics engine": physics_name,
                    "motion version": versions[f"motion {motion_name}"],
                    "physics version": versions[f"physics {physics_name}"],
                },
            )
            for seed in seeds:
                report = run(
                    loaded, physics=physics_name, motion=motion_name, seed=seed, budget=budget, mu=mu,
                    planner=planner, cost=cost,
                )  # fmt: skip
                config.runs.append([Measure("seed", "INTEGER", seed), *run_measures(report)])
                done += 1
                if progress is not None:
                    progress(done, total, f"{config.name} seed {seed}")
            configs.append(config)
    return Benchmark(
        scenario=loaded.id,
        seeds=tuple(seeds),
        properties=properties,
        configs=configs,
        started=started,
        total_time=time.perf_counter() - clock,
    )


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
