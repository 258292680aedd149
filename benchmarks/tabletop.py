"""``physplan run tabletop`` over seeds: solved, where the time goes, per pick and place.

Usage::

    .venv/bin/python benchmarks/tabletop.py [--seeds 5] [--motion rrtconnect] [--set target.mass=20]

Each seed is one ``physplan.run("tabletop", physics="pybullet", seed=S)`` in
this process (the first one also builds the Panda's URDF copy in the cache).
One line per seed: whether a plan was chosen, each placed cube at rest in its
target region (the tray, the pad) after settling, the run's wall and CPU
time, and the run's stages (reading, task planning, motion planning: the
physics and the arm's planning together). Then per kind of action over all
seeds: how many, solved, the median wall time and physics steps (240 Hz).
Where the time of a pick or a place goes inside (IK, OMPL, shortcuts,
physics) is ``benchmarks/panda.py``'s table.

The exit status is 1 when a seed chose no plan or left a cube out of place.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import physplan
from physplan.models import ActionStatus, Scene


def _rests_on(scene: Scene, state: tuple[float, ...], body: str, support: str) -> bool:
    k = scene.object_offset(body)
    region = scene.body(support).placements[0]
    frame = scene.body(support).pose
    point = (state[k] - frame.x, state[k + 1] - frame.y, state[k + 2] - frame.z)
    inside = all(lo - 0.01 <= v <= hi + 0.01 for v, lo, hi in zip(point, region.lower, region.upper, strict=True))
    return inside and max(abs(v) for v in state[k + 7 : k + 13]) < 0.05


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, default=5, help="run seeds 1..N")
    parser.add_argument("--motion", default="rrtconnect", choices=["rrtconnect", "bitstar"])
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="ENTITY.PROPERTY=VALUE")
    args = parser.parse_args()
    print(f"{'seed':>4} {'chosen':>6} {'placed':>6} {'wall':>6} {'cpu':>6} {'read':>5} {'task':>5} {'motion':>6}")
    per_kind: dict[str, list[physplan.ActionOutcome]] = {}
    failed = False
    for seed in range(1, args.seeds + 1):
        wall, cpu = time.perf_counter(), time.process_time()
        report = physplan.run(
            "tabletop", physics="pybullet", motion=args.motion, seed=seed, overrides=args.overrides or None
        )
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
        scene = report.world
        assert isinstance(scene, Scene)
        placed = 0
        for evaluation in report.evaluations:
            outcomes = evaluation.outcomes
            for outcome in outcomes:
                if outcome.status is not ActionStatus.SKIPPED:
                    per_kind.setdefault(str(outcome.kind), []).append(outcome)
            if evaluation.feasible:
                aside = outcomes[1].action.args[1]
                end = outcomes[-1].end_state
                placed += _rests_on(scene, end, "target", "tray") and _rests_on(scene, end, "blocker", aside)
        timings = dict(report.timings)
        best = report.ranking.best
        failed = failed or best is None or placed < sum(ev.feasible for ev in report.evaluations)
        print(
            f"{seed:4} {best if best is not None else '-':>6} {placed:>4}/{len(report.evaluations)} {wall:6.1f} "
            f"{cpu:6.1f} {timings.get('knowledge', 0):5.1f} {timings.get('task planning', 0):5.1f} "
            f"{timings.get('motion planning', 0):6.1f}",
            flush=True,
        )
        if best is None:
            for plan_id, why in report.ranking.reasons:
                print(f"     plan {plan_id}: {why}")
    print()
    print(f"{'kind':6} {'runs':>4} {'solved':>6} {'wall':>6} {'steps':>6}  (medians)")
    for kind, outcomes in sorted(per_kind.items()):
        solved = sum(o.status is ActionStatus.SOLVED for o in outcomes)
        print(
            f"{kind:6} {len(outcomes):4} {solved:6} {statistics.median(o.planning_time for o in outcomes):6.2f} "
            f"{statistics.median(o.propagations for o in outcomes):6.0f}"
        )
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
