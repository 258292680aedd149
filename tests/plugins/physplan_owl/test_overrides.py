"""``--set ENTITY.PROPERTY=VALUE`` on OWL scenarios: the literal is replaced before every check."""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

import physplan
import pytest
from physplan.errors import ScenarioError
from physplan.knowledge.load import bundled_scenarios


def test_overrides_change_the_world_and_nothing_else() -> None:
    plain = physplan.load_scenario("two-rooms")
    changed = physplan.load_scenario(
        "two-rooms",
        overrides=[
            "box_c.mass=1.0",
            "box_c.friction=0.3",
            "robot.maxForce=60",
            "robot.pp:drag=4",
            "box_a.x=4.3",
            "floor.gravity=1.62",
        ],
    )
    assert plain.world is not None
    assert changed.world is not None
    box_c = changed.world.movable[changed.world.movable_index("box_c")]
    assert (box_c.mass, box_c.friction) == (1.0, 0.3)
    assert (changed.world.robot.max_force, changed.world.robot.drag) == (60.0, 4.0)
    assert changed.world.movable[0].pose.x == 4.3
    assert changed.world.gravity == 1.62
    assert changed.world.sliding_force("box_c") == pytest.approx(0.3 * 1.0 * 1.62)
    # Everything not overridden is as written; the task level is the same.
    assert changed.world.movable[1] == plain.world.movable[1]
    assert changed.problem == plain.problem
    assert changed.domain == plain.domain


def test_a_property_the_individual_does_not_state_can_be_set_within_its_domain() -> None:
    scenario = physplan.load_scenario("two-rooms", overrides={"box_c.minPushForce": 12.5})
    assert scenario.world is not None
    assert scenario.world.sliding_force("box_c") == 12.5


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("box_z.mass=1", r"two-rooms\.ttl: box_z: pp:mass: .*no individual called 'box_z'; did you mean box_"),
        ("box_c.weight=1", r"two-rooms\.ttl: box_c: pp:weight: .*not a numeric property .*overridable: pp:drag"),
        ("box_c.Mass=1", r"box_c: pp:Mass: .*not a numeric property .*did you mean pp:mass\? overridable: pp:drag"),
        ("box_c.arity=2", r"box_c: pp:arity: .*not a numeric property"),
        ("box_c.maxForce=60", r"box_c: pp:maxForce: .*box_c has no pp:maxForce to override \(it states pp:friction"),
        ("robot.friction=0.2", r"robot: pp:friction: .*robot has no pp:friction"),
        ("p1.x=3", r"p1: pp:x: .*p1 has no pp:x to override"),
        ("box_c.mass=-1", r"box_c: pp:mass must be positive .*got -1\.0 \(set by --set box_c\.mass=-1\.0\)"),
        ("box_c.mass=0", r"box_c: pp:mass must be positive"),
        ("box_c.friction=11", r"box_c: pp:friction must be at most 10 .*\(set by --set box_c\.friction=11\.0\)"),
        ("robot.drag=-2", r"robot: pp:drag must not be negative"),
        ("robot.maxForce=0", r"robot: pp:maxForce must be positive"),
        ("floor.gravity=-9.81", r"floor: pp:gravity must be positive"),
        ("box_c.sizeX=0", r"box_c: pp:sizeX must be positive"),
        ("box_c.y=1.3", r"box_c: overlaps fixed obstacle wall_south"),
        ("box_c.mass=heavy", r"two-rooms\.ttl: box_c: pp:mass: the value of --set box_c\.mass=heavy must be a number"),
    ],
)
def test_bad_overrides_are_one_line_naming_file_entity_and_property(override: str, message: str) -> None:
    with pytest.raises(ScenarioError, match=message) as caught:
        physplan.load_scenario("two-rooms", overrides=[override])
    assert "\n" not in str(caught.value)


