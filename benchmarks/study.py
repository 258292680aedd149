"""How fast a study runs: 1 vs 2 local workers, and the dask executor's overhead over local.

Usage::

    .venv/bin/python benchmarks/study.py [--seeds 40] [--scenario two-rooms] [--physics pymunk]
                                         [--workers 2] [--repeat 1] [--executors local1,local2,dask2]

Runs the same study (``--seeds`` runs: one per seed, ranked at μ = 0, 0.5, 1)
once per executor and repetition, each into a fresh folder, with
:func:`physplan.study.run_study` exactly as ``physplan study --no-plots`` does:
the executor is started and stopped inside the timed call, so start-up counts.
Prints each wall time (the median over repetitions), the speed-up of 2 local
workers over 1 (target ≥ 1.7× on a 2-core machine), and the dask executor's
overhead over local with the same workers as a share of its study's time
(target ≤ 10 %), with the load average before and after. Check that every
executor recorded the same runs (provenance and timings aside). The dask executor needs the
extra ``physplan[dask]``. Measure on an otherwise idle machine: the figures
are shares of two cores. On a shared Linux machine with autogroup scheduling
(``/proc/sys/kernel/sched_autogroup_enabled``), other sessions' busy processes
take their share of the cores whatever the number of workers; as root,
``echo -15 > /proc/self/autogroup`` before the benchmark (and ``echo 0`` after)
gives this session the cores for the measurement.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path

from physplan.study import Study, plan_study, read_records, reproducible_record, run_study


def _pure(folder: Path) -> dict[str, object]:
    records = {}
    for record in read_records(folder / "runs.jsonl"):
        records[record["key"]] = reproducible_record(record)
    return records


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, default=40, help="runs in the study (seeds 1..N)")
    parser.add_argument("--scenario", default="two-rooms")
    parser.add_argument("--physics", default="pymunk")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--executors", default="local1,local2,dask2", help="NAME+WORKERS, comma-separated")
    args = parser.parse_args()
    study = Study(
        scenarios=(args.scenario,), seeds=tuple(range(1, args.seeds + 1)), physics=(args.physics,), mu=(0.0, 0.5, 1.0)
    )
    plan = plan_study(study)  # checks and imports everything once, as the command does before it starts
    print(f"study: {len(plan.tasks)} runs of {args.scenario} on {args.physics}, μ = 0, 0.5, 1; cores: {os.cpu_count()}")
    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    chosen = [name.strip() for name in args.executors.split(",") if name.strip()]
    times: dict[str, list[float]] = {name: [] for name in chosen}
    answers: dict[str, dict[str, object]] = {}
    with tempfile.TemporaryDirectory(prefix="physplan-study-bench-") as root:
        for repetition in range(args.repeat):
            for name in chosen:
                executor = name.rstrip("0123456789")
                workers = int(name[len(executor) :] or 1)
                folder = Path(root) / f"{name}-{repetition}"
                began = time.perf_counter()
                outcome = run_study(
                    plan.study.model_copy(update={"executor": executor, "workers": workers}), folder, plots=False
                )
                elapsed = time.perf_counter() - began
                assert outcome.ran == len(plan.tasks)
                times[name].append(elapsed)
                answers.setdefault(name, _pure(folder))
                load = " ".join(f"{x:.2f}" for x in os.getloadavg())
                print(
                    f"{name:>8}: {elapsed:7.2f} s  ({elapsed / len(plan.tasks):.2f} s per run; load {load})", flush=True
                )
    reference = next(iter(answers.values()))
    same = all(answer == reference for answer in answers.values())
    print(f"same runs.jsonl records (provenance and timings aside) on every executor: {same}")
    median = {name: statistics.median(values) for name, values in times.items()}
    w = args.workers
    if "local1" in median and f"local{w}" in median:
        print(f"speed-up of {w} local workers over 1: {median['local1'] / median[f'local{w}']:.2f}x (target ≥ 1.7x)")
    if f"local{w}" in median and f"dask{w}" in median:
        overhead = median[f"dask{w}"] - median[f"local{w}"]
        share = overhead / median[f"dask{w}"]
        print(
            f"dask overhead over local, {w} workers: {overhead:+.2f} s = {share:+.1%} of the dask study (target ≤ 10 %)"
        )
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
