"""Refresh the *measured* parts of the docs: numbers of real physics runs.

Costs of a run depend on the engine versions and the machine, so unlike the generated
regions (``docgen.py``) they are not checked in CI. They live in regions::

    <!-- begin: measured NAME -->
    ...
    <!-- end: measured -->

and this script re-measures them, and redraws ``docs/img/two-rooms.png``::

    python tests/docs/measure.py

Measurements:

``two-rooms``   ``physplan run two-rooms`` (pymunk, KPIECE1, seed 1, μ = 0.5) in the layout of
                the paper's Table I, and which plan won.
``two-rooms-cli``  what ``physplan run two-rooms`` prints.
``detour``      the terminal table of plan 2 of ``physplan run docs/examples/detour.ttl``.
``study-two-rooms``  what the studies page's 40-run ``physplan study`` prints, and its
                ``share-mu.png`` as ``docs/img/study-share-mu.png``.
``study-benchmark``  what ``benchmarks/study.py`` prints (without the load averages).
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

    report = physplan.run("two-rooms", physics="pymunk", motion="kpiece1", cost="paper", mu=0.5, seed=1)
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
        for kind, unit, total in (("move", "N·m·s", ev.move_cost), ("push", "J/s", ev.push_cost)):
            cells = [
                number(cost) if outcome.kind.value == kind else ""
                for outcome, cost in zip(ev.outcomes, ev.costs, strict=True)
            ]
            cells += [""] * (width - len(cells))
            rows.append(f"| {kind.capitalize()} ({unit}) | " + " | ".join(cells) + f" | {number(total)} |")
        alpha = "infeasible" if ev.alpha is None else f"**{ev.alpha:.5f}**"
        rows.append("| Task-feasibility parameter | " + " | ".join([""] * width) + f" | {alpha} |")
    winner = next((label for label, ev in named if ev.plan_id == report.ranking.best), None)
    verdict = {
        "A": "Plan A is chosen, as in the paper.",
        "B": "Plan B is chosen here; the paper chose plan A.",
        None: "No plan is feasible.",
    }[winner]
    version = physplan.__version__
    return (
        f"Measured with physplan {version}: `physplan run two-rooms` (pymunk, KPIECE1, seed 1, μ = 0.5).\n\n"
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


def measure_two_rooms_cli() -> str:
    """What ``physplan run two-rooms`` prints."""
    text = "\n".join(line.rstrip() for line in _cli("run", "two-rooms").splitlines()).strip("\n")
    return f"```text\n$ physplan run two-rooms\n{text}\n```\n"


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
        [sys.executable, str(ROOT / "benchmarks" / "study.py")], cwd=ROOT, capture_output=True, text=True, check=True
    )
    lines = [re.sub(r"; load [\d. ]+\)", ")", line) for line in proc.stdout.splitlines()]
    kept = [line for line in lines if not line.startswith("load average")]
    return "```text\n" + "\n".join(kept) + "\n```\n"


MEASUREMENTS: dict[str, Callable[[], str]] = {
    "two-rooms": measure_two_rooms,
    "two-rooms-cli": measure_two_rooms_cli,
    "detour": measure_detour,
    "study-two-rooms": measure_study_two_rooms,
    "study-benchmark": measure_study_benchmark,
}


def main() -> int:
    """Re-measure every region of every page and redraw the two-rooms plot."""
    for page in sorted(DOCS.rglob("*.md")):
        text = page.read_text(encoding="utf-8")
        new = _REGION.sub(lambda m: m["begin"] + MEASUREMENTS[m["name"]]() + m["end"], text)
        if new != text:
            page.write_text(new, encoding="utf-8")
            print(f"measured: {page.relative_to(ROOT)}")
    _cli("run", "two-rooms", "--plot", str(IMAGE))
    print(f"drawn: {IMAGE.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
