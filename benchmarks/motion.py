"""Motion planning per action of the two-rooms plans A and B, per propagator, over seeds.

Usage::

    .venv/bin/python benchmarks/motion.py [--physics pymunk --physics pybullet]
                                               [--motion kpiece1] [--seeds 10] [--budget N]

Each plan is executed action by action (``physplan.physics.playout.execute_plan``,
end state carried over, run seeds 1..N) and every action's outcome is tallied:
how many seeds solved it, and the propagations and wall time it took (median,
min, max over the seeds that attempted it). An action after a failure is
skipped and counted as such.

Target (issue 6): every action of both plans solved for every seed with the
default budget. The exit status is 1 when an action failed for some seed.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time

import physplan
from physplan.models import ActionStatus, GroundAction, MotionRequest
from physplan.physics.playout import execute_plan

PLANS = {
    "A": (
        "(move robot m_a p1)",
        "(push robot box_a m_a m_b1 p2 p1)",
        "(move robot m_b1 p2)",
        "(push robot box_b m_b1 corridor1 p4 p2)",
        "(move robot goal p4)",
    ),
    "B": (
        "(move robot m_c p3)",
        "(push robot box_c m_c corridor2 p5 p3)",
        "(move robot goal p5)",
    ),
}


def _spread(values: list[float], fmt: str) -> str:
    if not values:
        return "-"
    return f"{format(statistics.median(values), fmt)} [{format(min(values), fmt)}..{format(max(values), fmt)}]"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--physics", action="append", default=None, help="propagator (repeatable)")
    parser.add_argument("--motion", default="kpiece1")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--budget", type=int, default=None, help="propagations per action (default: the default)")
    parser.add_argument("--scenario", default="two-rooms")
    args = parser.parse_args()
    installed = physplan.components("propagator")
    names = args.physics or [name for name in ("pymunk", "pybullet") if name in installed]
    budget = args.budget or MotionRequest.model_fields["budget"].default
    scenario = physplan.load_scenario(args.scenario)
    print(
        f"physplan {physplan.__version__}, python {sys.version.split()[0]}, {os.cpu_count()} cpus; "
        f"{args.scenario}, motion {args.motion}, seeds 1..{args.seeds}, budget {budget} propagations per action"
    )
    failures = 0
    for physics in names:
        for plan_name, texts in PLANS.items():
            actions = [GroundAction.parse(t) for t in texts]
            stats: list[dict[str, list[float]]] = [{"props": [], "time": []} for _ in actions]
            statuses: list[list[str]] = [[] for _ in actions]
            started = time.perf_counter()
            for seed in range(1, args.seeds + 1):
                outcomes = execute_plan(
                    scenario, actions, physics=physics, motion=args.motion, seed=seed, budget=budget
                )
                for i, outcome in enumerate(outcomes):
                    statuses[i].append(outcome.status.value)
                    if outcome.status is not ActionStatus.SKIPPED:
                        stats[i]["props"].append(outcome.propagations)
                        stats[i]["time"].append(outcome.planning_time)
            total = time.perf_counter() - started
            print(f"\n{physics}, plan {plan_name} ({total:.1f} s for {args.seeds} seeds)")
            print(f"  {'action':<40} {'solved':>7}  {'propagations median [min..max]':<32} time [s] median [min..max]")
            for i, text in enumerate(texts):
                solved = statuses[i].count(ActionStatus.SOLVED.value)
                failures += len(statuses[i]) - solved
                others = sorted({s for s in statuses[i] if s != ActionStatus.SOLVED.value})
                note = f"  ({', '.join(f'{s} x{statuses[i].count(s)}' for s in others)})" if others else ""
                print(
                    f"  {text:<40} {solved:>3}/{len(statuses[i]):<3}  {_spread(stats[i]['props'], '.0f'):<32} "
                    f"{_spread(stats[i]['time'], '.2f')}{note}"
                )
    print(f"\n{'every action solved for every seed' if failures == 0 else f'{failures} action runs not solved'}")
    return 0 if failures == 0 else 1


if __name__ == "__main__":
    code = main()
    sys.stdout.flush()
    os._exit(code)  # skip nanobind's harmless "leaked" report at interpreter exit
