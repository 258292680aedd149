"""How repeatable the paper's costs are: ``track`` against ``kpiece1``, over seeds, on both engines.

Usage::

    .venv/bin/python benchmarks/costs.py [--seeds 1-10] [--physics pymunk --physics pybullet]
                                         [--motion track --motion kpiece1] [--skip-balanced]

For each motion planner and engine it runs ``physplan.run("two-rooms", motion=..., physics=...,
seed=s)`` for every seed and prints:

- per plan, the mean and the coefficient of variation (standard deviation over mean, population)
  of the totals C_p [J/s] and C_m [N·m·s];
- per plan, how far the engines' means are apart (|a − b| / mean of the two);
- how often the chosen plan has both the lowest C_p and the lowest C_m (Table I's shape) and
  which plan was chosen;
- propagations and wall time per run (mean), and how many actions fell back to kpiece1;
- for ``track``, every push's contact work Σ F·d against μ·m·g·d (d: the object's displacement);

then the same runs on ``balanced-rooms`` with the default heavy box C and with
``--set box_c.mass=1``: which plan is chosen (light: plan 1, the short route that pushes
box C; heavy: plan 2, the detour);

then ``pick-or-push`` (the scenario asks for one extra level, so that the horizon holds both plans) with the crate at
1, 4 and 8 kg, on every engine that offers ``grasp``: per mass and seed, the plan chosen, each plan's
C_p, C_m and α (or the status that made it infeasible) and the actions that fell back to kpiece1, and
per mass how often each plan was chosen. ``--only pick-or-push`` runs just that part.

Plans are numbered as ``physplan run`` numbers them: on both worlds plan 1 is the paper's plan B
(push box_c) and plan 2 its plan A (push box_a, then box_b). A run takes about 1 s with ``track``
and 3–5 s with ``kpiece1`` on one core. The figures are printed, never asserted on.
"""

from __future__ import annotations

import argparse
import collections
import math
import statistics
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import physplan
from physplan.models import ActionStatus, Report, Scenario


@dataclass(frozen=True)
class Push:
    """One executed push: its object, contact work Σ F·d [J] and μ·m·g·d [J]."""

    object: str
    work: float
    friction_work: float


@dataclass(frozen=True)
class Run:
    """What one ``physplan.run`` gave."""

    physics: str
    motion: str
    seed: int
    best: int | None
    totals: dict[int, tuple[float | None, float | None]]
    shaped: bool
    propagations: int
    seconds: float
    fallbacks: int
    pushes: tuple[Push, ...] = field(default=())


def _seeds(text: str) -> list[int]:
    if "-" in text:
        low, high = text.split("-", 1)
        return list(range(int(low), int(high) + 1))
    return [int(part) for part in text.split(",")]


def lowest_on_both(report: Report) -> bool:
    """Whether the chosen plan has the lowest C_p and the lowest C_m of all feasible plans (Table I's shape)."""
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


def _pushes(report: Report) -> tuple[Push, ...]:
    world = report.world
    assert world is not None
    out = []
    for ev in report.evaluations:
        for outcome in ev.outcomes:
            if outcome.kind != "push" or outcome.status is not ActionStatus.SOLVED:
                continue
            i = outcome.object_index
            if i is None or not outcome.applications:
                continue
            work = sum(a.impulses[i] / a.duration * a.displacements[i] for a in outcome.applications)
            distance = sum(a.displacements[i] for a in outcome.applications)
            out.append(Push(world.movable[i].name, work, world.sliding_force(world.movable[i]) * distance))
    return tuple(out)


def measure(scenario: Scenario, physics: str, motion: str, seed: int) -> Run:
    """Run ``scenario`` once and keep what the tables need."""
    began = time.perf_counter()
    report = physplan.run(scenario, physics=physics, motion=motion, seed=seed)
    seconds = time.perf_counter() - began
    outcomes = [o for ev in report.evaluations for o in ev.outcomes]
    return Run(
        physics=physics,
        motion=motion,
        seed=seed,
        best=report.ranking.best,
        totals={ev.plan_id: (ev.total("push"), ev.total("move")) for ev in report.evaluations},
        shaped=lowest_on_both(report),
        propagations=sum(o.propagations for o in outcomes),
        seconds=seconds,
        fallbacks=sum("fell back" in o.message for o in outcomes),
        pushes=_pushes(report),
    )


def _mean_cv(values: Sequence[float | None]) -> tuple[float, float] | None:
    finite = [v for v in values if v is not None and math.isfinite(v)]
    if not finite or len(finite) < len(values):
        return None
    mean = statistics.fmean(finite)
    return mean, (statistics.pstdev(finite) / mean if mean else 0.0)


def _cell(stats: tuple[float, float] | None) -> str:
    return "        inf        " if stats is None else f"{stats[0]:8.2f} ({100 * stats[1]:4.1f} %)"


