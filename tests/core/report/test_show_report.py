"""``physplan show-report FILE``: the run's tables again, how it was made, and its drawings again."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import physplan

from .conftest import CliRun


def test_the_run_wrote_every_output(cli_run: CliRun) -> None:
    assert cli_run.exit_code == 0
    for path in (cli_run.json, cli_run.html, cli_run.gif, cli_run.png):
        assert path.stat().st_size > 10_000, path
    assert "HTML report written to" in cli_run.stdout
    assert "animation written to" in cli_run.stdout


def test_show_report_reprints_the_tables_of_the_run(physplan_cli: Any, cli_run: CliRun) -> None:
    shown = physplan_cli("show-report", str(cli_run.json))
    assert shown.exit_code == 0, shown.stderr
    # The tables and the verdict, exactly as the run printed them.
    printed = cli_run.stdout.split("plot written to")[0]
    assert printed.strip()
    assert printed in shown.stdout
    alpha = physplan.Report.from_json(cli_run.json).ranking.score(2)
    assert f"chosen: plan 2 (α = {alpha:.5f}, μ = 0.5, seed 1)" in shown.stdout
    tail = shown.stdout[len(printed) :]
    assert "scenario two-rooms (sha256 " in tail
    assert "seed 1, budget 20000, horizon 5" in tail
    assert f"made with physplan {physplan.__version__} on CPython" in tail
    assert "pymunk " in tail
    assert "ompl " in tail


def test_show_report_draws_again(physplan_cli: Any, cli_run: CliRun, tmp_path: Path) -> None:
    page, plot = tmp_path / "again.html", tmp_path / "again.svg"
    shown = physplan_cli("show-report", str(cli_run.json), "--html", str(page), "--plot", str(plot))
    assert shown.exit_code == 0, shown.stderr
    assert "<svg" in page.read_text()
    assert plot.read_text().startswith("<?xml")


def test_show_report_refuses_an_animation_without_trajectories(
    physplan_cli: Any, report: physplan.Report, tmp_path: Path
) -> None:
    lean = tmp_path / "lean.json"
    lean.write_text(report.to_json())
    shown = physplan_cli("show-report", str(lean), "--animate", str(tmp_path / "a.gif"))
    assert shown.exit_code == 2
    assert (
        shown.stderr
        == f"physplan: error: {lean}: has no trajectories to animate (write it with 'physplan run --keep-trajectories')\n"
    )
    assert shown.stdout == ""
    assert not (tmp_path / "a.gif").exists()


def test_show_report_errors_are_one_line(physplan_cli: Any, tmp_path: Path, cli_run: CliRun) -> None:
    missing = tmp_path / "missing.json"
    result = physplan_cli("show-report", str(missing))
    assert result.exit_code == 2
    assert result.stderr == f"physplan: error: {missing}: no such report file\n"
    old = tmp_path / "old.json"
    old.write_text(json.dumps({"schema_version": 2, "plans": []}))
    result = physplan_cli("show-report", str(old))
    assert result.exit_code == 2
    assert result.stderr == f"physplan: error: {old}: report schema version 2; this physplan reads version 5\n"
    # An output that would overwrite the input is refused before anything is read or written.
    before = cli_run.json.read_bytes()
    result = physplan_cli("show-report", str(cli_run.json), "--html", str(tmp_path / "page.txt"))
    assert result.exit_code == 2
    assert "an HTML report needs a .html file name" in result.stderr
    assert cli_run.json.read_bytes() == before
