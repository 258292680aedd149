"""A run stopped by SIGTERM writes the report of what it finished, marked incomplete, and exits 143."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from physplan.knowledge.families import write_scenario

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="signals as on Linux")


def test_sigterm_writes_the_incomplete_report(tmp_path: Path) -> None:
    # Every corridor but one blocked: their pushes search a large budget in vain, so the run is busy a while.
    world = write_scenario("corridors", tmp_path / "w.ttl", 1, rooms=3, corridors=3, heavy=0.0, blocked=1.0)
    out = tmp_path / "report.json"
    proc = subprocess.Popen(
        [sys.executable, "-m", "physplan", "run", str(world), "--budget", "400000", "--json", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    assert proc.stderr is not None
    deadline = time.monotonic() + 120
    for line in proc.stderr:
        if "motion planning" in line or "/" in line.split("physplan:")[-1][:8]:
            break
        assert time.monotonic() < deadline, "the run did not reach motion planning"
    time.sleep(1.0)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert "wrote the incomplete report" in err
    report = json.loads(out.read_text())
    assert report["search"]["complete"] is False
    assert report["search"]["proven"] is False
    assert report["search"]["stopped"] == "terminated"
    assert report["search"]["not_reached"] > 0
    undecided = [p for p in report["plans"] if (p["pruned"] or "").startswith("not decided")]
    assert len(undecided) == report["search"]["not_reached"]
