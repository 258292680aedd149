"""What the benchmark's files become for the Panda: grasps from above at a side family's grip point, the base
the reach search finds, and the goal decided from a scene's end state by geometry (no physics here)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from physplan.models import Scene
from physplan_tamp import BenchmarkFiles, load_tamp_problem
from physplan_tamp.endstate import end_state_goal
from physplan_tamp.scene import GraspFamily as SceneGraspFamily
from physplan_tamp.scene import GraspType
from physplan_tamp.world import (
    PALM_CLEARANCE,
    PALM_GAP,
    _deep_template,
    _home_blocked,
    _top_template,
    find_base,
    scene_scenario,
)

pytest.importorskip("trimesh")


def _family(kind: GraspType, z: float, x: float = 0.0) -> SceneGraspFamily:
    template = ((1.0, 0.0, 0.0, x), (0.0, 1.0, 0.0, 0.0), (0.0, 0.0, 1.0, z), (0.0, 0.0, 0.0, 1.0))
    return SceneGraspFamily(type=kind, template=template, axis=(0.0, 0.0, 1.0))


HANDLE = [(0.0, 0.0, 0.0), (0.03, 0.0, 0.065), (0.015, 0.0, 0.125)]


def test_a_side_family_on_its_axis_is_also_a_grasp_from_above_below_the_top() -> None:
    template = _top_template(_family(GraspType.SIDE, 0.12), HANDLE)
    assert template is not None
    matrix = np.array(template)
    # PR2 convention: x approaches (straight down the axis), y closes across it.
    assert np.allclose(matrix[:3, 0], (0.0, 0.0, -1.0))
    assert abs(matrix[:3, 1] @ (0.0, 0.0, 1.0)) < 1e-9
    assert np.allclose(np.cross(matrix[:3, 0], matrix[:3, 1]), matrix[:3, 2])
    # The grip point moves down from the template's 0.12 m so that the palm clears the handle's top.
    assert matrix[2, 3] == pytest.approx(0.125 - PALM_CLEARANCE)


def test_no_grasp_from_above_for_a_top_family_or_a_grip_point_off_the_axis() -> None:
    assert _top_template(_family(GraspType.TOP, 0.06), HANDLE) is None
    assert _top_template(_family(GraspType.SIDE, 0.06, x=0.05), HANDLE) is None


BLOCK = [(x, y, z) for x in (-0.04, 0.04) for y in (-0.04, 0.04) for z in (0.0, 0.08)]
DOWN = ((0.0, 0.0, -1.0, 0.0), (0.0, -1.0, 0.0, 0.0), (-1.0, 0.0, 0.0, 0.06), (0.0, 0.0, 0.0, 1.0))
"""Blocksworld's top template (PR2 convention: x approaches, here straight down), 20 mm below the top."""


def test_a_top_family_holds_as_deep_as_the_palm_keeps_its_gap_over_the_top() -> None:
    family = SceneGraspFamily(type=GraspType.TOP, template=DOWN, axis=(0.0, 0.0, 1.0))
    matrix = np.array(_deep_template(family, BLOCK))
    # Same orientation, the grip point moved down the approach: the palm (37 mm over the tool) keeps PALM_GAP.
    assert np.allclose(matrix[:3, :3], np.array(DOWN)[:3, :3])
    assert matrix[:2, 3] == pytest.approx((0.0, 0.0))
    assert matrix[2, 3] == pytest.approx(0.08 + PALM_GAP - 0.037)
    # Never higher than the file has it, never with the fingertips within 1 cm of the far end.
    deep = ((0.0, 0.0, -1.0, 0.0), (0.0, -1.0, 0.0, 0.0), (-1.0, 0.0, 0.0, 0.04), (0.0, 0.0, 0.0, 1.0))
    assert _deep_template(SceneGraspFamily(type=GraspType.TOP, template=deep, axis=(0.0, 0.0, 1.0)), BLOCK) == deep
    flat = [(x, y, z / 4) for x, y, z in BLOCK]  # a 20 mm slab: the fingertips (11 mm past the tool) stop 1 cm up
    assert np.array(_deep_template(family, flat))[2, 3] == pytest.approx(0.011 + 0.01)


def test_blocksworld_blocks_are_held_deeper_than_the_file_says(bundled: dict[str, BenchmarkFiles]) -> None:
    files = bundled["blocksworldC"]
    scenario = scene_scenario(load_tamp_problem(files.xml, files.problem, files.domain))
    assert isinstance(scenario.world, Scene)
    (grasp,) = scenario.world.body("a").grasps
    assert grasp.template[2][3] == pytest.approx(0.0803 + PALM_GAP - 0.037, abs=1e-3)


def test_a_disc_is_grasped_from_above_first_then_as_the_file_says(bundled: dict[str, BenchmarkFiles]) -> None:
    files = bundled["hanoi3"]
    scenario = scene_scenario(load_tamp_problem(files.xml, files.problem, files.domain))
    assert isinstance(scenario.world, Scene)
    grasps = scenario.world.body("d1").grasps
    assert [g.name for g in grasps] == ["above1", "side1"]
    # The benchmark's blocks have top grasps already: nothing is added.
    files = bundled["blocksworldC"]
    scenario = scene_scenario(load_tamp_problem(files.xml, files.problem, files.domain))
    assert isinstance(scenario.world, Scene)
    assert [g.name for g in scenario.world.body("a").grasps] == ["top1"]


def test_the_base_found_for_blocksworld_keeps_the_arm_at_home_below_the_ceiling(
    bundled: dict[str, BenchmarkFiles],
) -> None:
    files = bundled["blocksworldC"]
    loaded = load_tamp_problem(files.xml, files.problem, files.domain)
    names = {b: loaded.mapping.pddl(b) or b for b in loaded.scene.names}
    choice = find_base(loaded, names)
    from physplan_tamp.contact import world_box

    geometry, poses = loaded.geometry(), loaded.start_poses()
    boxes = np.array([world_box(geometry[b], poses[b]) for b in loaded.scene.names])
    pose = choice.pose
    assert not _home_blocked(boxes, pose.x, pose.y, pose.z, pose.yaw)
    # The arm at home reaches 0.79 m over its base; the ceiling's underside is at 0.33 m.
    ceiling = loaded.scene.names.index("table_ceiling")
    assert pose.z + 0.79 < boxes[ceiling, 2] or not (boxes[ceiling, 0] < pose.x + 0.4 < boxes[ceiling, 3])
    # A base under the ceiling at the table's height is refused.
    assert _home_blocked(boxes, 0.1, 0.0, -0.42, math.radians(10))


def test_the_goal_is_decided_from_the_end_state_by_the_poses(bundled: dict[str, BenchmarkFiles]) -> None:
    files = bundled["hanoi3"]
    loaded = load_tamp_problem(files.xml, files.problem, files.domain)
    scenario = scene_scenario(loaded)
    scene = scenario.world
    assert isinstance(scene, Scene)
    start = list(scene.initial_state())
    verdict = end_state_goal(loaded, scene, start)
    assert not verdict.satisfied
    # The tower moved whole from peg1 to peg3 (0.15 m along −y): the goal holds.
    moved = list(start)
    for name in ("d1", "d2", "d3"):
        moved[scene.object_offset(name) + 1] -= 0.15
    verdict = end_state_goal(loaded, scene, moved)
    assert verdict.satisfied
    assert all(check.holds for check in verdict.alternatives[0])
    # The same tower, still spinning: a body that moves rests on nothing.
    spinning = list(moved)
    spinning[scene.object_offset("d3") + 12] = 2.0
    assert not end_state_goal(loaded, scene, spinning).satisfied
