"""The knowledge source ``tamp``: a benchmark problem read as a scenario in space (no physics here)."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import physplan
import pytest
from physplan.errors import ScenarioError
from physplan.knowledge.load import knowledge_source_for
from physplan.knowledge.overrides import parse_overrides
from physplan.models import Mesh, Scene
from physplan_tamp import BenchmarkFiles, bundled_problems, load_tamp_problem
from physplan_tamp.source import TampKnowledgeSource, is_benchmark_scene
from physplan_tamp.world import ARM, DENSITY, find_base, scene_scenario


@pytest.fixture(scope="module")
def tabletop_files() -> Path:
    from physplan.knowledge.load import installed_scenarios

    return installed_scenarios()["tabletop"]


@pytest.fixture(scope="module")
def tabletop() -> physplan.Scenario:
    return physplan.load_scenario("tabletop")


def test_the_tabletop_scenario_is_a_scene_with_the_panda_and_its_kinds(tabletop: physplan.Scenario) -> None:
    scene = tabletop.world
    assert isinstance(scene, Scene)
    assert tabletop.knowledge == "tamp"
    assert scene.robot.name == ARM
    assert scene.robot.base_source == "given in tabletop.xml"
    assert [b.name for b in scene.movable] == ["target", "blocker"]
    assert scene.body("target").mass == 0.1
    assert all(isinstance(b.shape, Mesh) and b.shape.convex for b in scene.movable)
    kinds = {a.name: (a.kind, {r.role: r.parameter for r in a.roles}) for a in tabletop.domain.actions}
    assert kinds == {
        "pick": ("pick", {"object": "?c", "from": "?from"}),
        "place": ("place", {"object": "?c", "to": "?to"}),
    }
    assert "needed no correction" in tabletop.description


def test_the_tabletop_plans_are_the_blocker_aside_on_either_pad_then_the_target_in_the_tray(
    tabletop: physplan.Scenario,
) -> None:
    plans = physplan.plan_all(tabletop).plans
    assert [str(p) for p in plans] == [
        "(pick blocker target) (place blocker pad_a) (pick target table) (place target tray)",
        "(pick blocker target) (place blocker pad_b) (pick target table) (place target tray)",
    ]


def test_the_owl_source_leaves_benchmark_xml_to_tamp(tabletop_files: Path) -> None:
    assert is_benchmark_scene(tabletop_files)
    name, source = knowledge_source_for(tabletop_files)
    assert name == "tamp"
    assert isinstance(source, TampKnowledgeSource)
    from physplan_owl.source import OwlKnowledgeSource

    assert not OwlKnowledgeSource().can_load(tabletop_files)


def test_the_pddl_given_apart_is_read_in_either_order(tabletop_files: Path) -> None:
    folder = tabletop_files.parent
    scenario = physplan.load_scenario(
        tabletop_files, pddl=(folder / "tabletop_pb.pddl", folder / "tabletop.pddl"), meshes=folder / "tabletop_meshes"
    )
    assert [b.name for b in scenario.world.bodies] == [b.name for b in physplan.load_scenario("tabletop").world.bodies]  # type: ignore[union-attr]


def test_overrides_set_a_bodys_mass_and_the_arms_base(tabletop_files: Path) -> None:
    scenario = physplan.load_scenario(tabletop_files, overrides=["target.mass=20", "panda.x=0.05", "panda.yaw=0.1"])
    scene = scenario.world
    assert isinstance(scene, Scene)
    assert scene.body("target").mass == 20.0
    assert scene.robot.base.x == pytest.approx(0.05)
    assert scene.robot.base.yaw == pytest.approx(0.1)
    assert scene.robot.base_source == "set by the user (--set)"
    assert [str(o) for o in scenario.overrides] == ["target.mass=20.0", "panda.x=0.05", "panda.yaw=0.1"]


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("ghost.mass=1", r"tabletop\.xml: ghost: --set ghost\.mass=1\.0: no body or arm called 'ghost'"),
        (
            "target.colour=1",
            r"target: --set target\.colour=1\.0: 'target' has no property 'colour'; it has mass, friction",
        ),
        ("table.mass=3", r"table: --set table\.mass=3: a static body's mass stays 0"),
        ("panda.maxForce=-1", r"panda: --set panda\.maxForce=-1: must be > 0 N"),
    ],
)
def test_bad_overrides_are_one_line_naming_file_and_entity(tabletop_files: Path, override: str, message: str) -> None:
    with pytest.raises(ScenarioError, match=message) as caught:
        physplan.load_scenario(tabletop_files, overrides=[override])
    assert "\n" not in str(caught.value)


def test_bad_files_are_one_line_naming_file_and_element(tabletop_files: Path, tmp_path: Path) -> None:
    folder = tmp_path / "tabletop"
    shutil.copytree(tabletop_files.parent, folder)
    xml = folder / "tabletop.xml"
    with pytest.raises(ScenarioError, match=r"--pddl takes a domain and a problem file, got 1"):
        TampKnowledgeSource().load_files(xml, pddl=[folder / "tabletop.pddl"])
    (folder / "tabletop_meshes" / "pad.obj").unlink()
    with pytest.raises(
        ScenarioError, match=r"tabletop\.xml: <obj name=\"pad_a\"> <geom>: mesh file 'pad\.obj' not found"
    ):
        physplan.load_scenario(xml)
    shutil.copy(tabletop_files.parent / "tabletop_meshes" / "pad.obj", folder / "tabletop_meshes" / "pad.obj")
    text = xml.read_text().replace("<pose>1 0 0 0.5  0 1 0 -0.15  0 0 1 0</pose>", "<pose>1 0 0 0.5  0 1 0</pose>")
    xml.write_text(text)
    with pytest.raises(ScenarioError, match=r'<obj name="target"> <pose>: 7 numbers, a 3x4 matrix needs 12'):
        physplan.load_scenario(xml)
    shutil.copy(tabletop_files, xml)
    problem = folder / "tabletop_pb.pddl"
    problem.write_text(problem.read_text().replace("(:objects table", "(:objects ghost table"))
    with pytest.raises(ScenarioError, match=r"tabletop_pb\.pddl: .*'ghost'"):
        physplan.load_scenario(xml)
    (folder / "tabletop_pb.pddl").unlink()
    with pytest.raises(ScenarioError, match=r"no PDDL problem beside it .*--pddl DOMAIN\.pddl --pddl PROBLEM\.pddl"):
        physplan.load_scenario(xml)


def test_the_cli_says_a_bad_file_in_one_line_and_exits_2(physplan_cli, tabletop_files: Path) -> None:
    result = physplan_cli("run", str(tabletop_files), "--pddl", str(tabletop_files.parent / "tabletop.pddl"))
    assert result.exit_code == 2
    assert result.stderr.count("\n") == 1
    assert "--pddl takes a domain and a problem file, got one" in result.stderr


def test_the_benchmarks_actions_get_their_kinds_from_their_effects(bundled: dict[str, BenchmarkFiles]) -> None:
    hanoi = bundled["hanoi3"]
    loaded = load_tamp_problem(hanoi.xml, hanoi.problem, hanoi.domain)
    scenario = scene_scenario(loaded)
    (move,) = scenario.domain.actions
    assert move.kind == "transfer"
    assert {r.role: r.parameter for r in move.roles} == {"object": "?disc", "from": "?from", "to": "?to"}
    blocks = bundled["blocksworldC"]
    loaded = load_tamp_problem(blocks.xml, blocks.problem, blocks.domain)
    scenario = scene_scenario(loaded, parse_overrides([f"{ARM}.x=0", f"{ARM}.y=-0.05", f"{ARM}.z=-0.5"]))
    kinds = {a.name: (a.kind, {r.role: r.parameter for r in a.roles}) for a in scenario.domain.actions}
    assert kinds == {
        "pickup": ("pick", {"object": "?ob", "from": "?surf"}),
        "putdown": ("place", {"object": "?ob", "to": "?surf"}),
        "stack": ("place", {"object": "?ob", "to": "?underob"}),
        "unstack": ("pick", {"object": "?ob", "from": "?underob"}),
    }
    assert [b.name for b in scenario.world.movable] == ["a", "b", "c"]  # type: ignore[union-attr]
    assert "corrected:" in scenario.description
    assert "(clear b)" in scenario.description


def test_a_base_is_found_that_reaches_every_goal_target(bundled: dict[str, BenchmarkFiles]) -> None:
    hanoi = bundled["hanoi3"]
    loaded = load_tamp_problem(hanoi.xml, hanoi.problem, hanoi.domain)
    names = {b: loaded.mapping.pddl(b) or b for b in loaded.scene.names}
    choice = find_base(loaded, names)
    assert choice.reached == choice.targets > 0
    assert choice.margin > 0.05
    scenario = scene_scenario(loaded)
    assert scenario.world.robot.base == choice.pose  # type: ignore[union-attr]
    assert "found by physplan's reach search" in scenario.world.robot.base_source  # type: ignore[union-attr]
    # Masses come from the meshes' volumes where the file gives none.
    disc = scenario.world.body("d3")  # type: ignore[union-attr]
    assert disc.mass > 0
    assert not math.isclose(disc.mass, DENSITY)


def test_a_file_that_is_not_a_benchmark_scene_is_not_taken(tmp_path: Path) -> None:
    rdf = tmp_path / "world.xml"
    rdf.write_text('<?xml version="1.0"?><rdf:RDF xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#"/>')
    assert not TampKnowledgeSource().can_load(rdf)
    broken = tmp_path / "broken.xml"
    broken.write_text("<problem><objects>")
    assert TampKnowledgeSource().can_load(broken)  # its root is <problem>: reading it says what is wrong
    with pytest.raises(ScenarioError, match=r"broken\.xml: line 1, column \d+: malformed XML"):
        TampKnowledgeSource().load(broken)
    assert bundled_problems()  # the library still reads the bundled problems