def print_costs(runs: Iterable[Run]) -> None:
    """The per-plan table, the engines' agreement, Table I's shape, propagations and times."""
    groups: dict[tuple[str, str], list[Run]] = collections.defaultdict(list)
    for run in runs:
        groups[(run.motion, run.physics)].append(run)
    plans = sorted({pid for group in groups.values() for run in group for pid in run.totals})
    print(f"{'motion':8} {'engine':9} {'plan':>4}  {'C_p mean (CV)':>19}  {'C_m mean (CV)':>19}")
    means: dict[tuple[str, str, int], tuple[float | None, float | None]] = {}
    for (motion, physics), group in sorted(groups.items()):
        for pid in plans:
            cp = _mean_cv([run.totals[pid][0] for run in group])
            cm = _mean_cv([run.totals[pid][1] for run in group])
            means[(motion, physics, pid)] = (cp[0] if cp else None, cm[0] if cm else None)
            print(f"{motion:8} {physics:9} {pid:>4}  {_cell(cp)}  {_cell(cm)}")
    print()
    engines = sorted({physics for _, physics in groups})
    if len(engines) == 2:
        a, b = engines
        print(f"engines' agreement, |{a} − {b}| / mean of the two, of the means")
        for motion in sorted({m for m, _ in groups}):
            for pid in plans:
                parts = []
                for k, name in ((0, "C_p"), (1, "C_m")):
                    x, y = means.get((motion, a, pid), (None, None))[k], means.get((motion, b, pid), (None, None))[k]
                    parts.append(
                        f"{name} {'-':>6}" if x is None or y is None else f"{name} {200 * abs(x - y) / (x + y):5.1f} %"
                    )
                print(f"  {motion:8} plan {pid}: " + "  ".join(parts))
        print()
    print(
        f"{'motion':8} {'engine':9} {'runs':>4} {'chosen':>16} {'Table I shape':>13} {'propagations/run':>16} {'s/run':>6} {'fallbacks':>9}"
    )
    for (motion, physics), group in sorted(groups.items()):
        chosen = collections.Counter(run.best for run in group)
        listing = " ".join(f"{pid}:{count}" for pid, count in sorted(chosen.items(), key=lambda kv: kv[0] or 0))
        shaped = sum(run.shaped for run in group)
        props = statistics.fmean(run.propagations for run in group)
        seconds = statistics.fmean(run.seconds for run in group)
        fallbacks = sum(run.fallbacks for run in group)
        print(
            f"{motion:8} {physics:9} {len(group):>4} {listing:>16} {shaped:>6}/{len(group):<6} {props:>16.0f} "
            f"{seconds:>6.2f} {fallbacks:>9}"
        )


def print_pushes(runs: Iterable[Run]) -> None:
    """Contact work against μ·m·g·d for every push ``track`` made (identical over seeds: the first seed's)."""
    seen: set[tuple[str, str]] = set()
    print("pushes under track: contact work Σ F·d [J] against μ·m·g·d [J]")
    for run in runs:
        if run.motion != "track":
            continue
        for push in run.pushes:
            key = (run.physics, push.object)
            if key in seen:
                continue
            seen.add(key)
            ratio = push.work / push.friction_work if push.friction_work else math.nan
            print(f"  {run.physics:9} {push.object:6} {push.work:7.2f} {push.friction_work:7.2f}  ratio {ratio:.3f}")


PICK_OR_PUSH_MASSES = (1.0, 4.0, 8.0)
"""The crate's masses [kg] measured on pick-or-push: light, the default, and too heavy for the grip."""


@dataclass(frozen=True)
class PickOrPush:
    """One run of pick-or-push: per plan ('push' or 'pick') its (C_p, C_m, α) or why it failed."""

    physics: str
    mass: float
    seed: int
    chosen: str | None
    plans: dict[str, tuple[float | None, float | None, float | None, str]]
    fallbacks: int
    propagations: int


def measure_pick_or_push(physics: str, mass: float, seed: int, motion: str = "track") -> PickOrPush:
    """Run pick-or-push with the crate at ``mass`` [kg] once and keep what the table needs."""
    scenario = physplan.load_scenario("pick-or-push", overrides=[f"crate.mass={mass:g}"])
    report = physplan.run(scenario, physics=physics, motion=motion, seed=seed)
    plans: dict[str, tuple[float | None, float | None, float | None, str]] = {}
    names: dict[int, str] = {}
    for ev in report.evaluations:
        name = "pick" if any(o.kind == "pick" for o in ev.outcomes) else "push"
        names[ev.plan_id] = name
        failed = next((o for o in ev.outcomes if o.status is not ActionStatus.SOLVED), None)
        why = "" if failed is None else f"{failed.status.value} at {failed.action}"
        plans[name] = (ev.total("push"), ev.total("move"), ev.score, why)
    outcomes = [o for ev in report.evaluations for o in ev.outcomes]
    best = report.ranking.best
    return PickOrPush(
        physics=physics,
        mass=mass,
        seed=seed,
        chosen=None if best is None else names[best],
        plans=plans,
        fallbacks=sum("fell back" in o.message for o in outcomes),
        propagations=sum(o.propagations for o in outcomes),
    )


def _number(value: float | None, width: int = 7) -> str:
    return f"{'inf':>{width}}" if value is None else f"{value:{width}.2f}"


