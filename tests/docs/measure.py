"""Refresh the *measured* parts of the docs: numbers of real physics runs.

Costs of a run depend on the engine versions and the machine, so unlike the generated
regions (``docgen.py``) they are not checked in CI. They live in regions::

    <!-- begin: measured NAME -->
    ...
    <!-- end: measured -->

in the pages of ``docs/`` and in ``README.md``, and this script re-measures them, and redraws
``docs/img/two-rooms.png`` and ``docs/img/sensitivity.png``::

    python tests/docs/measure.py                  # every measurement (about half an hour on one core)
    python tests/docs/measure.py two-rooms detour # only these

Measurements:

``two-rooms``        ``physplan run two-rooms`` (pymunk, track, seed 1, μ = 0.5) in the layout of
                     the paper's Table I, and which plan won; redraws ``docs/img/two-rooms.png``.
``two-rooms-cli``    what ``physplan run two-rooms`` prints.
``two-rooms-readme`` the same, as the README shows it.
``detour``           the terminal table of plan 2 of ``physplan run docs/examples/detour.ttl``.
``physics-decides``  which plan wins over seeds on two-rooms and balanced-rooms, with box C
                     heavy or light and with either reading of the push cost
                     (``benchmarks/two_rooms_seeds.py``'s counts).
``sensitivity``      ``benchmarks/sensitivity.py``: c_p against box C's mass and friction, and the
                     flip on balanced-rooms; redraws ``docs/img/sensitivity.png``.
``study-two-rooms``  what the studies page's 40-run ``physplan study`` prints, and its
                     ``share-mu.png`` as ``docs/img/study-share-mu.png``.
``study-benchmark``  what ``benchmarks/study.py`` prints (without the load averages).
``tamp-benchmark``   what ``benchmarks/tamp.py`` prints: the TAMP benchmark's bundled problems over
                     seeds 1–5 (minutes per problem).
``tamp-benchmark-large`` what ``benchmarks/tamp.py --large`` prints for Hanoi 4, Blocksworld D and E.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
IMAGE = DOCS / "img" / "two-rooms.png"
SENSITIVITY_IMAGE = DOCS / "img" / "sensitivity.png"

_REGION = re.compile(
    r"(?P<begin><!-- begin: measured (?P<name>[\w\-]+) -->\n)(?P<body>.*?)(?P<end><!-- end: measured -->)",
    re.DOTALL,
)


def _cli(*args: str) -> str:
    env = {**os.environ, "COLUMNS": "100", "TERM": "dumb"}
    physplan = Path(sys.executable).parent / "physplan"
    proc = subprocess.run([str(physplan), *args], cwd=ROOT, env=env, capture_output=True, text=True, check=True)
    return proc.stdout


def measure_two_rooms() -> str:
    """The two-rooms run as a Table I layout: per-action costs, totals, α, the winner."""
    import physplan

    report = physplan.run("two-rooms", physics="pymunk", cost="paper", mu=0.5, seed=1)
    by_length = {len(ev.plan.actions): ev for ev in report.evaluations}
    named = [("A", by_length[5]), ("B", by_length[3])]
    width = max(len(ev.outcomes) for _, ev in named)
    rows = ["| Cost | " + " | ".join(["Plan"] + [""] * (width - 1)) + " | Total |", "|---|" + "---|" * width + "---|"]

    def number(value: float | None) -> str:
        return "∞" if value is None else f"{value:.5f}"

    for label, ev in named:
        if label == "B":
            rows.append("| **Cost** | " + " | ".join(["**Plan B**"] + [""] * (width - 1)) + " | **Total** |")
        else:
            rows[0] = rows[0].replace("| Plan |", "| Plan A |", 1)
        for kind, unit, total in (("move", "N·m·s", ev.total("move")), ("push", "J/s", ev.total("push"))):
            cells = [number(cost.get(kind)) if kind in cost else "" for cost in ev.costs]
            cells += [""] * (width - len(cells))
            rows.append(f"| {kind.capitalize()} ({unit}) | " + " | ".join(cells) + f" | {number(total)} |")
        alpha = "infeasible" if ev.score is None else f"**{ev.score:.5f}**"
        rows.append("| Task-feasibility parameter | " + " | ".join([""] * width) + f" | {alpha} |")
    winner = next((label for label, ev in named if ev.plan_id == report.ranking.best), None)
    verdict = {
        "A": "Plan A is chosen, as in the paper.",
        "B": "Plan B is chosen here; the paper chose plan A.",
        None: "No plan is feasible.",
    }[winner]
    version = physplan.__version__
    return (
        f"Measured with physplan {version}: `physplan run two-rooms` (pymunk, motion `track`, seed 1, μ = 0.5).\n\n"
        + "\n".join(rows)
        + f"\n\n{verdict}\n"
    )


def measure_detour() -> str:
    """The terminal table of plan 2 of the worked scenario."""
    out = _cli("run", "docs/examples/detour.ttl")
    lines = out.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("plan 2"))
    end = next(i for i in range(start, len(lines)) if lines[i].startswith("└"))
    table = "\n".join(line.rstrip() for line in lines[start : end + 1])
    return f"```text\n{table}\n```\n"


def _printed_run() -> str:
    return "\n".join(line.rstrip() for line in _cli("run", "two-rooms").splitlines()).strip("\n")


def measure_two_rooms_cli() -> str:
    """What ``physplan run two-rooms`` prints."""
    return f"```text\n$ physplan run two-rooms\n{_printed_run()}\n```\n"


def measure_two_rooms_readme() -> str:
    """What ``physplan run two-rooms`` prints, in the README's plain block."""
    return f"```\n{_printed_run()}\n```\n"


