"""The example third-party plugin package, installed for real and selected by name."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "physplan-example"


@pytest.fixture(scope="module")
def installed_example(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """pip-install examples/physplan-example into a private target directory."""
    target = tmp_path_factory.mktemp("example-site")
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "--quiet",
            "--no-deps",
            "--no-build-isolation",
            "--target",
            str(target),
            str(EXAMPLE),
        ],
        check=True,
        capture_output=True,
    )
    return target


def _run(target: Path, *args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(target)}
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, cwd=cwd, env=env, check=False)


def test_plugins_json_lists_the_example(installed_example: Path, tmp_path: Path) -> None:
    proc = _run(installed_example, "-m", "physplan", "plugins", "--json", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    infos = {info["name"]: info for info in json.loads(proc.stdout)}
    energy = infos["energy"]
    assert energy["distribution"] == "physplan-example"
    assert energy["version"] == "0.1.0"
    assert energy["components"] == {"cost": ["energy"]}
    assert energy["errors"] == []


def test_example_cost_model_is_selectable_by_name(installed_example: Path, tmp_path: Path) -> None:
    code = (
        "import math, physplan\n"
        "from physplan import ActionOutcome, ActionStatus, Application, GroundAction, MotionKind\n"
        "c = physplan.component('cost', 'energy')\n"
        "model = c.create()\n"
        "app = Application(force=(3.0, 4.0), duration=1.0, robot_distance=2.0, displacements=())\n"
        "ok = ActionOutcome(action=GroundAction(name='move'), kind=MotionKind.MOVE, status=ActionStatus.SOLVED,"
        " applications=(app,), end_state=(0.0, 0.0, 0.0, 0.0))\n"
        "bad = ok.model_copy(update={'status': ActionStatus.NO_PATH})\n"
        "print(c.plugin, model.action_cost(ok), math.isinf(model.action_cost(bad)))\n"
    )
    proc = _run(installed_example, "-c", code, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["energy", "10.0", "True"]
