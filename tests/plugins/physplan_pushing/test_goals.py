"""Goal distances and the planar geometry behind them."""

from __future__ import annotations

import math

import pytest
from physplan.models import (
    Bounds,
    Box,
    Disc,
    MovableObject,
    Pose2D,
    Region,
    RegionKind,
    Robot,
    World,
    convex_hull,
    disc_polygon_clearance,
    penetration_depth,
    point_polygon_distance,
    shape_at,
)
from physplan_pushing.goals import MoveGoal, PushGoal

UNIT = ((0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0))


def test_point_polygon_distance() -> None:
    assert point_polygon_distance(0.5, 0.5, UNIT) == 0.0
    assert point_polygon_distance(1.0, 0.5, UNIT) == 0.0
    assert point_polygon_distance(2.0, 0.5, UNIT) == pytest.approx(1.0)
    assert point_polygon_distance(2.0, 2.0, UNIT) == pytest.approx(math.sqrt(2))
    assert point_polygon_distance(0.5, 0.5, tuple(reversed(UNIT))) == 0.0  # clockwise too


def test_penetration_depth_is_the_distance_still_to_travel() -> None:
    shifted = tuple((x + 0.75, y) for x, y in UNIT)
    assert penetration_depth(UNIT, shifted) == pytest.approx(0.25)
    apart = tuple((x + 1.5, y) for x, y in UNIT)
    assert penetration_depth(UNIT, apart) == 0.0
    touching = tuple((x + 1.0, y) for x, y in UNIT)
    assert penetration_depth(UNIT, touching) == 0.0
    rotated = shape_at(Box(size_x=1.0, size_y=1.0), Pose2D(x=0.5, y=0.5, yaw=math.pi / 4))
    assert penetration_depth(UNIT, rotated) > 0.5


def test_disc_clearance_and_hull() -> None:
    assert disc_polygon_clearance(1.5, 0.5, 0.2, UNIT) == pytest.approx(0.3)
    assert disc_polygon_clearance(1.1, 0.5, 0.2, UNIT) < 0
    hull = convex_hull([*UNIT, (0.5, 0.5), (0.2, 0.8)])
    assert set(hull) == set(UNIT)


def test_move_goal_distance_to_box_and_disc_regions() -> None:
    box = Region(name="g", kinds=(RegionKind.GOAL,), shape=Box(size_x=1.0, size_y=1.0), pose=Pose2D(x=8.5, y=6.5))
    goal = MoveGoal(box)
    assert goal.distance(8.5, 6.5) == 0.0
    assert goal.distance(8.0, 6.5) == 0.0
    assert goal.distance(7.0, 6.5) == pytest.approx(1.0)
    disc = Region(name="d", kinds=(RegionKind.GOAL,), shape=Disc(radius=0.5), pose=Pose2D(x=0.0, y=0.0))
    assert MoveGoal(disc).distance(2.0, 0.0) == pytest.approx(1.5)


def _corridor_world() -> World:
    """box_b in a corridor (x 4.6..5.9) with the region m_b1 (x 3.8..4.6) west of it."""
    return World(
        bounds=Bounds(x_min=0.0, x_max=10.0, y_min=0.0, y_max=8.0),
        robot=Robot(name="robot", shape=Disc(radius=0.2), pose=Pose2D(x=4.0, y=6.0), mass=10.0, max_force=40.0),
        movable=(
            MovableObject(
                name="box_b", shape=Box(size_x=0.5, size_y=0.5), pose=Pose2D(x=5.0, y=6.0), mass=2.0, friction=0.4
            ),
        ),
        regions=(
            Region(
                name="corridor1",
                kinds=(RegionKind.CRITICAL,),
                shape=Box(size_x=1.3, size_y=1.0),
                pose=Pose2D(x=5.25, y=6.0),
            ),
            Region(
                name="m_b1", kinds=(RegionKind.CRITICAL,), shape=Box(size_x=0.8, size_y=1.0), pose=Pose2D(x=4.2, y=6.0)
            ),
        ),
    )


def test_push_goal_distance() -> None:
    world = _corridor_world()
    goal = PushGoal(world, "box_b", ["corridor1"])
    box = world.movable[world.movable_index("box_b")]
    corridor = world.region("corridor1")
    # box_b (0.5 m) sits at x = 5.0 in corridor1 (x 4.6..5.9): 1.15 m to go east, 0.65 m west
    assert goal.distance(box.pose.x, box.pose.y, 0.0) == pytest.approx(0.65)
    east = corridor.pose.x + corridor.shape.size_x / 2 + box.shape.size_x / 2
    assert goal.distance(east + 0.01, box.pose.y, 0.0) == 0.0
    assert goal.distance(east - 0.1, box.pose.y, 0.0) == pytest.approx(0.1)
    # straddling m_b1 (x 3.8..4.6) and corridor1: both depths count
    both = PushGoal(world, "box_b", ["corridor1", "m_b1"])
    assert goal.distance(4.5, box.pose.y, 0.0) == pytest.approx(0.15)
    assert both.distance(4.5, box.pose.y, 0.0) == pytest.approx(0.15 + 0.35)