PHYSICS_DECIDES = (
    # (scenario, what-if overrides, cost model, seeds, how the row names box C)
    ("two-rooms", {}, "paper", range(1, 11), "heavy (6.5 kg, μ 0.6)"),
    ("two-rooms", {"box_c.mass": 1.0, "box_c.friction": 0.3}, "paper", range(1, 11), "light (1 kg, μ 0.3)"),
    ("two-rooms", {}, "paper-control", range(1, 11), "heavy (6.5 kg, μ 0.6)"),
    ("balanced-rooms", {}, "paper", range(1, 6), "heavy (6.5 kg, μ 0.6)"),
    ("balanced-rooms", {"box_c.mass": 1.0, "box_c.friction": 0.3}, "paper", range(1, 6), "light (1 kg, μ 0.3)"),
)


def measure_physics_decides() -> str:
    """How often plan A wins, and with both totals lower, per world, box C, cost reading and engine."""
    import physplan

    rows = [
        "| world | box C | cost | engine | plan A chosen | plan B chosen | A has both totals lower |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, overrides, cost, seeds, label in PHYSICS_DECIDES:
        scenario = physplan.load_scenario(name, overrides=overrides)
        for physics in ("pymunk", "pybullet"):
            a_wins = b_wins = lower = 0
            for seed in seeds:
                report = physplan.run(scenario, physics=physics, cost=cost, seed=seed)
                plans = {len(ev.plan.actions): ev for ev in report.evaluations}
                a, b = plans[5], plans[3]
                a_wins += report.ranking.best == a.plan_id
                b_wins += report.ranking.best == b.plan_id
                pa, pb, ma, mb = a.total("push"), b.total("push"), a.total("move"), b.total("move")
                if pa is not None and pb is not None and ma is not None and mb is not None:
                    lower += pa < pb and ma < mb
            n = len(seeds)
            rows.append(f"| `{name}` | {label} | `{cost}` | {physics} | {a_wins}/{n} | {b_wins}/{n} | {lower}/{n} |")
    version = physplan.__version__
    return (
        f"Measured with physplan {version} (the default motion planner `track`, μ = 0.5; seeds 1-10 on two-rooms, "
        "1-5 on balanced-rooms; `python benchmarks/two_rooms_seeds.py --scenario NAME [--set ...] [--cost ...]` "
        "prints every run):\n\n" + "\n".join(rows) + "\n"
    )


def measure_sensitivity() -> str:
    """The tables ``benchmarks/sensitivity.py`` prints (it also redraws the figure)."""
    env = {**os.environ, "COLUMNS": "100", "TERM": "dumb"}
    script = ROOT / "benchmarks" / "sensitivity.py"
    proc = subprocess.run(
        [sys.executable, str(script), "--plot", str(SENSITIVITY_IMAGE)],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    lines = [line.rstrip() for line in proc.stdout.splitlines() if not line.startswith(("drawn:", "("))]
    text = "\n".join(lines).strip("\n")
    return f"```text\n$ python benchmarks/sensitivity.py --plot docs/img/sensitivity.png\n{text}\n```\n"


STUDY = ("study", "two-rooms", "--seeds", "1-20", "--physics", "pymunk,pybullet", "--mu", "0,0.5,1", "--workers", "2")


def measure_study_two_rooms() -> str:
    """What the studies page's ``physplan study`` prints; its choice-share plot goes to docs/img."""
    env = {**os.environ, "COLUMNS": "100", "TERM": "dumb"}
    physplan = Path(sys.executable).parent / "physplan"
    with tempfile.TemporaryDirectory() as folder:
        proc = subprocess.run(
            [str(physplan), *STUDY, "--out", "s/"], cwd=folder, env=env, capture_output=True, text=True, check=True
        )
        shutil.copyfile(Path(folder) / "s" / "share-mu.png", DOCS / "img" / "study-share-mu.png")
    text = "\n".join(line.rstrip() for line in proc.stdout.splitlines()).strip("\n")
    return f"```text\n{text}\n```\n"


def measure_study_benchmark() -> str:
    """What ``benchmarks/study.py`` prints, without the load averages (they say when, not what)."""
    proc = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / "study.py"), "--repeat", "3"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    )
    lines = [re.sub(r"; load [\d. ]+\)", ")", line) for line in proc.stdout.splitlines()]
    kept = [line for line in lines if not line.startswith("load average")]
    return "```text\n" + "\n".join(kept) + "\n```\n"


