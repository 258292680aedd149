"""How the paper's push cost and the chosen plan follow box C's mass and friction.

Usage::

    .venv/bin/python benchmarks/sensitivity.py [--seeds 1-60] [--flip-seeds 1-10]
                                               [--physics pymunk --physics pybullet]
                                               [--mass-friction 0.3] [--plot docs/img/sensitivity.png]

Three measurements on ``balanced-rooms`` (two routes of about equal length), the
world changed only by what-if overrides of box C (``--set box_c.mass=...``):

1. **c_p against mass.** Box C's push out of corridor2 alone (the robot at rest
   in the middle of m_c, KPIECE1, default budget), for masses 1–7 kg at
   μ = 0.3 (``--mass-friction``), one run per seed: the median and
   interquartile range of c_p with the force on the object (the ``paper`` cost)
   and with the control force (``paper-control``), and the median contact work
   Σ F_k·d_k [J] next to μ·m·g·d.
2. **c_p against friction.** The same push at 4 kg for μ = 0.1 ... 0.9, which
   takes the force needed from 4 N to 35 N of the robot's 40 N.
3. **The flip.** ``physplan run balanced-rooms`` (paper cost, μ = 0.5) for box
   C's mass 1–7 kg at friction 0.5, one run per seed of ``--flip-seeds``: how
   often plan A (push A and B, the longer way) is chosen, and the flip mass: the
   lightest mass at which plan A is chosen in at least half the seeds.

It prints the tables, says whether each engine's median c_p rises with mass (and
where it does not), and draws the figure (``--plot``). One push costs 0.2–2 s
and one run 1–4 s on one core; the defaults take about seven minutes for both
engines. ``--parts mass`` (or ``friction``, ``flip``) runs only some.
"""

from __future__ import annotations

import argparse
import itertools
import statistics
import time
from collections.abc import Sequence
from pathlib import Path

import physplan
from physplan.actions.requests import motion_request
from physplan.models import ActionStatus, GroundAction
from physplan.physics.playout import ActionTask, evaluate_action
from physplan_pushing.terms import contact_power, control_power

SCENARIO = "balanced-rooms"
PUSH_C = GroundAction.parse("(push robot box_c m_c corridor2 p5 p3)")
MASSES = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0)
FLIP_FRICTION = 0.5
FRICTIONS = (0.1, 0.3, 0.5, 0.7, 0.9)
FRICTION_MASS = 4.0
PLAN_A_LENGTH = 5  # plan A pushes box_a and box_b (5 actions); plan B pushes box_c (3 actions)


def _seeds(text: str) -> list[int]:
    if "-" in text:
        low, high = text.split("-", 1)
        return list(range(int(low), int(high) + 1))
    return [int(part) for part in text.split(",")]


def _quartiles(values: Sequence[float]) -> tuple[float, float, float]:
    """(first quartile, median, third quartile); NaN for no values."""
    if not values:
        nan = float("nan")
        return nan, nan, nan
    if len(values) == 1:
        return values[0], values[0], values[0]
    q1, q2, q3 = statistics.quantiles(values, n=4, method="inclusive")
    return q1, q2, q3


def _cell(values: Sequence[float]) -> str:
    q1, median, q3 = _quartiles(values)
    return f"{median:6.1f} [{q1:5.1f}, {q3:5.1f}]"


class PushSamples:
    """c_p (both readings) and contact work of one push, over seeds."""

    def __init__(self) -> None:
        self.contact: list[float] = []
        self.control: list[float] = []
        self.work: list[float] = []
        self.distance: list[float] = []
        self.failed = 0


def measure_push(physics: str, mass: float, friction: float, seeds: Sequence[int]) -> PushSamples:
    """Box C pushed out of corridor2 from rest in m_c, once per seed."""
    scenario = physplan.load_scenario(SCENARIO, overrides={"box_c.mass": mass, "box_c.friction": friction})
    world = scenario.world
    assert world is not None
    m_c = world.region("m_c").pose
    state = list(world.initial_state())
    state[0], state[1] = m_c.x, m_c.y
    index = world.movable_index("box_c")
    samples = PushSamples()
    for seed in seeds:
        # the core's own single-action path: fresh components, reset and set to the state, outcome checked
        task = ActionTask(request=motion_request(scenario, PUSH_C, state, seed=seed), physics=physics, motion="kpiece1")
        outcome = evaluate_action(task)
        if outcome.status is not ActionStatus.SOLVED:
            samples.failed += 1
            continue
        apps = outcome.applications
        samples.contact.append(contact_power(apps, index))
        samples.control.append(control_power(apps, index))
        samples.work.append(sum(a.impulses[index] / a.duration * a.displacements[index] for a in apps))
        samples.distance.append(sum(a.displacements[index] for a in apps))
    return samples


