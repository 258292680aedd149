"""The TAMP benchmark's problems in physics: ``physplan bench`` over seeds, the table TAMP papers compare.

Usage::

    .venv/bin/python benchmarks/tamp.py [--seeds 1-5] [--only hanoi3,blocksworldC] [--budget N] [--out DIR]
    .venv/bin/python benchmarks/tamp.py --large [--large-seeds 1-3] [--data DIR]

The problems are those of Lagriffoul et al., *Platform-Independent Benchmarks
for Task and Motion Planning* (RA-L 2018), as ``scenarios/tamp/`` bundles them:
Hanoi 3 (``hanoi3``), Blocksworld C (``blocksworldC``) and the non-monotonic
problem (``nonmono``), each over seeds 1–5. ``--large`` adds the next sizes up,
Hanoi 4 and Blocksworld D and E, over seeds 1–3: from ``--data DIR`` (a copy of
upstream's ``problems/tmp-benchmark-data`` folder) or, by default, from the
copies the tests keep (``tests/plugins/physplan_tamp/data/upstream``) laid out
with the bundled ones in a temporary folder, as upstream has them; their runs
play at most the first :data:`LARGE_PLANS` task plans unless ``--max-plans`` says otherwise.

Every run is ``physplan.run`` on the problem's scene with the default robot (the
Panda, fixed base) at the documented base pose (:data:`BASES`: given for the
Blocksworld, found by physplan's reach search for the others; printed once per problem),
the default components for a scene in space (pybullet, the arm's rrtconnect
planner) and the default budgets, in this process, one after the other. One line
per run as it ends: solved or not, its time, and for an unsolved run which plan
failed where. Then the summary of ``physplan bench`` (``summary_text``): per
problem the solved runs with the success rate and its 95 % Wilson interval, the
mean time [s] split into task planning, motion planning and physics (the time
spent inside the simulator's calls), the mean motion-planner calls, and over
the solved runs the plan length, α and the cost components. ``--out DIR`` also
writes the OMPL benchmark log ``tamp.log`` and Planner Arena's ``tamp.db``.

Stopped by ``timeout`` (SIGTERM) or Ctrl-C, it prints the table of the runs
done so far and says so (a run cut short is not counted).
"""

from __future__ import annotations

import argparse
import math
import shutil
import signal
import sys
import tempfile
from datetime import datetime
from pathlib import Path

import physplan
from physplan.errors import PhysplanError
from physplan.models import ActionStatus, Report, Scene
from physplan.pipeline.bench import (
    Benchmark,
    PlannerConfig,
    Problem,
    convert_to_database,
    parse_seeds,
    run_benchmark,
    summarise,
    summary_text,
    write_log,
)

ROOT = Path(__file__).resolve().parents[1]
BUNDLED = ROOT / "scenarios" / "tamp"
UPSTREAM_COPIES = ROOT / "tests" / "plugins" / "physplan_tamp" / "data" / "upstream"
SMALL = ("hanoi3", "blocksworldC", "nonmono")
LARGE = ("hanoi4", "blocksworldD", "blocksworldE")
LARGE_PLANS = 3
"""The larger problems' runs play at most their first task plans (Blocksworld E has 483 at the default horizon)."""
BASES = {"blocksworld": ("panda.x=0.1", "panda.y=-0.05", "panda.z=-0.5", "panda.yaw=0")}
"""The documented base poses given per family of problems (docs/plugins/tamp.md, "Base poses"): the
Blocksworld's; the others stand where physplan's reach search puts the arm."""


def problem(name: str, scene: Path) -> Problem:
    """The benchmark problem ``name`` with its documented base pose, if one is given for its family."""
    family = name.rstrip("0123456789").rstrip("ABCDEFGHIJ")
    return Problem(scene, overrides=BASES.get(family, ()))


def scene_files(root: Path) -> dict[str, Path]:
    """Problem name (the XML file's stem) → its scene, for every benchmark scene under ``root``."""
    return {xml.stem: xml for xml in sorted(root.rglob("*.xml")) if xml.parent.name != "upstream"}


def upstream_layout(into: Path) -> Path:
    """The bundled problems and the tests' copies of the larger ones, laid out together as upstream has them."""
    for problem in ("problem1", "problem2", "problem4"):
        shutil.copytree(BUNDLED / problem, into / problem)
    for extra in UPSTREAM_COPIES.rglob("*"):
        if extra.is_file() and extra.parent != UPSTREAM_COPIES:
            target = into / extra.relative_to(UPSTREAM_COPIES)
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(extra, target)
    return into


def why(report: Report) -> str:
    """Why an unsolved run failed: the first plan's reason in full, and for every other plan which action
    failed and how (or the run's message)."""
    if report.message:
        return report.message
    reasons = dict(report.ranking.reasons)
    parts = []
    for evaluation in report.evaluations:
        plan = evaluation.plan_id
        failed = next(((k, o) for k, o in enumerate(evaluation.outcomes) if o.status is not ActionStatus.SOLVED), None)
        if not parts or failed is None:
            parts.append(f"plan {plan}: {reasons.get(plan, 'feasible')}")
        else:
            k, outcome = failed
            parts.append(f"plan {plan}: action {k + 1} of {len(evaluation.outcomes)} {outcome.action} {outcome.status}")
    return "; ".join(parts) if parts else "no plan"


