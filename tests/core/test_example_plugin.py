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
    example = infos["example"]
    assert example["distribution"] == "physplan-example"
    assert example["version"] == "0.1.0"
    assert example["components"] == {"action": ["pull"], "cost": ["energy"], "scenario": ["pull-world"]}
    assert example["errors"] == []


def test_example_cost_model_is_selectable_by_name(installed_example: Path, tmp_path: Path) -> None:
    code = (
        "import math, physplan\n"
        "from physplan import ActionOutcome, ActionStatus, Application, GroundAction\n"
        "c = physplan.component('cost', 'energy')\n"
        "model = c.create()\n"
        "app = Application(force=(3.0, 4.0), duration=1.0, robot_distance=2.0, displacements=())\n"
        "ok = ActionOutcome(action=GroundAction(name='move'), kind='move', status=ActionStatus.SOLVED,"
        " applications=(app,), end_state=(0.0, 0.0, 0.0, 0.0))\n"
        "bad = ok.model_copy(update={'status': ActionStatus.NO_PATH})\n"
        "print(c.plugin, model.action_cost(ok)['work'], math.isinf(model.action_cost(bad)['work']))\n"
    )
    proc = _run(installed_example, "-c", code, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["example", "10.0", "True"]


def test_run_prints_the_example_models_own_units_and_no_alpha(installed_example: Path, tmp_path: Path) -> None:
    proc = _run(
        installed_example,
        "-m",
        "physplan",
        "run",
        "two-rooms",
        "--cost",
        "energy",
        "--quiet",
        "--json",
        "r.json",
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout
    assert out.count("work (J)") == 2  # one column per plan table
    assert "α" not in out
    assert "push (J/s)" not in out
    assert "move (N·m·s)" not in out
    assert "chosen: plan " in out
    assert "(seed 1)" in out
    report = json.loads((tmp_path / "r.json").read_text())
    assert report["cost"]["components"] == [
        {"name": "work", "unit": "J", "description": "Σ|f|·ρ over the action's applications", "quantities": []}
    ]
    assert report["cost"]["score"] is None
    assert all(set(plan["costs"]) == {"work"} and plan["score"] is None for plan in report["plans"])
    works = {plan["id"]: plan["costs"]["work"] for plan in report["plans"]}
    assert report["best"] == min(works, key=lambda pid: works[pid])
    # --mu belongs to the paper's model; the example has no such option.
    refused = _run(
        installed_example, "-m", "physplan", "run", "two-rooms", "--cost", "energy", "--mu", "0.3", cwd=tmp_path
    )
    assert refused.returncode == 2
    assert "cost 'energy' (plugin 'example') has no option 'mu'" in refused.stderr


def test_pull_world_plays_the_pull_out_after_a_pip_install_of_the_example(
    installed_example: Path, tmp_path: Path
) -> None:
    """The third party's kind, scenario and physics, with no core file naming 'pull'."""
    proc = _run(
        installed_example,
        "-m",
        "physplan",
        "run",
        "pull-world",
        "--budget",
        "8000",
        "--json",
        "pull.json",
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    report = json.loads((tmp_path / "pull.json").read_text())
    best = next(p for p in report["plans"] if p["id"] == report["best"])
    assert [a["kind"] for a in best["actions"]] == ["move", "pull", "move"]
    pull = best["actions"][1]
    assert pull["status"] == "solved"
    assert [(t["name"], t["quantity"], t["unit"]) for t in pull["terms"]] == [("rope_power", "object_power", "J/s")]
    assert pull["costs"]["push"] == pytest.approx(pull["terms"][0]["value"])  # priced as the paper's push cost
    assert report["components"]["physics"]["name"] == "pymunk"
    pushed = next(p for p in report["plans"] if p["id"] != report["best"])
    assert not pushed["feasible"]  # pushed, the box can only go deeper into the dead end


def _pull_request(physics: str) -> object:
    """The pull of pull-world with the robot standing in m_box, as the run's first move leaves it."""
    from physplan.actions.requests import motion_request
    from physplan.models import GroundAction

    scenario = physplan_load(EXAMPLE / "src" / "physplan_example" / "scenarios" / "pull-world.ttl")
    world = scenario.world
    state = list(world.initial_state())
    m_box = world.region("m_box").pose
    state[0], state[1] = m_box.x, m_box.y
    return motion_request(scenario, GroundAction.parse("(pull robot box m_box alcove p2 p1)"), state, budget=8000)


def physplan_load(path: Path) -> object:
    import physplan

    return physplan.load_scenario(path)


@pytest.mark.parametrize("physics", ["pymunk", "pybullet"])
@pytest.mark.parametrize("check", ["declaration", "problem", "missing_roles", "play_out", "determinism"])
def test_the_pull_kind_passes_the_action_kind_kit(plugin_sandbox: object, check: str, physics: str) -> None:
    sys.path.insert(0, str(EXAMPLE / "src"))
    try:
        import physplan_example
        from physplan.testing.action_kinds import ActionKindConformance
        from physplan_example.pull import PullKind

        sandbox = plugin_sandbox(entry_points=True)  # type: ignore[operator]
        sandbox.register(physplan_example, "example")
        ActionKindConformance(PullKind, request=lambda: _pull_request(physics), physics=physics).run(check)
    finally:
        sys.path.remove(str(EXAMPLE / "src"))
