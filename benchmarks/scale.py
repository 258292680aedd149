"""How the cost of a run grows with the world: exhaustive against best-first on generated scenario families.

For each family, size and seed the script writes the world
(``physplan generate``), counts its task plans, and runs it once per search
mode, each run in a fresh process (so CPU time is the run's own, workers
included) with the same cost model: the paper's α normalised by the plans'
floors (``-o cost.normaliser=floor``), the ranking a search can be exact for.
It records, per run, the actions of the plans' prefix tree, the actions
played and shared, the propagations spent, wall and CPU time, the chosen plan
and whether it is proven; then whether the two modes chose the same plan, and
whether the paper's α (maxima over the plans' played-out costs, repriced from
the exhaustive run without physics) chooses that plan too.

A run that outlasts ``--time-limit`` is stopped by physplan itself
(``--time-limit``) with the best plan so far, marked not proven: the table
says ``>LIMIT`` and how many plans it had decided.

Run from the project root::

    .venv/bin/python benchmarks/scale.py                       # the default sizes, seeds 1-3
    .venv/bin/python benchmarks/scale.py --sizes 3x8 --seeds 1,2,3,4,5 --modes best-first
    .venv/bin/python benchmarks/scale.py --table results.jsonl # print the table of earlier results

Results are appended to ``--out`` (JSON lines, one per run) as they come, so
an interrupted benchmark keeps what it measured; ``--plot`` draws wall time
against task plans on log axes, one line per mode, from all the results in
the file. The machine's load average is printed first: the figures are only
comparable on a quiet machine.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
PYTHON = sys.executable
COST = ["-o", "cost.normaliser=floor"]

DEFAULT_SIZES = "2x3,2x8,3x3,3x5,3x8,4x5,4x8"


def _physplan(*args: str, timeout: float | None = None) -> tuple[subprocess.CompletedProcess[str], float, float]:
    """Run ``python -m physplan ARGS``; (process, wall [s], CPU [s] of the child and its workers)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    began = time.perf_counter()
    proc = subprocess.run(
        [PYTHON, "-m", "physplan", *args], capture_output=True, text=True, timeout=timeout, check=False, cwd=ROOT
    )
    wall = time.perf_counter() - began
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return proc, wall, cpu


def _plans(path: Path) -> int:
    proc, _, _ = _physplan("plans", str(path), "--count")
    # "NAME: solved, horizon T, N plans, ..."
    for part in proc.stdout.split(","):
        if part.strip().endswith("plans"):
            return int(part.split()[0])
    raise RuntimeError(f"cannot count the plans of {path}: {proc.stdout} {proc.stderr}")


def _alpha_choice(report_path: Path) -> int | None:
    """The plan the paper's α (maxima over the played-out costs) chooses, repriced from a report."""
    import physplan
    from physplan.models import Report

    report = Report.from_json(report_path)
    return physplan.reprice(report, normaliser="max").ranking.best


def measure(
    family: str, rooms: int, corridors: int, *, boxes: int, seed: int, modes: list[str], limit: float, workers: int
) -> list[dict[str, Any]]:
    """Every mode on one generated world; one record per run."""
    rows: list[dict[str, Any]] = []
    with tempfile.TemporaryDirectory() as folder:
        world = Path(folder) / f"{family}-r{rooms}-k{corridors}-b{boxes}-s{seed}.ttl"
        generated = _physplan(
            "generate",
            family,
            "--rooms",
            str(rooms),
            "--corridors",
            str(corridors),
            "--boxes",
            str(boxes),
            "--seed",
            str(seed),
            "--out",
            str(world),
        )[0]
        if generated.returncode != 0:
            raise RuntimeError(generated.stderr)
        plans = _plans(world)
        for mode in modes:
            out = Path(folder) / f"{mode}.json"
            args = ["run", str(world), "--search", mode, "--seed", "1", "--workers", str(workers), *COST]
            args += ["--time-limit", str(limit), "--json", str(out), "-q"]
            proc, wall, cpu = _physplan(*args)
            if proc.returncode not in (0, 1):
                raise RuntimeError(f"{mode} on {world.name}: {proc.stderr.strip()}")
            report = json.loads(out.read_text())
            search = report["search"]
            row = {
                "family": family,
                "rooms": rooms,
                "corridors": corridors,
                "boxes": boxes,
                "seed": seed,
                "plans": plans,
                "mode": mode,
                "workers": workers,
                "best": report["best"],
                "complete": search["complete"],
                "proven": search["proven"],
                "decided": plans - search["not_reached"],
                "actions": search["actions"],
                "played": search["played"],
                "shared": search["shared"],
                "propagations": search["propagations"],
                "evaluated": search["evaluated"],
                "infeasible": search["infeasible"],
                "nogood": search["nogood"],
                "bound": search["bound"],
                "violations": len(search["floor_violations"]),
                "wall": wall,
                "cpu": cpu,
                "limit": limit,
            }
            if mode == "exhaustive" and search["complete"]:
                row["alpha_best"] = _alpha_choice(out)
            rows.append(row)
    return rows


