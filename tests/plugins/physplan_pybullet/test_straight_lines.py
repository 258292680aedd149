"""The arm's straight tool lines, point placements and grasp widths (what the TAMP benchmark's discs need).

Real pybullet, fixed seeds, budgets in counts: no mocks, no time limits.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from physplan_pybullet.arm import BodySpec, Box, Mesh, Pose, Scene, Status, Surface, pick, place
from physplan_pybullet.arm.playout import time_parameterize, time_parameterize_through
from physplan_pybullet.arm.poses import quaternion_about
from physplan_pybullet.arm.tabletop import tabletop
from physplan_pybullet.arm.tasks import TaskSettings, _pre_places, _tool_line

CEILING = 0.45
"""The underside [m] of the ceiling over the pedestal in the sliding test."""
DISC = Path(__file__).resolve().parents[3] / "scenarios" / "tamp" / "problem1" / "hanoi_meshes" / "cylinder3.obj"


@pytest.fixture(scope="module")
def cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("lines-cache")


def test_a_polyline_is_timed_through_its_waypoints_within_the_limits() -> None:
    waypoints = [(0.0, 0.0), (0.1, 0.02), (0.2, 0.05), (0.3, 0.09)]
    limits, acceleration, dt = (1.0, 0.5), 2.0, 1 / 240
    q, qd = time_parameterize_through(waypoints, limits, acceleration, dt)
    assert np.allclose(q[-1], waypoints[-1])
    assert np.all(np.abs(qd) <= np.array(limits) + 1e-9)
    # Every row lies on the polyline: joint 1 is the piecewise-linear function of joint 0.
    xs, ys = zip(*waypoints, strict=True)
    assert np.allclose(q[:, 1], np.interp(q[:, 0], xs, ys), atol=1e-9)
    # It does not stop at the inner waypoints, so it is faster than rest to rest.
    stops, _ = time_parameterize(waypoints, limits, acceleration, dt)
    assert len(q) < len(stops)


def test_the_tool_keeps_to_its_straight_line_within_a_millimetre(cache: Path) -> None:
    cell = tabletop(cache)
    arm = cell.arm
    rng = np.random.default_rng(1)
    snapshot = cell.save()
    try:
        start = arm.configuration()
        low = arm.inverse_kinematics(arm.tool_pose().translated((0.1, 0.05, -0.15)), rng, start=start)
        assert low.q is not None
        line = _tool_line(cell, start, low.q, rng, TaskSettings())
        assert line is not None
        arm.set_configuration(start)
        a = np.array(arm.tool_pose().position)
        arm.set_configuration(low.q)
        b = np.array(arm.tool_pose().position)
        gaps = []
        for q in line:
            arm.set_configuration(q)
            p = np.array(arm.tool_pose().position)
            t = float(np.clip((p - a) @ (b - a) / ((b - a) @ (b - a)), 0.0, 1.0))
            gaps.append(float(np.linalg.norm(p - (a + t * (b - a)))))
        assert len(line) >= math.ceil(float(np.linalg.norm(b - a)) / 0.005)
        assert max(gaps) < 1e-3
    finally:
        cell.restore(snapshot)
        cell.scene.forget(snapshot.scene)


def test_a_point_placement_puts_the_object_there(cache: Path) -> None:
    cell = tabletop(cache)
    assert pick(cell, "cube", seed=2).solved
    point = (0.38, -0.36, 0.025)  # the cube's centre of mass on the table
    extent = (point[0] - 0.01, point[0] + 0.01, point[1] - 0.01, point[1] + 0.01)
    result = place(cell, "cube", Surface("table", extent, point), seed=2)
    assert result.status is Status.SOLVED, result.message
    com = cell.scene.com_pose("cube").position
    assert math.dist(com[:2], point[:2]) < 3e-3
    assert com[2] == pytest.approx(point[2], abs=2e-3)


def test_a_grasp_from_above_is_as_wide_as_the_handle_between_the_fingers(cache: Path) -> None:
    scene = Scene([BodySpec("disc", Mesh(DISC, (1.0, 1.0, 1.0), convex=False), Pose((0.0, 0.0, 0.0)))], cache_dir=cache)
    try:
        down = Pose((0.0, 0.0, 0.105), (1.0, 0.0, 0.0, 0.0))  # tool z down, 20 mm below the handle's top
        assert scene.extent("disc", down.rotate((0.0, 1.0, 0.0))) == pytest.approx(0.1, abs=1e-3)
        assert scene.grip_width("disc", down, (-0.037, 0.011)) == pytest.approx(0.03, abs=1e-3)
        # With nothing between the fingers, the whole body's width.
        above = Pose((0.0, 0.0, 0.3), (1.0, 0.0, 0.0, 0.0))
        assert scene.grip_width("disc", above, (-0.037, 0.011)) == pytest.approx(0.1, abs=1e-3)
    finally:
        scene.close()


def test_a_pre_place_stands_over_the_spot_then_beside_it_along_the_fingers_faces(cache: Path) -> None:
    cell = tabletop(cache)
    settings = TaskSettings()
    spot = cell.scene.pose("cube")
    down = Pose(orientation=quaternion_about((0.0, 0.0, 1.0), math.radians(30.0))) @ Pose(
        orientation=quaternion_about((1.0, 0.0, 0.0), math.pi)
    )
    tool = spot @ Pose((0.0, 0.0, 0.03), down.orientation)
    shifts = _pre_places(cell, "cube", spot, tool, settings)
    assert shifts[:3] == [(0.0, 0.0, 0.08), (0.0, 0.0, 0.04), (0.0, 0.0, 0.02)]
    # Then either way along the tool's horizontal x axis (the closing axis is y), at the place's height,
    # the cube's width along it (a 5 cm cube seen 30° off its faces) and twice the margin away: it slides
    # in over its support.
    x = tool.rotate((1.0, 0.0, 0.0))
    width = 0.05 * (math.cos(math.radians(30.0)) + math.sin(math.radians(30.0)))
    for shift, sign in zip(shifts[3:], (1.0, -1.0), strict=True):
        assert shift[2] == 0.0
        assert np.allclose(shift[:2], np.array(x[:2]) * sign * (width + 2 * settings.margin), atol=1e-4)
    # A tool whose x axis points up (a hand not pointing down) slides nowhere.
    sideways = spot @ Pose((0.0, 0.0, 0.03), quaternion_about((0.0, 1.0, 0.0), math.pi / 2))
    assert len(_pre_places(cell, "cube", spot, sideways, settings)) == 3


@pytest.mark.slow
def test_a_cube_slides_in_over_a_pedestal_under_a_ceiling_too_low_to_lower_it(cache: Path) -> None:
    # The wrist stands 0.30 m over the tool frame of a grasp from above: under this ceiling there is room
    # for it only at the place's own height, so the cube comes in sideways over the pedestal's top.
    pedestal = BodySpec("pedestal", Box((0.06, 0.06, 0.10)), Pose((0.6, 0.05, 0.05)))
    ceiling = BodySpec("ceiling", Box((0.36, 0.40, 0.02)), Pose((0.62, 0.10, CEILING + 0.01)))
    cell = tabletop(cache, extra=(pedestal, ceiling))
    assert pick(cell, "cube", seed=1).solved
    result = place(cell, "cube", Surface("pedestal", point=(0.6, 0.05, 0.125)), seed=1)
    assert result.status is Status.SOLVED, result.message
    x, y, z = cell.scene.com_pose("cube").position
    assert (x, y, z) == pytest.approx((0.6, 0.05, 0.125), abs=5e-3)
