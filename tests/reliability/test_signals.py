"""Ctrl-C, SIGTERM and killed processes: clean exits, no orphans, and no signal ever lost.

Each case starts a real run in its own session, waits until its two worker
processes exist, delivers the signal and checks the exit status, the one line
on stderr and that no worker outlives physplan by more than 2 s.

A signal that lands where Python swallows exceptions (a finaliser, as pymunk's
cffi frees are) still stops an in-process run at the next propagation
(:mod:`physplan.interrupts`), and so does the per-action guard.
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


# --- signals that land where Python swallows exceptions ------------------------------------------

SWALLOWING = '''
import sys, time
import physplan
from physplan.cli import main
from physplan.plugin.manager import PluginManager, use_plugin_manager
from physplan_pymunk.propagator import PymunkPropagator


class _Finalised:
    def __del__(self) -> None:
        time.sleep(0.05)  # a signal now lands in a finaliser, where an exception is printed and swallowed


class Swallowing(PymunkPropagator):
    """pymunk, with every step ending in a finaliser, as pymunk's own cffi frees do (ffi.gc callbacks)."""

    def step(self, control, duration):
        log = super().step(control, duration)
        _Finalised()  # made and freed at once: its __del__ runs now
        return log


class Plugin:
    @physplan.hookimpl
    def physplan_register_propagators(self, registry):
        registry.add("swallowing", Swallowing, capabilities={"2d", "freeze", "exact-state"})


manager = PluginManager(entry_points=True)
manager.register(Plugin(), "swallowing")
with use_plugin_manager(manager):
    sys.argv = ["physplan", *sys.argv[1:]]
    main()
'''


def _default_sigint() -> None:
    """As from a terminal: a child of a script would start with SIGINT ignored."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _swallowing(tmp_path: Path, *args: str) -> subprocess.Popen[str]:
    script = tmp_path / "swallowing.py"
    script.write_text(SWALLOWING, encoding="utf-8")
    return subprocess.Popen(
        [sys.executable, str(script), *args],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
        preexec_fn=_default_sigint,  # noqa: PLW1509  (the test process starts no threads before it)
    )


# Every propagation takes 50 ms in the finaliser: this budget would take minutes per action.
SLOW_RUN = ("run", "two-rooms", "--physics", "swallowing", "--quiet", "--budget", "5000", "--max-plans", "1")


@pytest.mark.parametrize(
    ("signum", "status", "line"),
    [(signal.SIGTERM, 143, "physplan: terminated"), (signal.SIGINT, 130, "physplan: interrupted")],
    ids=["sigterm", "sigint"],
)
def test_a_signal_landing_where_exceptions_are_swallowed_still_stops_the_run(
    tmp_path: Path, signum: int, status: int, line: str
) -> None:
    proc = _swallowing(tmp_path, *SLOW_RUN)
    time.sleep(6)  # well into the first action's search (each propagation ends in a finaliser)
    assert proc.poll() is None, proc.communicate()[1]
    proc.send_signal(signum)
    _, err = proc.communicate(timeout=30)  # before: the signal was swallowed and the run went on for minutes
    assert proc.returncode == status, err
    assert err.strip().splitlines() == [line]  # no "Exception ignored" either


def test_the_in_process_action_guard_is_delivered_the_same_way(tmp_path: Path) -> None:
    proc = _swallowing(tmp_path, *SLOW_RUN, "--action-timeout", "2")
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "the action did not finish within 2 s (--action-timeout)" in lines[0]
