"""Which plan ``physplan run two-rooms`` chooses, per engine and seed, with every action's cost.

Usage::

    .venv/bin/python benchmarks/two_rooms_seeds.py [--seeds 1-10] [--physics pymunk --physics pybullet]
                                                   [--scenario two-rooms] [--set box_c.mass=1.0 ...]
                                                   [--cost paper] [--mu 0.5] [--budget N]

Prints one line per (engine, seed): the chosen plan, α of each plan, the
totals C_p [J/s] and C_m [N·m·s] of each plan, the per-action costs in plan
order ("x" for an action that failed or was skipped), and whether the chosen
plan has both the lowest push and the lowest move total (the shape of the
paper's Table I: "the total move and push costs of plan A are lower than those
of plan B"). Then, per engine, how often each plan won and how often the
winner had both totals lowest. On two-rooms and balanced-rooms plan 1 is the
paper's plan B (push box_c) and plan 2 is plan A (push box_a, then box_b):
plans are listed by (length, actions).

``--set`` applies what-if overrides (``physplan run --set``), e.g. a light box C
in the same geometry: ``--set box_c.mass=1.0 --set box_c.friction=0.3``.
Each run costs about 1 s with pymunk and 3–4 s with pybullet on one core.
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


def _total(value: float | None) -> str:
    return "inf" if value is None else f"{value:.0f}"


def _lowest_on_both(report: physplan.Report) -> bool:
    """Whether the chosen plan has the lowest C_p and the lowest C_m of all plans (Table I's shape)."""
    best = report.best
    if best is None or not best.totals.finite:
        return False
    push, move = best.total("push"), best.total("move")
    assert push is not None
    assert move is not None
    for ev in report.evaluations:
        if ev.plan_id == best.plan_id:
            continue
        other_push, other_move = ev.total("push"), ev.total("move")
        if other_push is None or other_move is None:
            continue  # an infeasible plan costs infinitely much
        if other_push <= push or other_move <= move:
            return False
    return True


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", default="1-10")
    parser.add_argument("--physics", action="append", default=None)
    parser.add_argument("--scenario", default="two-rooms")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="ENTITY.PROPERTY=VALUE")
    parser.add_argument("--cost", default="paper")
    parser.add_argument("--mu", type=float, default=0.5)
    parser.add_argument("--budget", type=int, default=None)
    args = parser.parse_args()
    scenario = physplan.load_scenario(args.scenario, overrides=args.overrides)
    given = " ".join(f"--set {o}" for o in scenario.overrides)
    print(f"{args.scenario} {given} (cost {args.cost}, μ = {args.mu})".replace("  ", " "), flush=True)
    wins: collections.Counter[tuple[str, int | None]] = collections.Counter()
    shaped: collections.Counter[str] = collections.Counter()
    runs: collections.Counter[str] = collections.Counter()
    for physics in args.physics or ["pymunk", "pybullet"]:
        for seed in _seeds(args.seeds):
            began = time.perf_counter()
            report = physplan.run(scenario, physics=physics, cost=args.cost, seed=seed, mu=args.mu, budget=args.budget)
            alphas = ", ".join(f"{pid}: {'-' if a is None else f'{a:.3f}'}" for pid, a in report.ranking.scores)
            totals = " | ".join(
                f"{ev.plan_id}: C_p {_total(ev.total('push'))} C_m {_total(ev.total('move'))}"
                for ev in report.evaluations
            )
            costs = " | ".join(
                f"{ev.plan_id}: "
                + " ".join(
                    "x" if None in c.as_dict().values() else f"{sum(c.as_dict().values()):.0f}" for c in ev.costs
                )
                for ev in report.evaluations
            )
            both = _lowest_on_both(report)
            print(
                f"{physics:9} seed {seed:2}: best {report.ranking.best}  α {{{alphas}}}  [{totals}]"
                f"  both lowest: {'yes' if both else 'no '}  costs [{costs}]  {time.perf_counter() - began:.1f} s",
                flush=True,
            )
            wins[(physics, report.ranking.best)] += 1
            shaped[physics] += both
            runs[physics] += 1
    for (physics, best), count in sorted(wins.items(), key=lambda item: (item[0][0], item[0][1] or 0)):
        print(f"{physics}: plan {best} chosen {count}/{runs[physics]}")
    for physics, count in sorted(shaped.items()):
        print(f"{physics}: the chosen plan has both the lowest C_p and the lowest C_m in {count}/{runs[physics]}")


if __name__ == "__main__":
    main()