def _key(row: dict[str, Any]) -> tuple[Any, ...]:
    return (row["family"], row["rooms"], row["corridors"], row["boxes"], row["seed"])


def table(rows: list[dict[str, Any]]) -> str:
    """The results as a Markdown table: one line per world, both modes side by side."""
    worlds: dict[tuple[Any, ...], dict[str, dict[str, Any]]] = defaultdict(dict)
    for row in rows:
        worlds[_key(row)][row["mode"]] = row
    lines = [
        "| world | seed | plans | mode | actions played / shared | propagations | wall [s] | CPU [s] | chosen "
        "| same | α chooses |",
        "|---|---|---:|---|---:|---:|---:|---:|---|---|---|",
    ]

    def time_of(row: dict[str, Any], key: str) -> str:
        if not row["complete"]:
            return f">{row['limit']:g}"
        return f"{row[key]:.1f}"

    for key in sorted(worlds):
        modes = worlds[key]
        family, rooms, corridors, boxes, seed = key
        ex, bf = modes.get("exhaustive"), modes.get("best-first")
        same = ""
        if ex is not None and bf is not None:
            agree = "yes" if ex["best"] == bf["best"] else "**no**"
            same = agree if ex["complete"] and bf["complete"] else "n/a"
        alpha = ""
        if ex is not None and ex.get("alpha_best") is not None:
            alpha = "same" if ex["alpha_best"] == ex["best"] else f"plan {ex['alpha_best']}"
        for mode in ("exhaustive", "best-first"):
            row = modes.get(mode)
            if row is None:
                continue
            chosen = f"{row['best']}" + ("" if row["proven"] else " (not proven)")
            if not row["complete"]:
                chosen += f", {row['decided']}/{row['plans']} decided"
            lines.append(
                f"| {family} R{rooms} K{corridors} B{boxes} | {seed} | {row['plans']} | {mode} "
                f"| {row['played']} / {row['shared']} | {row['propagations']} | {time_of(row, 'wall')} "
                f"| {time_of(row, 'cpu')} | {chosen} | {same if mode == 'best-first' else ''} "
                f"| {alpha if mode == 'exhaustive' else ''} |"
            )
    return "\n".join(lines)


def summary(rows: list[dict[str, Any]]) -> str:
    """Per size: the ratio of propagations and of wall time, exhaustive over best-first, over the seeds."""
    worlds: dict[tuple[Any, ...], dict[str, dict[str, Any]]] = defaultdict(dict)
    for row in rows:
        worlds[_key(row)][row["mode"]] = row
    sizes: dict[tuple[Any, ...], list[tuple[float, float, bool]]] = defaultdict(list)
    for key, modes in worlds.items():
        ex, bf = modes.get("exhaustive"), modes.get("best-first")
        if ex is None or bf is None or not ex["complete"] or not bf["complete"]:
            continue
        ratio = ex["propagations"] / max(1, bf["propagations"])
        sizes[key[:4]].append((ratio, ex["wall"] / max(1e-9, bf["wall"]), ex["best"] == bf["best"]))
    lines = [
        "| world | seeds | propagations exhaustive / best-first (min–max) | wall (min–max) | same choice |",
        "|---|---:|---|---|---|",
    ]
    for key in sorted(sizes):
        ratios = sizes[key]
        family, rooms, corridors, boxes = key
        props = [r[0] for r in ratios]
        walls = [r[1] for r in ratios]
        same = sum(r[2] for r in ratios)
        lines.append(
            f"| {family} R{rooms} K{corridors} B{boxes} | {len(ratios)} | {min(props):.1f}–{max(props):.1f}× "
            f"| {min(walls):.1f}–{max(walls):.1f}× | {same}/{len(ratios)} |"
        )
    return "\n".join(lines)