def flip_shares(physics: str, seeds: Sequence[int]) -> dict[float, int]:
    """Mass → in how many of ``seeds`` plan A is chosen on balanced-rooms."""
    shares: dict[float, int] = {}
    for mass in MASSES:
        scenario = physplan.load_scenario(SCENARIO, overrides={"box_c.mass": mass, "box_c.friction": FLIP_FRICTION})
        chosen = 0
        for seed in seeds:
            report = physplan.run(scenario, physics=physics, seed=seed)
            best = report.best
            chosen += best is not None and len(best.plan.actions) == PLAN_A_LENGTH
        shares[mass] = chosen
    return shares


def flip_mass(shares: dict[float, int], runs: int) -> float | None:
    """The lightest mass at which plan A is chosen in at least half of ``runs``, or None."""
    for mass in sorted(shares):
        if 2 * shares[mass] >= runs:
            return mass
    return None


def _trend(physics: str, samples: Sequence[PushSamples]) -> str:
    """Whether the median c_p rises from mass to mass, and where it does not."""
    contact = [_quartiles(s.contact) for s in samples]
    control = [_quartiles(s.control)[1] for s in samples]
    falls = [
        f"{a:g}→{b:g} kg ({qa[1]:.1f} → {qb[1]:.1f}, {'within' if qb[2] >= qa[1] else 'beyond'} the IQR)"
        for (a, qa), (b, qb) in itertools.pairwise(zip(MASSES, contact, strict=True))
        if qb[1] <= qa[1]
    ]
    first, last = contact[0][1], contact[-1][1]
    rises = "yes" if not falls else "not at every step: it falls " + ", ".join(falls)
    return (
        f"{physics}: median c_p with the force on the box rises with mass: {rises}; "
        f"{first:.1f} → {last:.1f} J/s (×{last / first:.1f}) from {MASSES[0]:g} to {MASSES[-1]:g} kg. "
        f"With the control force: {control[0]:.1f} → {control[-1]:.1f} J/s"
    )


