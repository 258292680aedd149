"""physplan-graphplan as a Unified Planning engine over IPC instances, every plan judged by UP's PlanValidator.

Usage::

    .venv/bin/python benchmarks/up_validation.py BENCHMARKS_DIR [--timeout 20] [--max-plans 20] [--domains a,b]

BENCHMARKS_DIR holds one folder per IPC domain with ``domain.pddl`` and its
problems (the Fast Downward benchmark collection's layout). For each problem
UP's PDDL reader reads the pair (problems it cannot read are counted, not
planned), then, in a child process killed after ``--timeout`` seconds
(counted from when its imports are done):

- ``OneshotPlanner(name="physplan-graphplan")`` solves it and UP's
  ``PlanValidator`` checks the plan;
- ``AnytimePlanner(name="physplan-graphplan", params={"max_plans": N})``
  gives up to N trace classes, and every linearisation of each
  ``PartialOrderPlan`` (at most 50 per class) is validated too.

Prints one line per domain (read, solved, valid, classes, validated
linearisations, median solve time) and exits with status 1 if UP rejected
any plan. Needs ``pip install ".[up]"``.
"""

from __future__ import annotations

import argparse
import itertools
import multiprocessing
import statistics
import sys
import time
from pathlib import Path
from queue import Empty
from typing import Any


def _solve(domain: str, problem: str, max_plans: int, queue: Any) -> None:
    import warnings

    import physplan_up
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import AnytimePlanner, OneshotPlanner, PlanValidator, get_environment

    warnings.simplefilter("ignore")
    get_environment().credits_stream = None
    physplan_up.register()
    try:
        up_problem = PDDLReader().parse_problem(domain, problem)
    except Exception as exc:
        queue.put({"read": False, "why": f"{type(exc).__name__}: {str(exc)[:80]}"})
        return
    import physplan

    physplan.component("planner", "graphplan")  # load the plugins before the clock starts
    queue.put({"ready": True})
    began = time.perf_counter()
    with OneshotPlanner(name="physplan-graphplan") as planner:
        result = planner.solve(up_problem)
    seconds = time.perf_counter() - began
    if result.plan is None:
        queue.put({"read": True, "solved": False, "status": result.status.name, "time": seconds})
        return
    with PlanValidator(name="sequential_plan_validator") as validator:
        valid = validator.validate(up_problem, result.plan).status.name == "VALID"
        classes = linearisations = rejected = 0
        with AnytimePlanner(name="physplan-graphplan", params={"max_plans": max_plans}) as planner:
            for answer in planner.get_solutions(up_problem):
                if answer.plan is None:
                    continue
                classes += 1
                for sequence in itertools.islice(answer.plan.all_sequential_plans(), 50):
                    linearisations += 1
                    if validator.validate(up_problem, sequence).status.name != "VALID":
                        rejected += 1
    queue.put(
        {
            "read": True,
            "solved": True,
            "valid": valid and not rejected,
            "time": seconds,
            "classes": classes,
            "linearisations": linearisations,
        }
    )


def _run(domain: Path, problem: Path, timeout: float, max_plans: int) -> dict[str, Any]:
    context = multiprocessing.get_context("spawn")
    queue = context.Queue()
    child = context.Process(target=_solve, args=(str(domain), str(problem), max_plans, queue))
    child.start()
    try:
        first = queue.get(timeout=300)  # imports and reading, on a loaded machine
        if first.get("ready"):
            first = queue.get(timeout=timeout)  # the clock: planning and validation only
    except Empty:
        first = {"read": True, "solved": False, "status": "TIMEOUT" if child.is_alive() else f"exit {child.exitcode}"}
    if child.is_alive():
        child.terminate()
    child.join()
    return first


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("root", type=Path, help="folder of IPC domains")
    parser.add_argument("--timeout", type=float, default=20.0, help="seconds per problem (default 20)")
    parser.add_argument("--max-plans", type=int, default=20, help="trace classes per problem (default 20)")
    parser.add_argument("--domains", default="", help="comma-separated domain folders (default: all)")
    args = parser.parse_args()
    wanted = {d for d in args.domains.split(",") if d}
    failures = 0
    print(
        f"{'domain':<14}{'problems':>9}{'read':>6}{'solved':>8}{'valid':>7}{'classes':>9}{'linear.':>9}{'median s':>10}"
    )
    for folder in sorted(p for p in args.root.iterdir() if p.is_dir()):
        domain = folder / "domain.pddl"
        if (wanted and folder.name not in wanted) or not domain.exists():
            continue
        problems = sorted(p for p in folder.glob("*.pddl") if p.name != "domain.pddl")
        results = [_run(domain, p, args.timeout, args.max_plans) for p in problems]
        read = [r for r in results if r["read"]]
        solved = [r for r in read if r.get("solved")]
        valid = [r for r in solved if r["valid"]]
        failures += len(solved) - len(valid)
        times = [r["time"] for r in solved]
        median = f"{statistics.median(times):.3f}" if times else "-"
        print(
            f"{folder.name:<14}{len(problems):>9}{len(read):>6}{len(solved):>8}{len(valid):>7}"
            f"{sum(r['classes'] for r in solved):>9}{sum(r['linearisations'] for r in solved):>9}{median:>10}",
            flush=True,
        )
    print("UP rejected a plan" if failures else "UP's PlanValidator accepted every plan returned")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
