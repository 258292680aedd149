"""All-plans GraphPlan against K* (top-quality planning) on IPC problems.

For gripper prob01/prob02, blocks 6-0/7-0 and logistics00 4-0, at the optimal
horizon T* (the paper's rule) and at T*+1, T*+2, prints:

- ours: plan classes (trace classes of perfectly justified plans, Foata form),
  their linearisations (sequential plans), the longest plan, wall time;
- K*: every sequential plan up to the same length (``kstar-planner`` top-quality
  mode, quality bound = longest / optimal cost), wall time (it runs Fast
  Downward in a subprocess, translation included), how many of its plans are
  linearisations of our classes, and the time ratio K* / ours.

Run from the project root: ``/work/venv/bin/python benchmarks/plans.py``.
K* is optional (``pip install kstar-planner``); without it only our figures are printed.
"""

from __future__ import annotations

import argparse
import sys
import time
from functools import cache
from pathlib import Path

from physplan.models import PlanLimits, TaskPlan
from physplan.tasklevel import load_domain_problem
from physplan_graphplan.planner import GraphplanStream, Solver

ROOT = Path(__file__).resolve().parents[1]
BENCHMARKS = ROOT.parent / "shared" / "benchmarks"
INSTANCES = [
    ("gripper", "prob01.pddl"),
    ("gripper", "prob02.pddl"),
    ("blocks", "probBLOCKS-6-0.pddl"),
    ("blocks", "probBLOCKS-7-0.pddl"),
    ("logistics00", "probLOGISTICS-4-0.pddl"),
]


def linearisations(solver: Solver, plan: TaskPlan) -> int:
    """Linear extensions of the plan's dependence order (the sequential plans of its class)."""
    index = {op.text: i for i, op in enumerate(solver.task.ops)}
    ops = [index[str(a)] for a in plan.actions]
    n = len(ops)
    before = [0] * n
    for j in range(n):
        dep = solver.traces.dependents(ops[j])
        before[j] = sum(1 << i for i in range(j) if dep >> ops[i] & 1)

    @cache
    def count(done: int) -> int:
        if done == (1 << n) - 1:
            return 1
        return sum(count(done | 1 << j) for j in range(n) if not done >> j & 1 and before[j] & ~done == 0)

    return count(0)


def ours(domain_file: Path, problem_file: Path, extra: int) -> dict[str, object]:
    scenario = load_domain_problem(domain_file, problem_file)
    start = time.perf_counter()
    stream = GraphplanStream(scenario.domain, scenario.problem, PlanLimits(extra_levels=extra))
    plans = list(stream)
    elapsed = time.perf_counter() - start
    assert stream.solver is not None
    return {
        "horizon": stream.horizon,
        "plans": plans,
        "classes": {p.steps for p in plans},
        "linearisations": sum(linearisations(stream.solver, p) for p in plans),
        "longest": max((len(p.actions) for p in plans), default=0),
        "time": elapsed,
        "solver": stream.solver,
    }


def kstar_available() -> str | None:
    """None when K* can be run, else why not."""
    try:
        from kstar_planner import planners  # noqa: F401
    except ImportError as exc:
        return f"kstar-planner is not installed ({exc}); pip install kstar-planner"
    return None


def kstar(  # noqa: PLR0917
    domain_file: Path, problem_file: Path, longest: int, optimum: int | None, timeout: int, cap: int
) -> dict[str, object]:
    from kstar_planner import planners

    if optimum is None:
        best = planners.plan_topk(domain_file, problem_file, number_of_plans_bound=1, timeout=timeout)
        if not best["plans"]:
            return {"error": "K* found no plan"}
        optimum = int(best["plans"][0]["cost"])
    quality = longest / optimum + 1e-9
    start = time.perf_counter()
    result = planners.plan_topq(
        domain_file, problem_file, quality_bound=quality, number_of_plans_bound=cap, timeout=timeout
    )
    elapsed = time.perf_counter() - start
    return {
        "optimum": optimum,
        "plans": [tuple(f"({a})" for a in p["actions"]) for p in result["plans"]],
        "time": elapsed,
        "timeout": bool(result.get("timeout_triggered")),
        "capped": len(result["plans"]) >= cap,
    }


def classes_of(solver: Solver, sequences: list[tuple[str, ...]]) -> list[tuple[tuple[str, ...], ...]]:
    """The Foata form (action texts) of each sequential plan."""
    ops = solver.task.ops
    index = {op.text: i for i, op in enumerate(ops)}
    return [
        tuple(tuple(ops[i].text for i in step) for step in solver.traces.foata([index[a] for a in seq]))
        for seq in sequences
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--levels", type=int, default=2, help="extra levels beyond the optimal horizon (default 2)")
    parser.add_argument("--kstar-timeout", type=int, default=120, help="seconds per K* run (default 120)")
    parser.add_argument("--kstar-cap", type=int, default=200000, help="stop K* after this many plans (default 200000)")
    parser.add_argument("--no-kstar", action="store_true", help="skip K*")
    args = parser.parse_args()
    why_not = "disabled (--no-kstar)" if args.no_kstar else kstar_available()
    if why_not:
        print(f"K*: {why_not}; printing our figures only")
    header = (
        f"{'instance':<30} {'T':>3} {'classes':>8} {'linear.':>9} {'len':>4} {'ours s':>8} |"
        f" {'K* plans':>9} {'in ours':>8} {'K* s':>8} {'K*/ours':>8}"
    )
    print(header)
    print("-" * len(header))
    for folder, name in INSTANCES:
        domain_file = BENCHMARKS / folder / "domain.pddl"
        problem_file = BENCHMARKS / folder / name
        optimum: int | None = None
        for extra in range(args.levels + 1):
            mine = ours(domain_file, problem_file, extra)
            line = (
                f"{folder + '/' + name.removesuffix('.pddl'):<30} {mine['horizon']:>3} {len(mine['classes']):>8}"  # type: ignore[arg-type]
                f" {mine['linearisations']:>9} {mine['longest']:>4} {mine['time']:>8.3f} |"
            )
            if why_not:
                print(line + " (K* not run)")
                sys.stdout.flush()
                continue
            other = kstar(
                domain_file,
                problem_file,
                int(mine["longest"]),
                optimum,
                args.kstar_timeout,
                args.kstar_cap,  # type: ignore[call-overload]
            )
            if "error" in other:
                print(line + f" {other['error']}")
                continue
            optimum = int(other["optimum"])  # type: ignore[arg-type]
            sequences: list[tuple[str, ...]] = other["plans"]  # type: ignore[assignment]
            found = classes_of(mine["solver"], sequences)  # type: ignore[arg-type]
            ours_text = {
                tuple(tuple(str(a) for a in step) for step in steps)
                for steps in mine["classes"]  # type: ignore[attr-defined]
            }
            inside = sum(1 for f in found if f in ours_text)
            ratio = other["time"] / mine["time"] if mine["time"] else float("inf")  # type: ignore[operator]
            flag = " (timeout)" if other["timeout"] else (" (capped)" if other["capped"] else "")
            print(line + f" {len(sequences):>9} {inside:>8} {other['time']:>8.3f} {ratio:>8.1f}{flag}")
            sys.stdout.flush()
    print()
    print("classes: trace classes of perfectly justified plans of height <= T, each once (Foata form);")
    print("linear.: their linearisations; len: longest plan; K* plans: every plan of length <= len;")
    print("in ours: K* plans that are linearisations of our classes (= linear. when K* is complete).")
    print("(capped)/(timeout): K* stopped early, so its time is a lower bound for the full enumeration.")


if __name__ == "__main__":
    main()