def measure_tamp_benchmark() -> str:
    """What ``benchmarks/tamp.py`` prints for the bundled problems over seeds 1–5 (long: minutes per run)."""
    proc = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / "tamp.py")],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    )
    return "```text\n" + proc.stdout.rstrip("\n") + "\n```\n"


def measure_tamp_benchmark_large() -> str:
    """What ``benchmarks/tamp.py --large`` prints for Hanoi 4, Blocksworld D and E over seeds 1–3."""
    command = [sys.executable, str(ROOT / "benchmarks" / "tamp.py"), "--large"]
    command += ["--only", "hanoi4,blocksworldD,blocksworldE"]
    proc = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, check=True)
    return "```text\n" + proc.stdout.rstrip("\n") + "\n```\n"


MEASUREMENTS: dict[str, Callable[[], str]] = {
    "two-rooms": measure_two_rooms,
    "two-rooms-cli": measure_two_rooms_cli,
    "two-rooms-readme": measure_two_rooms_readme,
    "detour": measure_detour,
    "physics-decides": measure_physics_decides,
    "sensitivity": measure_sensitivity,
    "study-two-rooms": measure_study_two_rooms,
    "study-benchmark": measure_study_benchmark,
    "tamp-benchmark": measure_tamp_benchmark,
    "tamp-benchmark-large": measure_tamp_benchmark_large,
}


def main(argv: list[str]) -> int:
    """Re-measure the regions named in ``argv`` (default: all) of every page; redraw the plots they own."""
    wanted = set(argv) or set(MEASUREMENTS)
    unknown = sorted(wanted - set(MEASUREMENTS))
    if unknown:
        print(f"unknown measurements: {', '.join(unknown)}; known: {', '.join(MEASUREMENTS)}", file=sys.stderr)
        return 2
    done: dict[str, str] = {}

    def measured(match: re.Match[str]) -> str:
        name = match["name"]
        if name not in wanted:
            return match[0]
        if name not in done:  # a measurement shown on several pages runs once
            done[name] = MEASUREMENTS[name]()
        return match["begin"] + done[name] + match["end"]

    for page in [ROOT / "README.md", *sorted(DOCS.rglob("*.md"))]:
        text = page.read_text(encoding="utf-8")
        new = _REGION.sub(measured, text)
        if new != text:
            page.write_text(new, encoding="utf-8")
            print(f"measured: {page.relative_to(ROOT)}")
    if "two-rooms" in wanted:
        _cli("run", "two-rooms", "--plot", str(IMAGE))
        print(f"drawn: {IMAGE.relative_to(ROOT)}")
    if "sensitivity" in done:
        print(f"drawn: {SENSITIVITY_IMAGE.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