def growth(rows: list[dict[str, Any]]) -> str:
    """The least-squares slope of log(wall) against log(plans) per mode (complete runs): time ∝ plans^slope."""
    lines = []
    for mode in ("exhaustive", "best-first"):
        points = [
            (math.log(r["plans"]), math.log(max(r["wall"], 1e-3)))
            for r in rows
            if r["mode"] == mode and r["complete"] and r["plans"] > 1
        ]
        if len(points) < 2:
            continue
        mx = sum(x for x, _ in points) / len(points)
        my = sum(y for _, y in points) / len(points)
        sxx = sum((x - mx) ** 2 for x, _ in points)
        if sxx == 0:
            continue
        slope = sum((x - mx) * (y - my) for x, y in points) / sxx
        lines.append(f"{mode}: wall time ∝ plans^{slope:.2f} ({len(points)} complete runs)")
    return "\n".join(lines)


def plot(rows: list[dict[str, Any]], path: Path) -> None:
    """Wall time against task plans, log axes, one series per mode (an unfinished run at its limit, hollow)."""
    from matplotlib.figure import Figure

    figure = Figure(figsize=(6.4, 4.2), layout="constrained")
    axes = figure.add_subplot()
    for mode, marker in (("exhaustive", "o"), ("best-first", "s")):
        done = [(r["plans"], r["wall"]) for r in rows if r["mode"] == mode and r["complete"]]
        stopped = [(r["plans"], r["wall"]) for r in rows if r["mode"] == mode and not r["complete"]]
        if done:
            axes.scatter(*zip(*done, strict=True), marker=marker, label=mode)
        if stopped:
            axes.scatter(
                *zip(*stopped, strict=True),
                marker=marker,
                facecolors="none",
                edgecolors="grey",
                label=f"{mode} (stopped)",
            )
    axes.set_xscale("log")
    axes.set_yscale("log")
    axes.set_xlabel("task plans")
    axes.set_ylabel("wall time [s]")
    axes.set_title("corridors family: time against plans (2 busy cores)")
    axes.grid(True, which="both", alpha=0.3)
    axes.legend()
    figure.savefig(path, dpi=120)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--family", default="corridors")
    parser.add_argument("--sizes", default=DEFAULT_SIZES, help="RxK pairs: rooms x corridors per wall")
    parser.add_argument("--boxes", type=int, default=1)
    parser.add_argument("--seeds", default="1,2,3")
    parser.add_argument("--modes", default="exhaustive,best-first")
    parser.add_argument("--time-limit", type=float, default=600.0, help="per run [s] (physplan's --time-limit)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "scale-results.jsonl")
    parser.add_argument("--plot", type=Path, default=None, help="draw time against plans (PNG)")
    parser.add_argument("--table", action="store_true", help="only print the table of the results in --out")
    args = parser.parse_args()
    if not args.table:
        print(f"load average: {os.getloadavg()}", flush=True)
        for size in args.sizes.split(","):
            rooms, corridors = (int(v) for v in size.lower().split("x"))
            for seed in (int(s) for s in args.seeds.split(",")):
                rows = measure(
                    args.family,
                    rooms,
                    corridors,
                    boxes=args.boxes,
                    seed=seed,
                    modes=args.modes.split(","),
                    limit=args.time_limit,
                    workers=args.workers,
                )
                with args.out.open("a") as stream:
                    for row in rows:
                        stream.write(json.dumps(row) + "\n")
                for row in rows:
                    print(
                        f"R{rooms} K{corridors} seed {seed}: {row['plans']} plans, {row['mode']}: best {row['best']} "
                        f"proven {row['proven']}, {row['played']} played, {row['propagations']} propagations, "
                        f"{row['wall']:.1f} s wall, {row['cpu']:.1f} s CPU",
                        flush=True,
                    )
    rows = [json.loads(line) for line in args.out.read_text().splitlines() if line.strip()]
    print(table(rows))
    print()
    print(summary(rows))
    print()
    print(growth(rows))
    if args.plot is not None:
        plot(rows, args.plot)
        print(f"plot: {args.plot}")


if __name__ == "__main__":
    main()