def print_pick_or_push(runs: Iterable[PickOrPush]) -> None:
    """Per mass and seed: the plan chosen, each plan's C_p [J/s], C_m [N·m·s] and α, fallbacks; then per mass
    how often each plan was chosen."""
    runs = list(runs)
    print(
        f"{'engine':9} {'mass':>5} {'seed':>4} {'chosen':>6}  {'push: C_p':>9} {'C_m':>7} {'α':>6}"
        f"  {'pick: C_p':>9} {'C_m':>7} {'α':>6}  {'fallbacks':>9} {'props':>6}  pick plan"
    )
    for run in runs:
        push = run.plans.get("push", (None, None, None, "absent"))
        pick = run.plans.get("pick", (None, None, None, "absent"))
        print(
            f"{run.physics:9} {run.mass:5g} {run.seed:>4} {run.chosen or '-':>6}  {_number(push[0], 9)} "
            f"{_number(push[1])} {_number(push[2], 6)}  {_number(pick[0], 9)} {_number(pick[1])} "
            f"{_number(pick[2], 6)}  {run.fallbacks:>9} {run.propagations:>6}  {pick[3] or 'solved'}"
        )
    print()
    groups: dict[tuple[str, float], list[PickOrPush]] = collections.defaultdict(list)
    for run in runs:
        groups[(run.physics, run.mass)].append(run)
    for (physics, mass), group in sorted(groups.items()):
        chosen = collections.Counter(run.chosen for run in group)
        listing = ", ".join(f"{name}: {count}" for name, count in sorted(chosen.items(), key=lambda kv: str(kv[0])))
        fallbacks = sum(run.fallbacks for run in group)
        print(f"  {physics:9} crate {mass:g} kg: chosen {listing} of {len(group)} seeds; {fallbacks} fallbacks")


def _grasping(engines: Sequence[str]) -> list[str]:
    """The engines whose propagator offers ``grasp`` (pick and place need it)."""
    return [name for name in engines if "grasp" in physplan.component("propagator", name).capabilities]


def run_pick_or_push(seeds: Sequence[int], engines: Sequence[str], motions: Sequence[str]) -> None:
    """The pick-or-push part of :func:`main`."""
    able = _grasping(engines)
    for name in engines:
        if name not in able:
            print(f"pick-or-push: propagator {name!r} does not offer grasp (pick and place); skipped")
    for motion in motions:
        print(f"pick-or-push, motion {motion}, seeds {', '.join(map(str, seeds))}, cost paper (μ = 0.5)")
        print_pick_or_push(
            measure_pick_or_push(physics, mass, seed, motion)
            for physics in able
            for mass in PICK_OR_PUSH_MASSES
            for seed in seeds
        )
        print()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", default="1-10")
    parser.add_argument("--physics", action="append", default=None)
    parser.add_argument("--motion", action="append", default=None)
    parser.add_argument("--skip-balanced", action="store_true", help="no balanced-rooms")
    parser.add_argument("--skip-pick-or-push", action="store_true", help="no pick-or-push")
    parser.add_argument("--only", choices=["pick-or-push"], default=None, help="run only that part")
    args = parser.parse_args()
    seeds = _seeds(args.seeds)
    engines = args.physics or ["pymunk", "pybullet"]
    motions = args.motion or ["track", "kpiece1"]
    if args.only == "pick-or-push":
        run_pick_or_push(seeds, engines, motions)
        return

    two_rooms = physplan.load_scenario("two-rooms")
    print(f"two-rooms, seeds {args.seeds}, cost paper (μ = 0.5)", flush=True)
    runs = [measure(two_rooms, physics, motion, seed) for motion in motions for physics in engines for seed in seeds]
    print_costs(runs)
    print()
    print_pushes(runs)
    if not args.skip_balanced:
        print()
        _balanced(args.seeds, seeds, engines, motions)
    if not args.skip_pick_or_push:
        print()
        run_pick_or_push(seeds, engines, motions)


def _balanced(seeds_label: str, seeds: Sequence[int], engines: Sequence[str], motions: Sequence[str]) -> None:
    """The balanced-rooms part of :func:`main`."""
    print(f"balanced-rooms, seeds {seeds_label}: the plan chosen (1: push box_c, the short route; 2: the detour)")
    print(f"{'box C':22} {'motion':8} {'engine':9} {'chosen':>12} {'s/run':>6} {'propagations/run':>16}")
    for label, overrides in (("heavy (default, 6.5 kg)", ()), ("light (mass=1)", ("box_c.mass=1",))):
        scenario = physplan.load_scenario("balanced-rooms", overrides=list(overrides))
        for motion in motions:
            for physics in engines:
                group = [measure(scenario, physics, motion, seed) for seed in seeds]
                chosen = collections.Counter(run.best for run in group)
                listing = " ".join(f"{pid}:{count}" for pid, count in sorted(chosen.items(), key=lambda kv: kv[0] or 0))
                print(
                    f"{label:22} {motion:8} {physics:9} {listing:>12} {statistics.fmean(r.seconds for r in group):6.2f} "
                    f"{statistics.fmean(r.propagations for r in group):16.0f}",
                    flush=True,
                )


if __name__ == "__main__":
    main()