def base_pose(report: Report) -> str:
    """Where the arm's base stood and how that was chosen (given in the file, or found by physplan's reach search)."""
    scene = report.world
    if not isinstance(scene, Scene):
        return "not a scene in space"
    arm = scene.robot
    base = arm.base
    where = f"({base.x:.3f}, {base.y:.3f}, {base.z:.3f}) m, yaw {math.degrees(base.yaw):.0f}°"
    return f"arm {arm.name}, base at {where}" + (f", {arm.base_source}" if arm.base_source else "")


class Stopped(Exception):
    """``timeout`` (SIGTERM) or Ctrl-C stopped the runs: ``table`` is the summary of the runs done."""

    def __init__(self, table: str, done: int) -> None:
        super().__init__(f"stopped after {done} runs")
        self.table = table
        self.done = done


def bench(
    problems: list[Problem],
    seeds: tuple[int, ...],
    *,
    budget: int | None = None,
    max_plans: int | None = None,
    out: Path | None = None,
) -> str:
    """Run ``problems`` over ``seeds``, print a line per run, and return the summary table.

    :raises Stopped: on SIGTERM or Ctrl-C, with the summary of the runs done by then.
    """
    seen: set[str] = set()
    configs: dict[int, PlannerConfig] = {}  # the benchmark's own configurations, as their runs come in

    def each(config: PlannerConfig, seed: int, report: Report | PhysplanError) -> None:
        configs.setdefault(id(config), config)
        problem = config.settings.get("problem", "")
        if isinstance(report, PhysplanError):
            print(f"  {problem} seed {seed}: error: {report}", flush=True)
            return
        if problem not in seen:
            seen.add(problem)
            print(f"{problem}: {base_pose(report)}", flush=True)
        total = dict(report.timings).get("total", 0.0)
        verdict = "solved" if report.best is not None else f"not solved: {why(report)}"
        print(f"  {problem} {config.motion}+{config.physics} seed {seed}: {total:.1f} s, {verdict}", flush=True)

    def stop(signum: int, frame: object) -> None:
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGTERM, stop)
    try:
        result = run_benchmark(
            problems, motion=(), physics=(), seeds=seeds, budget=budget, max_plans=max_plans, reports=each
        )
    except KeyboardInterrupt:
        done = [c for c in configs.values() if c.runs]
        partial = Benchmark(",".join(c.settings.get("problem", "") for c in done), seeds, {}, done, datetime.now())
        raise Stopped(summary_text(summarise(partial)) if done else "", sum(len(c.runs) for c in done)) from None
    finally:
        signal.signal(signal.SIGTERM, previous)
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        log = write_log(result, out / "tamp.log")
        (out / "tamp.db").unlink(missing_ok=True)
        convert_to_database(log, out / "tamp.db")
    return summary_text(summarise(result))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", default="1-5", help="seeds of the bundled problems (default 1-5)")
    parser.add_argument("--only", help="comma-separated problem names (hanoi3, blocksworldC, nonmono, hanoi4, ...)")
    parser.add_argument("--large", action="store_true", help="also Hanoi 4, Blocksworld D and E")
    parser.add_argument("--large-seeds", default="1-3", help="seeds of the larger problems (default 1-3)")
    parser.add_argument("--data", type=Path, help="upstream's tmp-benchmark-data folder (for --large)")
    parser.add_argument("--budget", type=int, help="propagation budget per action (default: the planner's)")
    parser.add_argument("--max-plans", type=int, help="evaluate at most N task plans per run")
    parser.add_argument("--out", type=Path, help="also write tamp.log and tamp.db (Planner Arena) here")
    args = parser.parse_args()
    only = set(args.only.split(",")) if args.only else None
    print(f"physplan {physplan.__version__}; TAMP benchmark, default robot and components", flush=True)
    tables = []
    with tempfile.TemporaryDirectory() as scratch:
        sets = [(SMALL, BUNDLED, parse_seeds(args.seeds))]
        if args.large:
            root = args.data if args.data is not None else upstream_layout(Path(scratch) / "tmp-benchmark-data")
            sets.append((LARGE, root, parse_seeds(args.large_seeds)))
        for names, root, seeds in sets:
            scenes = scene_files(root)
            wanted = [n for n in names if only is None or n in only]
            missing = [n for n in wanted if n not in scenes]
            if missing:
                print(f"{root}: no scene for {', '.join(missing)}", file=sys.stderr)
                return 2
            if not wanted:
                continue
            problems = [problem(n, scenes[n]) for n in wanted]
            out = None if args.out is None else args.out / ("large" if names is LARGE else "small")
            plans = args.max_plans if args.max_plans is not None or names is SMALL else LARGE_PLANS
            try:
                tables.append(bench(problems, seeds, budget=args.budget, max_plans=plans, out=out))
            except Stopped as stopped:
                tables.append(stopped.table)
                tables.append(f"stopped (SIGTERM or Ctrl-C) after {stopped.done} runs: the rows above are those\n")
                break
    print()
    print("".join(tables), end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
