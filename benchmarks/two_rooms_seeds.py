"""Which plan ``physplan run two-rooms`` chooses, per engine and seed, with every action's cost.

Usage::

    /work/venv/bin/python benchmarks/two_rooms_seeds.py [--seeds 1-5] [--physics pymunk --physics pybullet]
                                                        [--scenario two-rooms] [--mu 0.5] [--budget N]

Prints one line per (engine, seed): the chosen plan, α of each plan, and the
per-action costs in plan order ("x" for an action that failed or was
skipped), then how often each plan won. The paper (Table I) chooses plan A,
which is plan id 2 (plans are listed by (length, actions), so B comes first).
"""

from __future__ import annotations

import argparse
import collections
import time

import physplan


def _seeds(text: str) -> list[int]:
    if "-" in text:
        low, high = text.split("-", 1)
        return list(range(int(low), int(high) + 1))
    return [int(part) for part in text.split(",")]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", default="1-5")
    parser.add_argument("--physics", action="append", default=None)
    parser.add_argument("--scenario", default="two-rooms")
    parser.add_argument("--mu", type=float, default=0.5)
    parser.add_argument("--budget", type=int, default=None)
    args = parser.parse_args()
    scenario = physplan.load_scenario(args.scenario)
    wins: collections.Counter[tuple[str, int | None]] = collections.Counter()
    for physics in args.physics or ["pymunk", "pybullet"]:
        for seed in _seeds(args.seeds):
            began = time.perf_counter()
            report = physplan.run(scenario, physics=physics, seed=seed, mu=args.mu, budget=args.budget)
            alphas = ", ".join(f"{pid}: {'-' if a is None else f'{a:.3f}'}" for pid, a in report.ranking.scores)
            costs = " | ".join(
                f"{ev.plan_id}: "
                + " ".join(
                    "x" if None in c.as_dict().values() else f"{sum(c.as_dict().values()):.0f}" for c in ev.costs
                )
                for ev in report.evaluations
            )
            print(
                f"{physics:9} seed {seed}: best {report.ranking.best}  α {{{alphas}}}  costs [{costs}]"
                f"  {time.perf_counter() - began:.1f} s",
                flush=True,
            )
            wins[(physics, report.ranking.best)] += 1
    for (physics, best), count in sorted(wins.items(), key=lambda item: (item[0][0], item[0][1] or 0)):
        print(f"{physics}: plan {best} chosen {count} times")


if __name__ == "__main__":
    main()
