"""The carried body's geometry: erosion, Minkowski sums, configuration-space obstacles, clearance, place goals."""

from __future__ import annotations

import math

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from physplan.models import Bounds, Box, Disc, FixedObstacle, MovableObject, Pose2D, Region, RegionKind, Robot, World
from physplan_tracking.carrier import Carrier
from physplan_tracking.controller import Dynamics, predicted_gap
from physplan_tracking.goals import PlaceGoal
from physplan_tracking.shapes import ConvexPolygon, footprint, overlap

coordinate = st.floats(-3, 3, allow_nan=False)
angle = st.floats(-math.pi, math.pi, allow_nan=False)


def _box(x: float, y: float, sx: float, sy: float, yaw: float = 0.0) -> ConvexPolygon:
    return footprint(Box(size_x=sx, size_y=sy), x, y, yaw)


def _boxes(low: float = 0.1, high: float = 1.5) -> st.SearchStrategy[ConvexPolygon]:
    """Rotated boxes of sides in [low, high] m, centred in [-3, 3]² m."""
    side = st.floats(low, high, allow_nan=False)
    return st.builds(_box, coordinate, coordinate, side, side, angle)


points = st.tuples(coordinate, coordinate)


@settings(max_examples=80, deadline=None)
@given(_boxes(0.6, 2.0), _boxes(0.05, 0.75), points)
@example(_box(0.0, 0.0, 0.625, 0.75, 1.0), _box(0.0, 0.0, 0.625, 0.5, 1.0), (0.0, 0.0))  # an exact fit: a point
def test_a_translation_in_the_erosion_puts_the_body_inside(
    region: ConvexPolygon, body: ConvexPolygon, t: tuple[float, float]
) -> None:
    """The body need not contain the origin (a held object beside the robot's centre)."""
    eroded = region.eroded(body)
    inside = all(region.contains(p, 1e-9) for p in body.translated(*t).vertices)
    if eroded is None:
        assert not inside
    elif isinstance(eroded, tuple):
        assert all(region.contains(p, 1e-6) for p in body.translated(*eroded).vertices)
    else:
        if abs(eroded.depth(t)) > 1e-6:
            assert eroded.contains(t, 0.0) == inside
        for corner in eroded.vertices:
            assert all(region.contains(p, 1e-6) for p in body.translated(*corner).vertices)


@settings(max_examples=80, deadline=None)
@given(_boxes(), _boxes(), points)
def test_the_reflected_minkowski_sum_is_where_the_body_overlaps(
    obstacle: ConvexPolygon, body: ConvexPolygon, t: tuple[float, float]
) -> None:
    """Body + t overlaps the obstacle exactly when t lies strictly inside obstacle ⊕ (−body)."""
    depth = obstacle.minkowski(body.reflected()).depth(t)
    if abs(depth) > 1e-6:
        assert overlap(body.translated(*t), obstacle, tol=0.0) == (depth > 0)


def _world_with_crate() -> World:
    return World(
        bounds=Bounds(x_min=0, x_max=6, y_min=0, y_max=6),
        robot=Robot(name="robot", shape=Disc(radius=0.2), pose=Pose2D(x=1, y=1), mass=10, max_force=40, drag=5),
        movable=(
            MovableObject(
                name="crate", shape=Box(size_x=0.5, size_y=0.5), pose=Pose2D(x=1.455, y=1), mass=1, friction=0.4
            ),
        ),
        regions=(
            Region(name="shelf", kinds=(RegionKind.PLACEMENT,), shape=Box(size_x=1, size_y=1), pose=Pose2D(x=4, y=4)),
        ),
    )


@settings(max_examples=60, deadline=None)
@given(st.tuples(st.floats(0.5, 5.5), st.floats(0.5, 5.5)), _boxes())
def test_a_centre_outside_the_carriers_obstacle_keeps_disc_and_crate_clear(
    centre: tuple[float, float], obstacle: ConvexPolygon
) -> None:
    world = _world_with_crate()
    carrier = Carrier.of(world, world.initial_state(), ["crate"])
    obstacle = obstacle.translated(3, 3)
    x, y = centre
    margin = 0.05
    grown = carrier.obstacle(obstacle, margin)
    if grown.strictly_contains((x, y)):
        return
    disc = footprint(Disc(radius=0.2), x, y, 0.0)
    crate = _box(x + 0.455, y, 0.5, 0.5)
    assert not overlap(disc, obstacle.inflated(margin * 0.999))
    assert not overlap(crate, obstacle.inflated(margin * 0.999))


def test_the_bare_carrier_is_the_inflated_robot() -> None:
    world = _world_with_crate()
    carrier = Carrier.of(world, world.initial_state(), [])
    obstacle = _box(3, 3, 1, 1)
    assert carrier.obstacle(obstacle, 0.05).vertices == obstacle.inflated(0.25).vertices
    assert carrier.free_box(world, 0.05) == (0.25, 0.25, 5.75, 5.75)


def _walled() -> World:
    """The crate's world with a 1 m square wall at (3, 3)."""
    wall = FixedObstacle(name="w", shape=Box(size_x=1, size_y=1), pose=Pose2D(x=3, y=3))
    return _world_with_crate().model_copy(update={"fixed": (wall,)})


def test_the_clearance_is_the_gap_of_the_body() -> None:
    world = _walled()
    bare = Carrier.of(world, world.initial_state(), []).clearance(world, 0.0)
    assert bare.gap((2.0, 3.0)) == pytest.approx(2.5 - 2.0 - 0.2)  # the wall's west face at x 2.5
    assert bare.gap((0.5, 5.7)) == pytest.approx(0.1)  # the bounds: 6 − 5.7 − 0.2
    carried = Carrier.of(world, world.initial_state(), ["crate"]).clearance(world, 0.0)
    # The crate reaches 0.705 m east of the robot's centre: its east face is what nears the wall.
    assert carried.gap((1.5, 3.0)) == pytest.approx(2.5 - 1.5 - 0.705, abs=1e-9)


def test_the_prediction_includes_the_stop_it_needs() -> None:
    """Heading for a wall 0.3 m away at 0.5 m/s: one period of cruising already reaches it; at 0.1 m/s the
    period ends short of it, but only a stop that the force limit allows tells whether the robot can halt."""
    world = _walled()
    clearance = Carrier(0.2).clearance(world, 0.0)
    robot = Dynamics(10, 5)
    responses = [robot.response(k / 20) for k in range(1, 21)]
    start = (2.0, 3.0)  # rim 0.3 m from the wall
    assert predicted_gap(clearance, responses, start, (0.5, 0.0), (2.5, 0.0), max_force=40) < 0
    weak = predicted_gap(clearance, responses, start, (0.2, 0.0), (1.0, 0.0), max_force=0.5)
    strong = predicted_gap(clearance, responses, start, (0.2, 0.0), (1.0, 0.0), max_force=40)
    assert weak < strong


def test_place_goal_stopping_points_put_the_held_object_deep_inside() -> None:
    world = _world_with_crate()
    goal = PlaceGoal(world, "shelf")
    relative = _box(0.455, 0.0, 0.5, 0.5)
    points = goal.stopping_points(relative, 0.1, [(1.0, 1.0)])
    assert points
    for p in points:
        crate = relative.translated(*p)
        assert goal.holds(crate)
        assert all(3.5 + 0.1 - 1e-9 <= x <= 4.5 - 0.1 + 1e-9 for x, _ in crate.vertices)
    assert goal.stopping_points(_box(0.455, 0.0, 1.2, 0.5), 0.0, []) == []  # wider than the shelf
