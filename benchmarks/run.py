"""Wall time of ``physplan run`` per phase, with 1 and 2 workers, and the speed-up.

Usage::

    /work/venv/bin/python benchmarks/run.py [--physics pymunk] [--seed 1] [--budget N]
                                            [--scenario two-rooms --scenario three-routes]

For each scenario it runs the whole pipeline (knowledge, task planning, motion
planning, costs) once with ``--workers 1`` and once with ``--workers 2`` in this
process, prints every phase, the framework overhead (everything but motion
planning, as a share of the total) and the speed-up of 2 workers, and checks
that both reports are identical apart from their timings. The simulator and motion
planner are created once before timing, so module imports are not counted.

Targets (issue 7): overhead < 10 % of the total; speed-up >= 1.6 with 2
workers on a scenario with at least four plans (three-routes).
"""

from __future__ import annotations

import argparse
import json
import os
import sys

import physplan

PHASES = ("setup", "knowledge", "task planning", "motion planning", "costs")


def _without_timings(report: physplan.Report) -> str:
    data = json.loads(report.to_json())
    data.pop("timings")
    return json.dumps(data, sort_keys=True)


def _one(scenario: str, workers: int, args: argparse.Namespace) -> physplan.Report:
    return physplan.run(scenario, physics=args.physics, seed=args.seed, budget=args.budget, workers=workers)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--physics", default="pymunk")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--budget", type=int, default=None)
    parser.add_argument("--scenario", action="append", default=None)
    args = parser.parse_args()
    scenarios = args.scenario or ["two-rooms", "three-routes"]
    print(f"physplan {physplan.__version__}, python {sys.version.split()[0]}, {os.cpu_count()} cpus, "
          f"physics {args.physics}, seed {args.seed}, budget {args.budget or 'default'}")
    # Import the backends once (OMPL, the simulator) so the first timed run does not pay for it.
    physplan.component("propagator", args.physics).create()
    physplan.component("motion", "kpiece1").create()
    status = 0
    for scenario in scenarios:
        reports = {workers: _one(scenario, workers, args) for workers in (1, 2)}
        plans = len(reports[1].evaluations)
        actions = sum(len(ev.outcomes) for ev in reports[1].evaluations)
        print(f"\n{scenario}: {plans} plans, {actions} actions, best plan {reports[1].ranking.best}")
        print(f"  {'phase':<16}{'1 worker [s]':>14}{'2 workers [s]':>15}")
        timings = {w: dict(r.timings) for w, r in reports.items()}
        for phase in (*PHASES, "total"):
            print(f"  {phase:<16}{timings[1].get(phase, 0.0):>14.3f}{timings[2].get(phase, 0.0):>15.3f}")
        for workers in (1, 2):
            total = timings[workers]["total"]
            overhead = total - timings[workers]["motion planning"]
            print(f"  framework overhead, {workers} worker{'s' if workers > 1 else ''}: "
                  f"{overhead:.3f} s = {100 * overhead / total:.1f} % of the total")
        speedup = timings[1]["total"] / timings[2]["total"]
        motion = timings[1]["motion planning"] / timings[2]["motion planning"]
        print(f"  speed-up with 2 workers: {speedup:.2f}x overall, {motion:.2f}x in motion planning")
        same = _without_timings(reports[1]) == _without_timings(reports[2])
        print(f"  reports identical apart from timings: {'yes' if same else 'NO'}")
        if not same:
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