def _plot(
    path: Path,
    by_mass: dict[str, list[PushSamples]],
    by_friction: dict[str, list[PushSamples]],
    shares: dict[str, dict[float, int]],
    flip_runs: int,
    *,
    mass_friction: float,
) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colours = {"pymunk": "tab:blue", "pybullet": "tab:orange"}
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.4))
    for ax, xs, table, xlabel, title in (
        (axes[0], MASSES, by_mass, "mass of box C [kg]", f"c_p against mass (μ = {mass_friction:g})"),
        (
            axes[1],
            FRICTIONS,
            by_friction,
            "friction coefficient μ of box C",
            f"c_p against friction ({FRICTION_MASS:g} kg)",
        ),
    ):
        for physics, samples in table.items():
            colour = colours.get(physics, "tab:gray")
            for reading, style, label in (("contact", "-", "force on the box"), ("control", "--", "control force")):
                quartiles = [_quartiles(getattr(s, reading)) for s in samples]
                ax.plot(
                    xs, [q[1] for q in quartiles], style, color=colour, marker="o", ms=3, label=f"{physics}, {label}"
                )
                if reading == "contact":
                    ax.fill_between(xs, [q[0] for q in quartiles], [q[2] for q in quartiles], color=colour, alpha=0.2)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("push cost c_p [J/s] (median, IQR shaded)")
        ax.set_title(title)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    ax = axes[2]
    for physics, per_mass in shares.items():
        ax.plot(
            list(per_mass),
            [100 * c / flip_runs for c in per_mass.values()],
            "-o",
            color=colours.get(physics, "tab:gray"),
            label=physics,
        )
    ax.axhline(50, color="#999999", lw=0.8)
    ax.set_ylim(-5, 105)
    ax.set_xlabel("mass of box C [kg]")
    ax.set_ylabel(f"plan A chosen [% of {flip_runs} seeds]")
    ax.set_title(f"balanced-rooms: the choice flips (box C's μ = {FLIP_FRICTION})")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", default="1-60", help="seeds of the c_p sweeps (default 1-60)")
    parser.add_argument("--flip-seeds", default="1-10", help="seeds of the flip runs (default 1-10)")
    parser.add_argument("--mass-friction", type=float, default=0.3, help="box C's μ in the mass sweep (0.3)")
    parser.add_argument("--physics", action="append", default=None)
    parser.add_argument("--plot", default=None, metavar="FILE", help="draw the figure (.png/.svg); needs every part")
    parser.add_argument("--parts", default="mass,friction,flip", help="which measurements (default: all three)")
    args = parser.parse_args()
    seeds, flip_seeds = _seeds(args.seeds), _seeds(args.flip_seeds)
    engines = args.physics or ["pymunk", "pybullet"]
    g = physplan.load_scenario(SCENARIO).world.gravity  # type: ignore[union-attr]
    began = time.perf_counter()

    by_mass: dict[str, list[PushSamples]] = {}
    by_friction: dict[str, list[PushSamples]] = {}
    shares: dict[str, dict[float, int]] = {}
    parts = set(args.parts.split(","))
    for physics in engines:
        if "mass" in parts:
            by_mass[physics] = [measure_push(physics, m, args.mass_friction, seeds) for m in MASSES]
        if "friction" in parts:
            by_friction[physics] = [measure_push(physics, FRICTION_MASS, mu, seeds) for mu in FRICTIONS]
        if "flip" in parts:
            shares[physics] = flip_shares(physics, flip_seeds)

    print(f"{SCENARIO}: box C pushed out of corridor2 from rest, KPIECE1, seeds {args.seeds}")
    print("c_p [J/s], median [first quartile, third quartile]; work Σ F·d [J] against μ·m·g·d")
    for title, xs, table, label in (
        (f"against mass, μ = {args.mass_friction:g}", MASSES, by_mass, "mass [kg]"),
        (f"against friction, {FRICTION_MASS:g} kg", FRICTIONS, by_friction, "μ"),
    ):
        if not table:
            continue
        print(f"\n{title}")
        for physics in engines:
            print(f"  {physics}")
            print(
                f"  {label:>9} {'μ·m·g [N]':>9}  {'c_p force on box':>22}  {'c_p control force':>22}  "
                f"{'work [J]':>9} {'μ·m·g·d [J]':>11}  failed"
            )
            for x, samples in zip(xs, table[physics], strict=True):
                mass, mu = (x, args.mass_friction) if table is by_mass else (FRICTION_MASS, x)
                force = mu * mass * g
                work = statistics.median(samples.work) if samples.work else float("nan")
                ideal = force * statistics.median(samples.distance) if samples.distance else float("nan")
                print(
                    f"  {x:9.1f} {force:9.1f}  {_cell(samples.contact):>22}  {_cell(samples.control):>22}  "
                    f"{work:9.1f} {ideal:11.1f}  {samples.failed}"
                )
    print()
    for physics in engines if by_mass else ():
        print(_trend(physics, by_mass[physics]))
    if shares:
        _print_flip(shares, engines, args.flip_seeds, len(flip_seeds), g)
    if args.plot and by_mass and by_friction and shares:
        _plot(Path(args.plot), by_mass, by_friction, shares, len(flip_seeds), mass_friction=args.mass_friction)
        print(f"drawn: {args.plot}")
    print(f"({time.perf_counter() - began:.0f} s)")


def _print_flip(shares: dict[str, dict[float, int]], engines: Sequence[str], label: str, runs: int, g: float) -> None:
    print(
        f"\nbalanced-rooms, physplan run (paper cost, μ = 0.5), box C at friction {FLIP_FRICTION}: "
        f"plan A chosen in how many of seeds {label}"
    )
    print("  mass [kg]  " + "  ".join(f"{m:4g}" for m in MASSES))
    for physics in engines:
        print(f"  {physics:9}  " + "  ".join(f"{shares[physics][m]:4d}" for m in MASSES))
    for physics in engines:
        flip = flip_mass(shares[physics], runs)
        where = (
            "no mass (plan B wins at every mass)"
            if flip is None
            else f"{flip:g} kg (μ·m·g = {FLIP_FRICTION * flip * g:.1f} N)"
        )
        print(f"{physics}: plan A is first chosen in at least half the seeds at {where}")


if __name__ == "__main__":
    main()
