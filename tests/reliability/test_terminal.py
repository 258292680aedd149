"""Outputs are saved before anything is printed, and printing cannot lose them.

Each case runs physplan in a child process with a hostile standard output: a
pipe whose reader has gone (``| head``), a full disk (``/dev/full``), a closed
descriptor (``>&-``), a terminal encoding that cannot show α or μ (ASCII,
Latin-1, the C locale). The files asked for are written whatever happens to
the terminal; a closed pipe ends quietly with 141, a full standard output is
one line and exit 2, a closed one is taken as ``/dev/null``, a narrow encoding
is spelled in ASCII; never a traceback, never exit 3.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import physplan
import pytest

RUN = ("run", "two-rooms", "--budget", "300", "--max-plans", "1", "--quiet")


def _physplan(
    *args: str, cwd: Path, stdout: int | None = None, env: dict[str, str] | None = None, close_stdout: bool = False
) -> subprocess.CompletedProcess[str]:
    def close() -> None:
        os.close(1)

    return subprocess.run(
        [sys.executable, "-m", "physplan", *args],
        stdout=subprocess.DEVNULL if close_stdout else stdout if stdout is not None else subprocess.PIPE,
        stderr=subprocess.PIPE,
        encoding="latin-1" if (env or {}).get("PYTHONIOENCODING") == "latin-1" else "utf-8",
        errors="replace",
        cwd=cwd,
        env={**os.environ, **(env or {})},
        preexec_fn=close if close_stdout else None,
        timeout=300,
        check=False,
    )


def _closed_pipe(*args: str, cwd: Path) -> tuple[int, str]:
    """Run with standard output a pipe whose read end is closed before physplan writes anything."""
    read, write = os.pipe()
    os.close(read)
    try:
        proc = subprocess.Popen(
            [sys.executable, "-m", "physplan", *args], stdout=write, stderr=subprocess.PIPE, text=True, cwd=cwd
        )
    finally:
        os.close(write)
    _, err = proc.communicate(timeout=300)
    return proc.returncode, err


def _no_crash(err: str) -> None:
    assert "Traceback" not in err
    assert "internal error" not in err
    assert "Exception ignored" not in err


def _report_written(path: Path) -> None:
    assert json.loads(path.read_text(encoding="utf-8"))["scenario"] == "two-rooms"


def test_a_closed_pipe_loses_no_file_and_ends_quietly_with_141(tmp_path: Path) -> None:
    status, err = _closed_pipe(*RUN, "--json", "r.json", "--html", "r.html", cwd=tmp_path)
    assert status == 141, err
    assert err == ""
    _report_written(tmp_path / "r.json")
    assert (tmp_path / "r.html").read_text(encoding="utf-8").startswith("<!DOCTYPE html>")


@pytest.mark.parametrize("command", [("plugins",), ("scenarios",), ("plans", "two-rooms"), ("--help",)])
def test_a_closed_pipe_is_141_for_listings_too(tmp_path: Path, command: tuple[str, ...]) -> None:
    status, err = _closed_pipe(*command, cwd=tmp_path)
    assert (status, err) == (141, "")


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="no /dev/full here")
def test_a_full_standard_output_is_one_line_after_the_files(tmp_path: Path) -> None:
    with open("/dev/full", "w") as full:
        proc = _physplan(*RUN, "--json", "r.json", cwd=tmp_path, stdout=full.fileno())
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.strip().splitlines() == [
        "physplan: error: standard output: cannot write: No space left on device"
    ]
    _report_written(tmp_path / "r.json")


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="no /dev/full here")
def test_a_full_standard_error_never_fails_the_command(tmp_path: Path) -> None:
    with open("/dev/full", "w") as full:
        proc = subprocess.run(
            [sys.executable, "-m", "physplan", "run", "two-rooms", "--budget", "300", "--max-plans", "1"],
            stdout=subprocess.PIPE,
            stderr=full,
            text=True,
            cwd=tmp_path,
            timeout=300,
            check=False,
        )
    assert proc.returncode in (0, 1)
    assert "plan 1" in proc.stdout


@pytest.mark.parametrize(
    "command",
    [("scenarios",), ("plugins",), ("show", "two-rooms"), ("plans", "two-rooms"), ("validate", "two-rooms")],
)
def test_a_closed_standard_output_is_taken_as_dev_null(tmp_path: Path, command: tuple[str, ...]) -> None:
    proc = _physplan(*command, cwd=tmp_path, close_stdout=True)
    assert proc.returncode == 0, proc.stderr
    _no_crash(proc.stderr)


def test_a_closed_standard_output_keeps_the_files(tmp_path: Path) -> None:
    proc = _physplan(*RUN, "--json", "r.json", cwd=tmp_path, close_stdout=True)
    assert proc.returncode in (0, 1), proc.stderr
    _no_crash(proc.stderr)
    _report_written(tmp_path / "r.json")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.json"]


NARROW = [
    {"PYTHONIOENCODING": "ascii"},
    {"PYTHONIOENCODING": "latin-1"},
    {"LC_ALL": "C", "PYTHONUTF8": "0", "PYTHONIOENCODING": ""},
]


@pytest.fixture(scope="module")
def report_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("report") / "report.json"
    path.write_text(physplan.run("two-rooms", budget=300, max_plans=1).to_json(), encoding="utf-8")
    return path


@pytest.mark.parametrize("env", NARROW, ids=["ascii", "latin-1", "c-locale"])
def test_a_narrow_encoding_degrades_and_the_files_are_written(
    tmp_path: Path, env: dict[str, str], report_file: Path
) -> None:
    run = _physplan(*RUN, "--json", "r.json", "--plot", "r.png", cwd=tmp_path, env=env)
    assert run.returncode in (0, 1), run.stderr
    _no_crash(run.stderr)
    _report_written(tmp_path / "r.json")
    assert (tmp_path / "r.png").stat().st_size > 0
    assert "mu = 0.5" in run.stdout or "μ = 0.5" in run.stdout  # latin-1 has no μ but has µ (micro sign): spelled
    show = _physplan("show", "two-rooms", cwd=tmp_path, env=env)
    assert show.returncode == 0, show.stderr
    assert "N.s/m" in show.stdout or "N·s/m" in show.stdout
    again = _physplan("show-report", str(report_file), cwd=tmp_path, env=env)
    assert again.returncode == 0, again.stderr
    if env.get("PYTHONIOENCODING") == "ascii":
        assert again.stdout.isascii()
        assert "task-feasibility alpha" in again.stdout
    study = _physplan(
        "study", "two-rooms", "--seeds", "1", "--budget", "300", "--max-plans", "1", "--out", "s", "-q", cwd=tmp_path,
        env=env,
    )  # fmt: skip
    assert study.returncode in (0, 1), study.stderr
    _no_crash(study.stderr)
    assert json.loads((tmp_path / "s" / "summary.json").read_text(encoding="utf-8"))["runs"]["finished"] == 1


@pytest.mark.parametrize("env", NARROW, ids=["ascii", "latin-1", "c-locale"])
def test_json_on_a_narrow_encoding_keeps_every_character(tmp_path: Path, env: dict[str, str]) -> None:
    proc = _physplan("show", "two-rooms", "--json", cwd=tmp_path, env=env)
    assert proc.returncode == 0, proc.stderr
    expected = json.loads(_physplan("show", "two-rooms", "--json", cwd=tmp_path).stdout)
    assert json.loads(proc.stdout) == expected


def test_every_command_prints_through_the_terminal_module() -> None:
    """The one place text reaches the terminal: no command module prints around it."""
    folder = Path(physplan.__file__).parent / "cli"
    for module in sorted(folder.glob("*.py")):
        if module.name == "_terminal.py":
            continue
        text = module.read_text(encoding="utf-8")
        for forbidden in (
            r"click\.echo\(",
            r"(?<![\w.])Console\(",
            r"(?<![\w.])print\(",
            r"sys\.std\w+\.write",
            r"(?<![\w.])TextColumn\(",
        ):
            assert not re.search(forbidden, text), f"{module.name} prints around cli/_terminal.py: {forbidden}"
