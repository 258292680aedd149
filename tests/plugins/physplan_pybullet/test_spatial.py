"""The pybullet propagator in space: a Scene with the Panda, through the propagator protocol (no mocks)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from physplan.errors import PhysicsError
from physplan.models import Arm, Body, Box, Gripper, Pose3D, Scene
from physplan.plugin.manager import get_plugin_manager
from physplan.plugin.protocols import Grasping, Rendering
from physplan.testing.grasping import CHECKS, PANDA_HOME, GraspConformance, hand_scene

pytest.importorskip("pybullet")


@pytest.fixture(scope="module")
def cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("pybullet-cache")


def _make(cache: Path) -> Any:
    return get_plugin_manager().component("propagator", "pybullet").create(cache_dir=str(cache))


def _table_scene(*, cube_at: tuple[float, float, float] = (0.5, -0.2, 0.025)) -> Scene:
    return Scene(
        robot=Arm(name="panda", base=Pose3D(x=0, y=0, z=0), home=PANDA_HOME, gripper=Gripper(max_force=100), payload=3),
        bodies=(
            Body(name="table", shape=Box(size_x=1.0, size_y=1.2, size_z=0.05), pose=Pose3D(x=0.4, y=0.0, z=-0.025)),
            Body(
                name="cube",
                shape=Box(size_x=0.05, size_y=0.05, size_z=0.05),
                pose=Pose3D(x=cube_at[0], y=cube_at[1], z=cube_at[2]),
                mass=0.1,
            ),
            Body(
                name="brick",
                shape=Box(size_x=0.1, size_y=0.05, size_z=0.05),
                pose=Pose3D(x=0.4, y=0.2, z=0.025),
                mass=0.3,
            ),
        ),
    )


@pytest.mark.parametrize("check", [c for c in CHECKS if c.startswith("spatial")])
def test_the_grasp_kit_in_space(check: str, cache: Path) -> None:
    GraspConformance(lambda: _make(cache), planar=False).run(check)


def test_registered_for_scenes_with_an_arm_and_a_grasp() -> None:
    component = get_plugin_manager().component("propagator", "pybullet")
    component.require("planar", "3d", "articulated", "grasp", "exact-state")


def test_the_state_follows_the_scenes_layout_and_round_trips_exactly(cache: Path) -> None:
    scene = _table_scene()
    propagator = _make(cache)
    propagator.reset(scene)
    state = np.asarray(propagator.get_state())
    assert state.shape == (scene.state_size,) == (2 * 9 + 2 * 13,)
    assert state.tolist() == list(scene.initial_state())
    written = state.copy()
    k = scene.object_offset("brick")
    written[k : k + 3] = (0.45, 0.25, 0.03)
    written[k + 7] = 0.1  # vx [m/s] of the link frame's origin
    propagator.set_state(written)
    assert propagator.get_state().tolist() == written.tolist()
    propagator.step(list(PANDA_HOME), 1 / 240)
    moved = np.asarray(propagator.get_state())
    # Read back from Bullet (not the written copy): the velocity is the link frame's, as written.
    assert moved[k + 7] == pytest.approx(0.1, abs=0.01)
    propagator.close()


def test_a_step_from_a_state_does_not_depend_on_what_was_simulated_before(cache: Path) -> None:
    scene = _table_scene()
    targets = list(PANDA_HOME)
    targets[0] += 0.4
    fresh = _make(cache)
    fresh.reset(scene)
    start = np.asarray(fresh.get_state())
    fresh.step(targets, 0.5)
    expected = np.asarray(fresh.get_state())
    used = _make(cache)
    used.reset(scene)
    used.step([v - 0.2 for v in PANDA_HOME[:7]] + [0.01, 0.01], 0.7)  # somewhere else first
    used.set_state(start)
    used.step(targets, 0.5)
    assert np.asarray(used.get_state()).tolist() == expected.tolist()
    fresh.close()
    used.close()


def test_freezing_holds_a_body_still_and_keeps_its_slice(cache: Path) -> None:
    scene = _table_scene(cube_at=(0.5, -0.2, 0.3))  # in the air: it falls unless frozen
    propagator = _make(cache)
    propagator.reset(scene)
    before = np.asarray(propagator.get_state())
    propagator.freeze(["cube"])
    assert propagator.frozen == frozenset({"cube"})
    propagator.step(list(PANDA_HOME), 0.5)
    k = scene.object_slice("cube")
    assert np.asarray(propagator.get_state())[k].tolist() == before[k].tolist()
    propagator.freeze([])
    propagator.step(list(PANDA_HOME), 0.5)
    assert np.asarray(propagator.get_state())[scene.object_offset("cube") + 2] < 0.1
    with pytest.raises(PhysicsError, match="table"):
        propagator.freeze(["table"])
    propagator.close()


def test_bad_input_is_a_physics_error_naming_what(cache: Path) -> None:
    scene = _table_scene()
    propagator = _make(cache)
    propagator.reset(scene)
    state = list(scene.initial_state())
    with pytest.raises(PhysicsError, match="entries"):
        propagator.set_state(state[:-1])
    bad = list(state)
    bad[scene.object_offset("brick") + 1] = float("nan")
    with pytest.raises(PhysicsError, match="brick"):
        propagator.set_state(bad)
    with pytest.raises(PhysicsError, match="duration"):
        propagator.step(list(PANDA_HOME), 0.0)
    with pytest.raises(PhysicsError, match="9 finite joint targets"):
        propagator.step([0.0] * 7, 0.1)
    propagator.close()
    with pytest.raises(PhysicsError, match="overlaps"):
        _make(cache).reset(_table_scene(cube_at=(0.4, 0.2, 0.025)))  # inside the brick
    other = _table_scene().model_copy(
        update={"robot": _table_scene().robot.model_copy(update={"urdf": "kuka_iiwa/model.urdf"})}
    )
    with pytest.raises(PhysicsError, match="Franka Panda"):
        _make(cache).reset(other)


def test_a_planar_world_is_still_the_planes_and_grasps_in_the_plane(cache: Path) -> None:
    from physplan.testing.propagators import push_world

    propagator = _make(cache)
    propagator.reset(hand_scene())
    assert isinstance(propagator, Grasping)
    with pytest.raises(PhysicsError, match="in the plane only"):
        propagator.attach("cube", 10.0)
    propagator.reset(push_world())
    assert len(propagator.get_state()) == 10
    start = propagator.get_state()
    propagator.grasp("box", 100.0)  # the planar grip: 5 kg lifted, carried as the robot backs off
    propagator.step((-50.0, 0.0), 0.5)
    end = propagator.get_state()
    assert end[0] < start[0] - 0.1
    assert end[4] - end[0] == pytest.approx(start[4] - start[0], abs=2e-3)
    propagator.close()


def test_a_scene_is_rendered_with_the_moved_body_highlighted(cache: Path) -> None:
    propagator = _make(cache)
    assert isinstance(propagator, Rendering)
    propagator.reset(_table_scene())
    image = propagator.render(320, 240, highlight=("cube",))
    assert image.shape == (240, 320, 3)
    assert image.dtype == np.uint8
    rgb = image.astype(int)
    orange = (rgb[:, :, 0] - rgb[:, :, 2] > 80).sum()
    blue = (rgb[:, :, 2] - rgb[:, :, 0] > 80).sum()  # the brick, a dynamic body not highlighted
    assert orange > 0
    assert blue > orange  # the brick is larger than the cube
    with pytest.raises(PhysicsError, match="pixels"):
        propagator.render(0, 10)
    propagator.close()
