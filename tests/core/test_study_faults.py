"""A study interrupted by Ctrl-C or losing a worker process keeps every finished run, and a rerun finishes it.

These run the ``physplan study`` command as a real subprocess in its own session
and send real signals: SIGINT to its process group (what a terminal's Ctrl-C
does), SIGKILL to one of its pool's worker processes. Runs play out plan B
only (``--max-plans 1``) to keep the study short; nothing here is timed.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest
from physplan.study import Study, plan_study, run_study

SEEDS = 8
STUDY = Study(scenarios=("two-rooms",), seeds=tuple(range(1, SEEDS + 1)), max_plans=1, workers=2)
COMMAND = ("study", "two-rooms", "--seeds", f"1-{SEEDS}", "--max-plans", "1", "--workers", "2", "-q", "--no-plots")

# ``python -m physplan``, with Ctrl-C handled as in a terminal's foreground command even when the
# tests run as a shell's background job (which starts its commands with SIGINT ignored).
_MAIN = "import signal; signal.signal(signal.SIGINT, signal.default_int_handler); from physplan.cli import main; main()"

pytestmark = pytest.mark.skipif(not hasattr(os, "killpg"), reason="needs POSIX signals and process groups")


def _start(out: Path) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-c", _MAIN, *COMMAND, "--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )


def _wait_for_a_run(process: subprocess.Popen[str], runs: Path) -> None:
    """Until the first record is on disk (the process is then in the middle of the study)."""
    while not (runs.exists() and b"\n" in runs.read_bytes()):
        assert process.poll() is None, process.communicate()
        time.sleep(0.02)


def _valid_lines(runs: Path) -> list[dict[str, object]]:
    data = runs.read_bytes()
    assert data.endswith(b"\n")
    return [json.loads(line) for line in data.splitlines()]


def _finish_and_check(out: Path, before: bytes) -> None:
    """A rerun does exactly the missing runs and keeps the recorded ones as they were."""
    done = before.count(b"\n")
    outcome = run_study(STUDY, out, plots=False)
    assert (outcome.ran, outcome.resumed, outcome.dropped) == (SEEDS - done, done, False)
    after = (out / "runs.jsonl").read_bytes()
    assert after.startswith(before)
    assert sorted(r["key"] for r in _valid_lines(out / "runs.jsonl")) == sorted(t.key for t in plan_study(STUDY).tasks)


def test_ctrl_c_keeps_every_finished_run_and_stops_the_workers(tmp_path: Path) -> None:
    out = tmp_path / "s"
    process = _start(out)
    _wait_for_a_run(process, out / "runs.jsonl")
    workers = psutil.Process(process.pid).children(recursive=True)
    os.killpg(process.pid, signal.SIGINT)
    _, stderr = process.communicate(timeout=120)
    assert process.returncode == 130, stderr
    assert stderr.strip().splitlines() == ["physplan: interrupted"]
    records = _valid_lines(out / "runs.jsonl")
    assert 1 <= len(records) < SEEDS
    _, alive = psutil.wait_procs(workers, timeout=10)
    assert alive == []
    _finish_and_check(out, (out / "runs.jsonl").read_bytes())


def test_a_killed_worker_ends_the_study_cleanly_and_a_rerun_finishes_it(tmp_path: Path) -> None:
    out = tmp_path / "s"
    process = _start(out)
    _wait_for_a_run(process, out / "runs.jsonl")
    parent = psutil.Process(process.pid)
    workers = [child for child in parent.children() if child.cmdline() == parent.cmdline()]  # the forked pool
    assert len(workers) == 2
    workers[0].send_signal(signal.SIGKILL)
    _, stderr = process.communicate(timeout=120)
    assert process.returncode == 2, stderr
    (line,) = stderr.strip().splitlines()
    assert line.startswith("physplan: error: a worker stopped (BrokenProcessPool")
    assert "run the same study again to do the rest" in line
    records = _valid_lines(out / "runs.jsonl")
    assert 1 <= len(records) < SEEDS
    assert f"{len(records)} of {SEEDS} runs are recorded" in line
    _finish_and_check(out, (out / "runs.jsonl").read_bytes())
