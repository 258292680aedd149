"""All-plans GraphPlan against K* (unordered top-quality planning) on the IPC instances in ``benchmarks/ipc``.

Both tools are timed as whole commands, process start included:

- ours: ``python -m physplan plans DOMAIN PROBLEM --json`` (every class of ALL(T),
  printed as JSON to a pipe); for the instances marked *count*, ``--count --json``;
- K*: ``kstar_planner DOMAIN PROBLEM -q 1.0 --unordered -t 120`` (kstar-planner
  1.6.0: every multiset of actions among the sequentially optimal plans, one plan each).

A run under 10 s is repeated and the median of 3 is printed; a command that has
not finished after ``--timeout`` seconds (default 120) is stopped and shown as
``>120``. The two tools count different sets: ours are the trace classes of the
perfectly justified plans of parallel height <= T (T the paper's horizon rule), K*'s
the action multisets of the sequentially cheapest plans. For every instance both
solve, the ``same`` column says whether the two give the same set of action
multisets, and otherwise why not:

- ``+N longer``: N of our classes have more actions than the sequential optimum
  (they fit in T parallel steps but are not sequentially cheapest);
- ``+N taller``: N of K*'s multisets have no plan of height <= T (sequentially
  cheapest, but they need more parallel steps), so they are not in ALL(T);
- ``N orders``: N multisets that are one K* plan are several of our classes (the
  same actions in orders that are not a swap of independent neighbours apart).

Run from the project root::

    .venv/bin/python benchmarks/plans.py [--domain gripper ...] [--no-kstar] [--timeout 120]

K* is optional: ``.venv/bin/pip install kstar-planner`` (not a project dependency);
without it only our figures are printed. Instances (``INSTANCES``, copied from
the Fast Downward benchmark collection into ``benchmarks/ipc``) are, for each of
the nine IPC domains, the smallest problems in size order, plus the larger ones
where the two planners part (blocks 10-0, logistics up to 10-0, gripper prob04
counted). Both commands run without ``PYTHONDONTWRITEBYTECODE``, as on a user's
machine, after one untimed warm-up run per tool. The machine's load average is
printed first: the figures are only comparable on a quiet machine.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import shutil
import signal
import statistics
import subprocess
import sys
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
IPC = ROOT / "benchmarks" / "ipc"

# domain → (problem files listed, in size order; problem files counted with --count instead)
INSTANCES: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "blocks": (
        (*(f"probBLOCKS-{n}-{i}.pddl" for n in range(4, 10) for i in range(3)), "probBLOCKS-10-0.pddl"),
        (),
    ),
    "depot": (("p01.pddl", "p02.pddl", "p03.pddl"), ()),
    "driverlog": (("p01.pddl", "p02.pddl", "p03.pddl"), ()),
    "gripper": (("prob01.pddl", "prob02.pddl", "prob03.pddl"), ("prob04.pddl",)),
    "logistics00": (
        tuple(f"probLOGISTICS-{n}-0.pddl" for n in range(4, 11)),
        (),
    ),
    "miconic": (tuple(f"s{n}-0.pddl" for n in range(1, 8)), ()),
    "rovers": (("p01.pddl", "p02.pddl", "p03.pddl"), ()),
    "satellite": (("p01-pfile1.pddl", "p02-pfile2.pddl"), ()),
    "zenotravel": (("p01.pddl", "p02.pddl", "p03.pddl"), ()),
}


@dataclass
class Run:
    """One tool on one instance: median wall time of the whole command, what it found."""

    seconds: float | None = None
    """None: stopped at the time limit."""
    plans: list[tuple[str, ...]] = field(default_factory=list)
    """Each plan as its actions in order (lower case, PDDL style)."""
    count: int | None = None
    error: str = ""


# A user's Python caches bytecode; a sandbox that sets PYTHONDONTWRITEBYTECODE would
# charge every run of either tool (K* is launched from Python too) for recompiling.
_ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def _timed(command: list[str], timeout: float) -> tuple[float | None, str, str]:
    """(wall seconds or None at the time limit, stdout, last stderr line on failure)."""
    start = time.perf_counter()
    process = subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=_ENV, start_new_session=True
    )
    try:
        out, err = process.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(process.pid, signal.SIGKILL)  # the planner's own subprocesses too
        process.communicate()
        return None, "", ""
    elapsed = time.perf_counter() - start
    if process.returncode:
        return elapsed, "", err.strip().splitlines()[-1] if err.strip() else f"exit {process.returncode}"
    return elapsed, out, ""


_WARM: set[str] = set()


def _repeat(command: list[str], timeout: float) -> tuple[float | None, str, str]:
    """Median of 3 runs when the first takes under 10 s, else the one run."""
    if command[0] not in _WARM:  # one untimed run per tool first: file caches and bytecode warm
        _WARM.add(command[0])
        _timed(command, timeout)
    first, out, error = _timed(command, timeout)
    if first is None or error or first >= 10:
        return first, out, error
    times = [first]
    for _ in range(2):
        again, out, error = _timed(command, timeout)
        if again is None or error:
            return again, out, error
        times.append(again)
    return statistics.median(times), out, error


def ours(domain: Path, problem: Path, *, count: bool, timeout: float) -> Run:
    command = [sys.executable, "-m", "physplan", "plans", str(domain), str(problem), "--json"]
    if count:
        command.append("--count")
    seconds, out, error = _repeat(command, timeout)
    run = Run(seconds=seconds, error=error)
    if out:
        data = json.loads(out)
        if count:
            run.count = int(data["classes"])
        else:
            run.plans = [tuple(p["actions"]) for p in data["plans"]]
            run.count = len(run.plans)
    return run


def kstar_command() -> list[str] | None:
    """The K* command line, or None when kstar-planner is not installed."""
    found = shutil.which("kstar_planner", path=str(Path(sys.executable).parent)) or shutil.which("kstar_planner")
    return [found] if found else None


def kstar(executable: list[str], domain: Path, problem: Path, *, timeout: float) -> Run:
    command = [*executable, str(domain), str(problem), "-q", "1.0", "--unordered", "-t", str(int(timeout))]
    seconds, out, error = _repeat(command, timeout + 10)
    plans: list[tuple[str, ...]] = []
    for line in out.splitlines():
        if line.startswith("Plan "):
            plans.append(())
        elif plans and ". (" in line:
            plans[-1] += (line.split(". ", 1)[1].strip().lower(),)
    # past the limit, or stopped by its own limit (-t) without a plan: not solved
    if seconds is not None and (seconds > timeout or (not plans and seconds >= 0.9 * timeout)):
        seconds = None
    if seconds is None or error:
        return Run(seconds=seconds, error=error)
    return Run(seconds=seconds, plans=plans, count=len(plans))


def compare(domain: Path, problem: Path, mine: Run, theirs: Run) -> str:
    """Whether the two found the same action multisets, and if not why (see the module docstring)."""
    if not mine.plans or not theirs.plans:
        return ""
    from physplan.knowledge.pairs import load_domain_problem
    from physplan.models import PlanLimits
    from physplan_graphplan.solver import Solver, decide_levels

    ours_sets = Counter(tuple(sorted(p)) for p in mine.plans)
    theirs_sets = {tuple(sorted(p)) for p in theirs.plans}
    if set(ours_sets) == theirs_sets and all(n == 1 for n in ours_sets.values()):
        return "same"
    scenario = load_domain_problem(domain, problem)
    solver = Solver(scenario.domain, scenario.problem)
    levels, _ = decide_levels(solver, PlanLimits())
    index = {op.text: i for i, op in enumerate(solver.task.ops)}
    optimum = min(len(p) for p in theirs.plans)
    reasons = []
    longer = sum(1 for p in mine.plans if len(p) > optimum)
    if longer:
        reasons.append(f"+{longer} longer")
    taller = 0
    for plan in theirs.plans:
        if tuple(sorted(plan)) in ours_sets:
            continue
        if all(a in index for a in plan) and len(solver.traces.foata([index[a] for a in plan])) > levels:
            taller += 1
    if taller:
        reasons.append(f"+{taller} taller")
    orders = sum(1 for multiset, n in ours_sets.items() if n > 1 and multiset in theirs_sets)
    if orders:
        reasons.append(f"{orders} orders")
    missing = len(theirs_sets - set(ours_sets)) - taller
    if missing > 0:
        reasons.append(f"{missing} other")
    return ", ".join(reasons) or "same multisets"


def _seconds(value: float | None, timeout: float) -> str:
    return f">{timeout:.0f}" if value is None else f"{value:.2f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=(__doc__ or "").split("\n", 1)[0])
    parser.add_argument("--domain", action="append", help="only this domain (repeatable)")
    parser.add_argument("--timeout", type=float, default=120.0, help="seconds per command (default 120)")
    parser.add_argument("--no-kstar", action="store_true", help="skip K*")
    args = parser.parse_args()
    executable = None if args.no_kstar else kstar_command()
    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())} on {os.cpu_count()} cores")
    if executable is None:
        print(
            "K*: not run (" + ("--no-kstar" if args.no_kstar else "pip install kstar-planner") + "); our figures only"
        )
    header = f"{'instance':<30} {'ours s':>8} {'classes':>9} | {'K* s':>8} {'K* plans':>9} {'K*/ours':>8}  same"
    print(header)
    print("-" * len(header))
    wins = losses = stopped = 0
    for folder, (problems, counted) in INSTANCES.items():
        if args.domain and folder not in args.domain:
            continue
        domain = IPC / folder / "domain.pddl"
        for name in (*problems, *counted):
            problem = IPC / folder / name
            count = name in counted
            mine = ours(domain, problem, count=count, timeout=args.timeout)
            label = f"{folder}/{name.removesuffix('.pddl')}" + (" (count)" if count else "")
            line = f"{label:<30} {_seconds(mine.seconds, args.timeout):>8} {mine.count if mine.count is not None else '-':>9} |"
            if mine.error:
                line += f" ours failed: {mine.error}"
            if executable is None or count:
                print(line + (" (K* not run)" if executable is None else ""), flush=True)
                continue
            theirs = kstar(executable, domain, problem, timeout=args.timeout)
            ratio = ""
            if theirs.seconds is not None and mine.seconds is not None:
                ratio = f"{theirs.seconds / mine.seconds:.1f}"
                if mine.seconds < theirs.seconds:
                    wins += 1
                else:
                    losses += 1
            elif theirs.seconds is not None:
                losses += 1
            elif mine.seconds is not None:
                stopped += 1
            kplans = theirs.count if theirs.count is not None else "-"
            same = compare(domain, problem, mine, theirs)
            print(line + f" {_seconds(theirs.seconds, args.timeout):>8} {kplans:>9} {ratio:>8}  {same}", flush=True)
    if executable is not None:
        print(f"\ninstances K* solved: physplan faster on {wins}, not faster on {losses}")
        print(f"instances only physplan solved within {args.timeout:.0f} s: {stopped}")


if __name__ == "__main__":
    main()
