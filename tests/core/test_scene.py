"""Worlds in space: 3D poses, shapes, bodies, an arm; the state layout of a scene; public names resolve."""

from __future__ import annotations

import math

import physplan
import physplan.models
import pytest
from hypothesis import given
from hypothesis import strategies as st
from physplan.models import Area, Arm, Body, Box, Cylinder, GraspFamily, Gripper, Placement, Pose3D, Scene

angles = st.floats(min_value=-math.pi, max_value=math.pi, allow_nan=False)


def test_every_public_name_resolves() -> None:
    for module in (physplan, physplan.models):
        for name in module.__all__:
            assert getattr(module, name) is not None, name


@given(angles, angles, angles)
def test_a_pose_survives_its_matrix(roll: float, pitch: float, yaw: float) -> None:
    pose = Pose3D.from_euler(0.1, -0.2, 0.3, roll=roll, pitch=pitch, yaw=yaw)
    again = Pose3D.from_matrix(pose.matrix())
    assert again.position == pytest.approx(pose.position)
    same = abs(sum(a * b for a, b in zip(again.quaternion, pose.quaternion, strict=True)))
    assert same == pytest.approx(1.0, abs=1e-9)  # q and -q are one rotation


def test_a_heading_is_the_yaw() -> None:
    assert Pose3D.from_euler(0, 0, 0, yaw=1.2).yaw == pytest.approx(1.2)


@pytest.mark.parametrize(
    ("rows", "match"),
    [
        ([[1, 0, 0, 0], [0, 1, 0, 0]], "3 or 4 rows of 4"),
        ([[1, 0, 0, 0], [0, 2, 0, 0], [0, 0, 1, 0]], "not orthonormal"),
        ([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, -1, 0]], "reflection"),
    ],
)
def test_a_matrix_that_is_no_pose_is_refused(rows: list[list[float]], match: str) -> None:
    with pytest.raises(ValueError, match=match):
        Pose3D.from_matrix(rows)


def test_a_quaternion_must_be_a_unit_one() -> None:
    with pytest.raises(ValueError, match="not a unit quaternion"):
        Pose3D(x=0, y=0, qw=2.0)


def _scene() -> Scene:
    table = Body(
        name="table",
        shape=Box(size_x=1.0, size_y=0.6, size_z=0.05),
        pose=Pose3D(x=0.5, y=0.0, z=0.4),
        placements=(Placement(name="top", lower=(-0.4, -0.25, 0.025), upper=(0.4, 0.25, 0.025)),),
    )
    cube = Body(
        name="cube",
        shape=Box(size_x=0.05, size_y=0.05, size_z=0.05),
        pose=Pose3D(x=0.5, y=0.1, z=0.45),
        mass=0.1,
        grasps=(GraspFamily(name="top", template=((1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0.05))),),
    )
    can = Body(name="can", shape=Cylinder(radius=0.03, height=0.1), pose=Pose3D(x=0.4, y=-0.1, z=0.475), mass=0.2)
    arm = Arm(name="panda", base=Pose3D(x=0, y=0, z=0.4), home=(0.0,) * 9, gripper=Gripper(max_force=60), payload=3)
    tray = Area(name="tray", lower=(0.6, -0.2, 0.4), upper=(0.8, 0.0, 0.6))
    return Scene(robot=arm, bodies=(table, cube, can), areas=(tray,))


def test_a_scene_lays_its_state_out_arm_first_then_each_dynamic_body() -> None:
    scene = _scene()
    assert [b.name for b in scene.movable] == ["cube", "can"]
    assert [b.name for b in scene.fixed] == ["table"]
    assert scene.state_size == 18 + 13 * 2
    assert scene.object_offset("can") == 18 + 13
    state = scene.initial_state()
    assert state[scene.object_slice("cube")][:7] == (0.5, 0.1, 0.45, 0.0, 0.0, 0.0, 1.0)
    assert scene.state_owner(3) == "arm 'panda'"
    assert scene.state_owner(scene.object_offset("can") + 2) == "body 'can'"
    assert scene.needs == ("3d", "articulated", "grasp")
    assert scene.region("tray").contains(0.7, -0.1, 0.5)


def test_names_are_unique_in_a_scene() -> None:
    scene = _scene()
    with pytest.raises(ValueError, match="used by a body and a area"):
        Scene(robot=scene.robot, bodies=scene.bodies, areas=(Area(name="cube", lower=(0, 0, 0), upper=(1, 1, 1)),))


def test_a_placement_and_an_area_have_ordered_corners() -> None:
    with pytest.raises(ValueError, match="above upper"):
        Placement(name="p", lower=(0, 0, 1), upper=(1, 1, 0))
    with pytest.raises(ValueError, match="above upper"):
        Area(name="a", lower=(2, 0, 0), upper=(1, 1, 1))