@pytest.mark.parametrize(
    "command",
    [
        ("run", "two-rooms", "--budget", "100", "--quiet"),
        ("plans", "two-rooms"),
        ("show", "two-rooms"),
        ("validate", "two-rooms"),
    ],
)
@pytest.mark.parametrize(
    ("override", "shown"),
    [
        ("box_q.mass=1", "box_q: pp:mass: --set box_q.mass=1.0: the scenario has no individual called 'box_q'"),
        ("box_c.mass=abc", "box_c: pp:mass: the value of --set box_c.mass=abc must be a number, got 'abc'"),
        ("box_c.mass=-1", "box_c: pp:mass must be positive (mass [kg], positive), got -1.0"),
    ],
)
def test_every_command_reports_a_bad_override_in_one_line(
    physplan_cli: Any, command: tuple[str, ...], override: str, shown: str
) -> None:
    result = physplan_cli(*command, "--set", override)
    assert result.exit_code == 2
    output = (result.stdout + result.stderr).strip().splitlines()
    assert any(shown in line and "two-rooms.ttl" in line for line in output), output
    assert "Traceback" not in result.stdout + result.stderr


def test_validate_and_show_apply_the_overrides(physplan_cli: Any) -> None:
    result = physplan_cli("validate", "two-rooms", "--set", "box_c.mass=1.0", "--set", "box_c.friction=0.3")
    assert result.exit_code == 0, result.output
    shown = physplan_cli("show", "two-rooms", "--json", "--set", "box_c.mass=1.0", "--set", "robot.maxForce=60")
    assert shown.exit_code == 0, shown.output
    data = json.loads(shown.stdout)
    assert data["overrides"] == {"box_c.mass": 1.0, "robot.maxForce": 60.0}
    assert data["world"]["movable"][2]["mass"] == 1.0
    assert data["world"]["robot"]["max_force"] == 60.0
    text = physplan_cli("show", "two-rooms", "--set", "box_c.mass=1.0")
    assert "what if: box_c.mass = 1.0 (--set)" in text.stdout


def test_plans_and_run_take_overrides(physplan_cli: Any, tmp_path: Path) -> None:
    plans = physplan_cli("plans", "two-rooms", "--set", "box_c.mass=1.0")
    assert plans.exit_code == 0, plans.output
    assert "2 plans" in plans.stdout
    report = tmp_path / "report.json"
    run = physplan_cli(
        "run",
        "two-rooms",
        "--motion",
        "kpiece1",
        "--budget",
        "300",
        "--max-plans",
        "1",
        "--set",
        "box_c.mass=1.0",
        "--json",
        str(report),
    )
    assert run.exit_code == 1, run.output  # 300 KPIECE propagations find no path: read fine, nothing feasible
    written = json.loads(report.read_text())["options"]["overrides"]
    assert written == [{"entity": "box_c", "prop": "mass", "value": 1.0}]


def test_the_scenario_file_is_left_untouched(tmp_path: Path) -> None:
    copy = tmp_path / "world.ttl"
    shutil.copy(bundled_scenarios()["two-rooms"], copy)
    before = copy.read_bytes()
    physplan.load_scenario(copy, overrides={"box_c.mass": 1.0})
    with pytest.raises(ScenarioError):
        physplan.load_scenario(copy, overrides={"box_c.mass": -1.0})
    assert copy.read_bytes() == before
    assert physplan.load_scenario(copy).world.movable[2].mass == 6.5  # type: ignore[union-attr]


def test_shacl_sees_the_overridden_value(tmp_path: Path) -> None:
    from physplan.models import Override
    from physplan_owl.source import OwlKnowledgeSource

    problems = OwlKnowledgeSource().validate(
        bundled_scenarios()["two-rooms"], overrides=(Override(entity="box_c", prop="friction", value=12.0),)
    )
    assert problems, "a friction of 12 must be reported"
    assert all("(set by --set box_c.friction=12.0)" in line for line in problems if "pp:friction" in line)


def test_pddl_refuses_overrides(physplan_cli: Any) -> None:
    root = Path(__file__).resolve().parents[3] / "docs" / "examples"
    result = physplan_cli("plans", str(root / "gripper-problem.pddl"), "--set", "ball1.mass=1")
    assert result.exit_code == 2
    assert "knowledge 'pddl' (plugin 'pddl')) cannot apply overrides (--set ball1.mass=1.0)" in result.stderr
    pair = physplan_cli(
        "plans", str(root / "gripper-domain.pddl"), str(root / "gripper-problem.pddl"), "--set", "ball1.mass=1"
    )
    assert pair.exit_code == 2
    assert "cannot apply --set ball1.mass=1: a PDDL domain and problem are task level only" in pair.stderr
