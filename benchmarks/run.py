"""Wall time of ``physplan run`` per phase, with 1 and 2 workers, and the speed-up.

Usage::

    .venv/bin/python benchmarks/run.py [--physics pymunk] [--seeds 1-3] [--budget N]
                                            [--scenario two-rooms --scenario three-routes]

For each scenario it runs the whole pipeline (knowledge, task planning, motion
planning, costs) once with ``--workers 1`` and once with ``--workers 2`` in this
process, prints every phase, the framework overhead (everything but motion
planning, as a share of the total) and the speed-up of 2 workers, and checks
that both reports are identical apart from their timings. Per seed it also prints the
best speed-up any schedule could reach: a plan's actions run one after another, so the
longest chain of actions bounds the parallel time. The simulator and motion
planner are created once before timing, so module imports are not counted.

Targets (issue 7): overhead < 10 % of the total; speed-up >= 1.6 with 2
workers on a scenario with at least four plans (three-routes).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

import physplan

PHASES = ("setup", "knowledge", "task planning", "motion planning", "costs")


def _without_timings(report: physplan.Report) -> str:
    return json.dumps(report.reproducible_dict(), sort_keys=True)


def _one(scenario: str, workers: int, seed: int, args: argparse.Namespace) -> physplan.Report:
    return physplan.run(scenario, physics=args.physics, seed=seed, budget=args.budget, workers=workers)


def _work(report: physplan.Report) -> tuple[float, float]:
    """(all motion-planning work, longest chain of it) [s], from the actions' planning times.

    A shared prefix is simulated once, so it counts once in the work; a plan's
    actions run one after the other, so no number of workers beats its chain.
    """
    seen: dict[tuple[str, ...], float] = {}
    longest = 0.0
    for ev in report.evaluations:
        prefix: tuple[str, ...] = ()
        chain = 0.0
        for outcome in ev.outcomes:
            prefix = (*prefix, str(outcome.action))
            seen[prefix] = outcome.planning_time
            chain += outcome.planning_time
        longest = max(longest, chain)
    return sum(seen.values()), longest


def _seeds(text: str) -> list[int]:
    if "-" in text:
        low, high = text.split("-", 1)
        return list(range(int(low), int(high) + 1))
    return [int(part) for part in text.split(",")]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--physics", default="pymunk")
    parser.add_argument("--seeds", default="1", help="seeds to run, e.g. 1 or 1-5 or 1,3 (phases are summed)")
    parser.add_argument("--budget", type=int, default=None)
    parser.add_argument("--scenario", action="append", default=None)
    args = parser.parse_args()
    scenarios = args.scenario or ["two-rooms", "three-routes"]
    seeds = _seeds(args.seeds)
    print(
        f"physplan {physplan.__version__}, python {sys.version.split()[0]}, {os.cpu_count()} cpus, "
        f"physics {args.physics}, seeds {args.seeds}, budget {args.budget or 'default'}"
    )
    # Import the backends once (OMPL, the simulator) so the first timed run does not pay for it.
    physplan.component("propagator", args.physics).create()
    physplan.component("motion", "kpiece1").create()
    status = 0
    for scenario in scenarios:
        # Read each scenario once untimed as well: the knowledge source caches its ontology, and
        # the 1-worker run must not pay for a cache the 2-worker run then enjoys.
        began = time.perf_counter()
        physplan.load_scenario(scenario)
        cold = time.perf_counter() - began
        timings = {1: dict.fromkeys((*PHASES, "total"), 0.0), 2: dict.fromkeys((*PHASES, "total"), 0.0)}
        lines = []
        for seed in seeds:
            reports = {workers: _one(scenario, workers, seed, args) for workers in (1, 2)}
            for workers, report in reports.items():
                for phase, seconds in report.timings:
                    timings[workers][phase] = timings[workers].get(phase, 0.0) + seconds
            work, chain = _work(reports[1])
            bound = work / max(chain, work / 2) if work > 0 else 1.0
            motion = dict(reports[1].timings)["motion planning"] / dict(reports[2].timings)["motion planning"]
            same = _without_timings(reports[1]) == _without_timings(reports[2])
            status |= 0 if same else 1
            lines.append(
                f"  seed {seed}: best plan {reports[1].ranking.best}; motion planning {motion:.2f}x faster with 2 "
                f"workers (bound {bound:.2f}x: {work:.2f} s of work, longest chain {chain:.2f} s); "
                f"reports identical apart from timings: {'yes' if same else 'NO'}"
            )
        report = reports[1]
        plans = len(report.evaluations)
        actions = sum(len(ev.outcomes) for ev in report.evaluations)
        print(f"\n{scenario}: {plans} plans, {actions} actions; first read of the scenario {cold:.3f} s (untimed)")
        print(f"  {'phase (sum over seeds)':<24}{'1 worker [s]':>14}{'2 workers [s]':>15}")
        for phase in (*PHASES, "total"):
            print(f"  {phase:<24}{timings[1].get(phase, 0.0):>14.3f}{timings[2].get(phase, 0.0):>15.3f}")
        for workers in (1, 2):
            total = timings[workers]["total"]
            overhead = total - timings[workers]["motion planning"]
            print(
                f"  framework overhead, {workers} worker{'s' if workers > 1 else ''}: "
                f"{overhead:.3f} s = {100 * overhead / total:.1f} % of the total"
            )
        speedup = timings[1]["total"] / timings[2]["total"]
        motion = timings[1]["motion planning"] / timings[2]["motion planning"]
        print(f"  speed-up with 2 workers: {speedup:.2f}x overall, {motion:.2f}x in motion planning")
        for line in lines:
            print(line)
    return status


if __name__ == "__main__":
    sys.exit(main())
