"""Pick and place with the Panda in pybullet: where the time goes, per task, over seeds.

Usage::

    .venv/bin/python benchmarks/panda.py [--seeds 5] [--scene open --scene blocked]
                                         [--planner rrtconnect] [--mass 0.1] [--cache DIR]

The scene is ``physplan_pybullet.arm.tabletop``: a 5 cm cube on a table picked and
placed into a tray, optionally (``blocked``) with a 30 cm wall between them.
Each seed builds the scene afresh and runs ``pick`` then ``place``. One line
per task: status, wall time split into IK, planning (straight-line checks,
OMPL, fine re-checks), simplification (shortcuts) and physics (stepping and
logging), all in process CPU time, then the call's total CPU and wall time
(the machine may be shared: wall time is noisy), physics steps, joint work Σ|τ·q̇|·Δt and the object's lift work
m·g·Δz, collision checks and OMPL calls. Then per scene and task the success
rate and medians.

The exit status is 1 when a task failed for some seed.

Measured (2 shared cores, load 12-15, so wall is 3x CPU): seeds 1-20 solved
20/20 in both scenes, seeds 1-5 also with BITstar. Medians over seeds 1-5 in
CPU seconds: pick 0.20-0.25 (physics 0.15, planning 0.04, IK 0.01; about
1,000 steps, 40-50 J); place into the open tray 0.24-0.31 (physics 0.2;
900 steps, 21 J); place over the wall 0.77-1.1 (shortcuts 0.45-0.54,
OMPL and re-checks 0.13-0.19, physics 0.24-0.28; 1,300 steps, 47 J). Without
shortcuts the transfer over the wall costs 139-155 J of joint work instead
of 47-60 J.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
from pathlib import Path

from physplan_pybullet.arm import Budget, Result, pick, place
from physplan_pybullet.arm.tabletop import TRAY_REGION, tabletop


def _line(scene: str, seed: int, task: str, result: Result) -> str:
    t = result.timing
    c = result.counts
    return (
        f"{scene:8} {seed:4} {task:5} {result.status.value:13} "
        f"{t.ik:6.3f} {t.planning:6.3f} {t.simplification:6.3f} {t.physics:6.3f} {t.total:6.3f} {t.wall:6.3f} "
        f"{c.physics_steps:6} {result.work:7.1f} {result.lift_work:7.3f} {c.collision_checks:7} {c.planner_calls:4}"
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, default=5, help="run seeds 1..N")
    parser.add_argument("--scene", action="append", choices=["open", "blocked"], default=None)
    parser.add_argument("--planner", default="rrtconnect", choices=["rrtconnect", "bitstar"])
    parser.add_argument("--mass", type=float, default=0.1, help="cube mass [kg]")
    parser.add_argument("--cache", type=Path, default=None, help="cache directory (default: a temporary one)")
    args = parser.parse_args()
    scenes = args.scene or ["open", "blocked"]
    budget = Budget(planner=args.planner)
    cache = args.cache or Path(tempfile.mkdtemp(prefix="physplan-panda-"))

    header = (
        f"{'scene':8} {'seed':>4} {'task':5} {'status':13} "
        f"{'ik':>6} {'plan':>6} {'simp':>6} {'phys':>6} {'cpu':>6} {'wall':>6} "
        f"{'steps':>6} {'work':>7} {'lift':>7} {'checks':>7} {'ompl':>4}"
    )
    print("times in s (process CPU time; wall: the call's wall time), work and lift in J")
    print(header)
    tallies: dict[tuple[str, str], list[Result]] = {}
    failed = False
    for scene in scenes:
        for seed in range(1, args.seeds + 1):
            cell = tabletop(cache, cube_mass=args.mass, blocker=scene == "blocked")
            for task in ("pick", "place"):
                if task == "pick":
                    result = pick(cell, "cube", seed=seed, budget=budget)
                else:
                    result = place(cell, "cube", TRAY_REGION, seed=seed, budget=budget)
                tallies.setdefault((scene, task), []).append(result)
                print(_line(scene, seed, task, result), flush=True)
                if not result.solved:
                    failed = True
                    print(f"    {result.message}")
                    break
            cell.scene.close()

    print()
    print("median over the seeds that ran the task")
    print(
        f"{'scene':8} {'task':5} {'solved':>7} {'ik':>6} {'plan':>6} {'simp':>6} {'phys':>6} {'cpu':>6} "
        f"{'wall':>6} {'steps':>6} {'work':>7}"
    )
    for (scene, task), results in tallies.items():
        solved = sum(r.solved for r in results)

        def median(values: list[float]) -> float:
            return statistics.median(values) if values else float("nan")

        print(
            f"{scene:8} {task:5} {solved:>3}/{args.seeds:<3} "
            f"{median([r.timing.ik for r in results]):6.3f} "
            f"{median([r.timing.planning for r in results]):6.3f} "
            f"{median([r.timing.simplification for r in results]):6.3f} "
            f"{median([r.timing.physics for r in results]):6.3f} "
            f"{median([r.timing.total for r in results]):6.3f} "
            f"{median([r.timing.wall for r in results]):6.3f} "
            f"{median([float(r.counts.physics_steps) for r in results]):6.0f} "
            f"{median([r.work for r in results]):7.1f}"
        )
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
