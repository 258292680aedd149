"""One real run of two-rooms for every test of the report as a product (JSON, schema, HTML, pictures).

``physplan run two-rooms`` with a propagation budget writes every output at
once (the JSON with trajectories, the HTML page, the GIF, the plot); the tests
read those files, so the suite pays for one run.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import physplan
import pytest
from click.testing import CliRunner

BUDGET = 20000
FRAMES = 12


@dataclass(frozen=True)
class CliRun:
    """The files and output of the one ``physplan run``."""

    folder: Path
    stdout: str
    exit_code: int

    @property
    def json(self) -> Path:
        return self.folder / "report.json"

    @property
    def html(self) -> Path:
        return self.folder / "report.html"

    @property
    def gif(self) -> Path:
        return self.folder / "run.gif"

    @property
    def png(self) -> Path:
        return self.folder / "run.png"


@pytest.fixture(scope="session")
def cli_run(tmp_path_factory: pytest.TempPathFactory) -> CliRun:
    from physplan.cli import cli

    folder = tmp_path_factory.mktemp("two-rooms-run")
    args = ["run", "two-rooms", "--budget", str(BUDGET), "--keep-trajectories", "-q"]
    args += ["--json", str(folder / "report.json"), "--html", str(folder / "report.html")]
    args += ["--animate", str(folder / "run.gif"), "--frames", str(FRAMES), "--plot", str(folder / "run.png")]
    result = CliRunner().invoke(cli, args, catch_exceptions=False, prog_name="physplan")
    return CliRun(folder=folder, stdout=result.stdout, exit_code=result.exit_code)


@pytest.fixture(scope="session")
def report(cli_run: CliRun) -> physplan.Report:
    """The run's report, read back from its JSON file."""
    return physplan.Report.from_json(cli_run.json)
