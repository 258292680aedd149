"""Output files: checked before the long part, written whole or not at all, never clobbered by a failure.

The file-size cases run physplan in a child process under ``RLIMIT_FSIZE``
(Python then gets EFBIG from the write instead of being killed), so a report,
a DOT graph or a PDDL export that does not fit must leave the old file (or no
file) behind and say so in one line.
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

RUN = ["run", "two-rooms", "--budget", "300", "--max-plans", "1", "--quiet"]


def _physplan(*args: str, cwd: Path, file_limit: int | None = None) -> subprocess.CompletedProcess[str]:
    def limit() -> None:
        if file_limit is not None:
            resource.setrlimit(resource.RLIMIT_FSIZE, (file_limit, file_limit))

    preexec: Callable[[], None] | None = limit if file_limit is not None else None
    return subprocess.run(
        [sys.executable, "-m", "physplan", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        preexec_fn=preexec,
        check=False,
    )


def _one_line(proc: subprocess.CompletedProcess[str], *fragments: str) -> None:
    assert proc.returncode == 2, (proc.stdout, proc.stderr)
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    for fragment in fragments:
        assert fragment in lines[0], lines[0]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("--json", "."), ".: is a directory; give a file name for the JSON report"),
        (("--json", "missing/x.json"), "missing/x.json: the folder missing does not exist"),
        (("--json", ""), "the JSON report file name is empty"),
        (("--plot", "missing/x.png", "--json", "p.json"), "missing/x.png: the folder missing does not exist"),
        (("--plot", "runs.gif"), "runs.gif: cannot draw a .gif file"),
    ],
)
def test_bad_output_paths_fail_before_any_work_and_write_nothing(
    physplan_cli: Any, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, args: tuple[str, ...], message: str
) -> None:
    monkeypatch.chdir(tmp_path)
    result = physplan_cli(*RUN, *args)
    assert result.exit_code == 2
    assert result.stderr.strip().splitlines() == [result.stderr.strip()]
    assert message in result.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="no /dev/full here")
def test_a_full_disk_is_one_line(tmp_path: Path) -> None:
    _one_line(_physplan(*RUN, "--json", "/dev/full", cwd=tmp_path), "/dev/full: cannot write:")


def test_a_report_that_does_not_fit_leaves_the_old_one(tmp_path: Path) -> None:
    old = tmp_path / "report.json"
    old.write_text('{"old": true}\n')
    proc = _physplan(*RUN, "--json", "report.json", cwd=tmp_path, file_limit=4096)
    _one_line(proc, "report.json: cannot write: File too large")
    assert json.loads(old.read_text()) == {"old": True}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report.json"]  # no temporary left


def test_a_graph_that_does_not_fit_leaves_no_file(tmp_path: Path) -> None:
    proc = _physplan("graph", "two-rooms", "--dot", "g.dot", cwd=tmp_path, file_limit=2048)
    _one_line(proc, "g.dot: cannot write: File too large")
    assert list(tmp_path.iterdir()) == []


def test_an_export_that_does_not_fit_leaves_neither_file(tmp_path: Path) -> None:
    proc = _physplan("export-pddl", "two-rooms", "out", cwd=tmp_path, file_limit=1024)
    _one_line(proc, "cannot write: File too large")
    assert list(tmp_path.iterdir()) == []  # not even the folder it would have made


def test_two_runs_writing_one_report_leave_one_whole_report(tmp_path: Path) -> None:
    procs = [
        subprocess.Popen(
            [sys.executable, "-m", "physplan", *RUN, "--seed", str(seed), "--json", "same.json"],
            cwd=tmp_path,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
        )
        for seed in (1, 2)
    ]
    for proc in procs:
        _, err = proc.communicate(timeout=300)
        assert proc.returncode in (0, 1), err
    data = json.loads((tmp_path / "same.json").read_text())  # one of the two, whole
    assert data["seed"] in (1, 2)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["same.json"]


def test_an_existing_report_keeps_its_permissions(physplan_cli: Any, tmp_path: Path) -> None:
    target = tmp_path / "report.json"
    target.write_text("{}")
    os.chmod(target, 0o640)
    result = physplan_cli(*RUN, "--json", str(target))
    assert result.exit_code in (0, 1), result.stderr
    assert json.loads(target.read_text())["scenario"] == "two-rooms"
    assert target.stat().st_mode & 0o777 == 0o640
