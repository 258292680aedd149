"""Ctrl-C, SIGTERM and killed processes during ``physplan run --workers 2``: clean exits, no orphans.

Each case starts a real run in its own session, waits until its two worker
processes exist, delivers the signal and checks the exit status, the one line
on stderr and that no worker outlives physplan by more than 2 s.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="process-tree checks read /proc")


@pytest.fixture(scope="module")
def blocked(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Two-rooms with both corridors walled off at their east ends: every push searches its whole (large)
    budget in vain, so the two workers stay busy for a minute whatever the machine."""
    import physplan

    world = physplan.load_scenario("two-rooms").world
    assert world is not None
    walls = []
    for name in ("corridor1", "corridor2"):
        corridor = world.region(name)
        x = corridor.pose.x + corridor.shape.size_x / 2 - 0.1  # type: ignore[union-attr]
        height = corridor.shape.size_y  # type: ignore[union-attr]
        walls.append(
            f":blocker_{name} a pp:FixedObject ; pp:x {x} ; pp:y {corridor.pose.y} ; pp:sizeX 0.1 ; pp:sizeY {height} ."
        )
    text = physplan.bundled_scenarios()["two-rooms"].read_text(encoding="utf-8")
    path = tmp_path_factory.mktemp("blocked") / "blocked.ttl"
    path.write_text(text + "\n" + "\n".join(walls) + "\n", encoding="utf-8")
    return path


def _args(scenario: Path) -> list[str]:
    return ["run", str(scenario), "--workers", "2", "--quiet", "--budget", "400000", "--seed", "3"]


def _children(pid: int) -> list[int]:
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                found.append(int(entry.name))
    return found


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def _start(scenario: Path) -> tuple[subprocess.Popen[str], list[int]]:
    proc = subprocess.Popen(
        [sys.executable, "-m", "physplan", *_args(scenario)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        workers = _children(proc.pid)
        if len(workers) >= 2:
            time.sleep(0.5)  # let them start computing
            return proc, workers
        if proc.poll() is not None:
            break
        time.sleep(0.05)
    proc.kill()
    _, err = proc.communicate()
    raise AssertionError(f"the run did not start two workers: {err[-2000:]}")


def _no_orphans(workers: list[int]) -> None:
    deadline = time.monotonic() + 2.0
    while time.monotonic() < deadline and any(_alive(w) for w in workers):
        time.sleep(0.05)
    assert not [w for w in workers if _alive(w)], "a worker outlived physplan by more than 2 s"


@pytest.mark.parametrize(
    ("deliver", "status", "line"),
    [
        (lambda proc: os.killpg(proc.pid, signal.SIGINT), 130, "physplan: interrupted"),
        (lambda proc: proc.send_signal(signal.SIGINT), 130, "physplan: interrupted"),
        (lambda proc: proc.send_signal(signal.SIGTERM), 143, "physplan: terminated"),
        (lambda proc: os.killpg(proc.pid, signal.SIGTERM), 143, "physplan: terminated"),
    ],
    ids=["ctrl-c-to-the-group", "sigint-to-physplan", "sigterm-to-physplan", "sigterm-to-the-group"],
)
def test_interrupts_end_physplan_and_its_workers(blocked: Path, deliver, status: int, line: str) -> None:  # type: ignore[no-untyped-def]
    proc, workers = _start(blocked)
    deliver(proc)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == status, err
    assert err.strip().splitlines() == [line]
    _no_orphans(workers)


def test_a_killed_worker_is_one_line_and_leaves_no_orphan(blocked: Path) -> None:
    proc, workers = _start(blocked)
    os.kill(workers[0], signal.SIGKILL)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("physplan: error: (")
    assert "the worker process simulating it died" in lines[0]
    _no_orphans(workers)


def test_workers_die_with_a_killed_physplan(blocked: Path) -> None:
    proc, workers = _start(blocked)
    proc.kill()  # SIGKILL: physplan cannot clean up; the workers' parent-death signal does
    proc.communicate(timeout=30)
    _no_orphans(workers)
