"""The tracker's geometry: inflation, crossings, clearing distances, and the visibility graph's routes."""

from __future__ import annotations

import itertools
import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from physplan.models import Bounds, Box, Disc, MovableObject, Pose2D, Region, RegionKind, Robot, World
from physplan_tracking.goals import MoveGoal, PushGoal
from physplan_tracking.shapes import ConvexPolygon, convex_hull, footprint, overlap
from physplan_tracking.visibility import Route, VisibilityGraph

Point = tuple[float, float]


def square(x: float, y: float, half: float) -> ConvexPolygon:
    return ConvexPolygon([(x - half, y - half), (x + half, y - half), (x + half, y + half), (x - half, y + half)])


def blocked(route: Route, obstacles: list[ConvexPolygon], samples: int = 200) -> bool:
    """Whether any sampled point of the route lies inside an obstacle by more than 1 µm: an independent
    check of the graph's own segment test (a start inside an obstacle escapes unchecked, by design)."""
    legs = list(itertools.pairwise(route.points))
    if any(polygon.strictly_contains(route.points[0]) for polygon in obstacles):
        legs = legs[1:]
    for a, b in legs:
        for k in range(samples + 1):
            t = k / samples
            p = (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
            if any(polygon.depth(p) > 1e-6 for polygon in obstacles):
                return True
    return False


def brute_force_length(graph: VisibilityGraph, start: Point, target: Point) -> float:
    """Shortest start → target length over the graph's nodes by Floyd–Warshall (no queue, no early stop)."""
    points = [start, *graph.nodes, target]
    n = len(points)
    dist = [[math.inf] * n for _ in range(n)]
    for i in range(n):
        dist[i][i] = 0.0
        for j in range(i + 1, n):
            if graph.visible(points[i], points[j]):
                d = math.dist(points[i], points[j])
                dist[i][j] = dist[j][i] = d
    for k in range(1, n - 1):  # the target is no waypoint
        for i in range(n):
            for j in range(n):
                dist[i][j] = min(dist[i][j], dist[i][k] + dist[k][j])
    return dist[0][n - 1]


# -- shapes ------------------------------------------------------------------------------------


def test_hull_is_counter_clockwise_without_collinear_points() -> None:
    hull = convex_hull([(0, 0), (1, 0), (2, 0), (2, 2), (0, 2), (1, 1)])
    assert hull == ((0, 0), (2, 0), (2, 2), (0, 2))


def test_crossing_touching_and_missing() -> None:
    box = square(0.0, 0.0, 1.0)
    assert box.crossed_by((-2.0, 0.0), (2.0, 0.0))
    assert not box.crossed_by((-2.0, 1.0), (2.0, 1.0))  # along an edge: touching
    assert not box.crossed_by((-2.0, 1.5), (2.0, 1.5))
    assert not box.crossed_by((1.0, 1.0), (2.0, 3.0))  # from a corner outwards
    assert box.crossed_by((-1.0, -1.0), (1.0, 1.0))  # a diagonal between corners


def test_a_square_inflated_is_a_chamfered_octagon() -> None:
    grown = square(0.0, 0.0, 1.0).inflated(0.5)
    assert len(grown.vertices) == 8
    # Each corner's two vertices lie 0.5/cos(22.5°) from it, tangent to its arc.
    reach = 0.5 / math.cos(math.pi / 8)
    for x, y in grown.vertices:
        corner = (math.copysign(1.0, x), math.copysign(1.0, y))
        assert math.dist((x, y), corner) == pytest.approx(reach)
    assert grown.contains((1.5, 0.0))
    assert not grown.strictly_contains((1.5, 0.0))


@settings(max_examples=60, deadline=None)
@given(
    points=st.lists(st.tuples(st.floats(-2, 2), st.floats(-2, 2)), min_size=3, max_size=8),
    delta=st.floats(0.01, 1.0),
    angle=st.floats(0, 2 * math.pi),
    along=st.floats(0, 1),
)
def test_inflation_contains_every_point_within_delta(
    points: list[Point], delta: float, angle: float, along: float
) -> None:
    hull = convex_hull(points)
    if len(hull) < 3:
        return
    try:
        polygon = ConvexPolygon(hull)
    except ValueError:
        return
    grown = polygon.inflated(delta)
    # A boundary point pushed out by delta (or less) in any direction is inside the inflation.
    i = int(along * len(hull)) % len(hull)
    a, b = hull[i], hull[(i + 1) % len(hull)]
    base = (a[0] + along * (b[0] - a[0]), a[1] + along * (b[1] - a[1]))
    p = (base[0] + delta * math.cos(angle), base[1] + delta * math.sin(angle))
    assert grown.contains(p, tol=1e-9)
    assert all(grown.contains(v) for v in polygon.vertices)


def test_overlap_needs_shared_interior() -> None:
    assert overlap(square(0, 0, 1), square(1.5, 0, 1))
    assert not overlap(square(0, 0, 1), square(2.0, 0, 1))  # touching
    assert not overlap(square(0, 0, 1), square(3.0, 3.0, 1))


# -- goals -------------------------------------------------------------------------------------


def _world(*movable: MovableObject, regions: tuple[Region, ...] = ()) -> World:
    return World(
        bounds=Bounds(x_min=-5, x_max=5, y_min=-5, y_max=5),
        robot=Robot(name="robot", shape=Disc(radius=0.2), pose=Pose2D(x=-3, y=0), mass=10.0, max_force=40.0),
        movable=movable,
        regions=regions,
    )


def test_a_box_leaves_a_lane_after_the_lane_minus_its_overlap() -> None:
    crate = MovableObject(name="crate", shape=Box(size_x=0.6, size_y=0.6), pose=Pose2D(x=0, y=0), mass=1, friction=0.5)
    lane = Region(name="lane", kinds=(RegionKind.CRITICAL,), shape=Box(size_x=1.0, size_y=1.0), pose=Pose2D(x=0, y=0))
    goal = PushGoal(_world(crate, regions=(lane,)), "crate", ["lane"])
    body = goal.footprint(0.0, 0.0, 0.0)
    # The box's west edge (−0.3) must pass the lane's east edge (0.5): 0.8 m east, and the same in every axis way.
    for direction in ((1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)):
        assert goal.clearing_distance(body, direction) == pytest.approx(0.8)
    assert goal.clearing_distance(goal.footprint(0.0, 0.0, 0.0, margin=0.05), (1.0, 0.0)) == pytest.approx(
        0.85, abs=1e-6
    )
    assert not goal.clear(0.0, 0.0, 0.0)
    assert goal.clear(0.8, 0.0, 0.0)
    assert not goal.clear(0.8, 0.0, 0.0, margin=0.01)


def test_two_critical_regions_with_a_gap_between_them() -> None:
    crate = MovableObject(name="crate", shape=Box(size_x=0.2, size_y=0.2), pose=Pose2D(x=0, y=0), mass=1, friction=0.5)
    first = Region(name="a", kinds=(RegionKind.CRITICAL,), shape=Box(size_x=0.4, size_y=1.0), pose=Pose2D(x=0, y=0))
    second = Region(name="b", kinds=(RegionKind.CRITICAL,), shape=Box(size_x=0.4, size_y=1.0), pose=Pose2D(x=1.0, y=0))
    goal = PushGoal(_world(crate, regions=(first, second)), "crate", ["a", "b"])
    # East, the box fits in the 0.6 m gap between the regions after 0.3 m.
    assert goal.clearing_distance(goal.footprint(0, 0, 0), (1.0, 0.0)) == pytest.approx(0.3)


def test_stopping_points_lie_deep_in_the_region() -> None:
    region = Region(name="goal", kinds=(RegionKind.GOAL,), shape=Box(size_x=1.0, size_y=0.8), pose=Pose2D(x=2, y=1))
    goal = MoveGoal(region)
    points = goal.stopping_points(0.1, [(0.0, 0.0)])
    assert points
    for x, y in points:
        assert goal.reached(x, y)
        assert 1.6 - 1e-9 <= x <= 2.4 + 1e-9
        assert 0.7 - 1e-9 <= y <= 1.3 + 1e-9
    assert (1.6, 0.7) in [(round(x, 9), round(y, 9)) for x, y in points]  # nearest to the origin
    assert not goal.reached(2.6, 1.0)


# -- the visibility graph ----------------------------------------------------------------------


def test_a_free_route_is_the_straight_segment() -> None:
    graph = VisibilityGraph([], (-5, -5, 5, 5))
    route = graph.route((0.0, 0.0), [(3.0, 4.0)])
    assert route is not None
    assert route.points == ((0.0, 0.0), (3.0, 4.0))
    assert route.length == pytest.approx(5.0)


def test_around_a_square_by_its_inflated_corners() -> None:
    obstacle = square(0.0, 0.0, 1.0).inflated(0.25)
    graph = VisibilityGraph([obstacle], (-5, -5, 5, 5))
    route = graph.route((-3.0, 0.0), [(3.0, 0.0)])
    assert route is not None
    assert route.length == pytest.approx(brute_force_length(graph, (-3.0, 0.0), (3.0, 0.0)))
    assert not blocked(route, [obstacle])
    # The problem is symmetric: the tie goes to the first node in order, every time.
    again = VisibilityGraph([square(0.0, 0.0, 1.0).inflated(0.25)], (-5, -5, 5, 5)).route((-3.0, 0.0), [(3.0, 0.0)])
    assert again == route


def test_no_route_into_an_enclosure() -> None:
    walls = [
        ConvexPolygon([(-2, 1), (2, 1), (2, 1.5), (-2, 1.5)]),
        ConvexPolygon([(-2, -1.5), (2, -1.5), (2, -1), (-2, -1)]),
        ConvexPolygon([(-2, -1.5), (-1.5, -1.5), (-1.5, 1.5), (-2, 1.5)]),
        ConvexPolygon([(1.5, -1.5), (2, -1.5), (2, 1.5), (1.5, 1.5)]),
    ]
    graph = VisibilityGraph(walls, (-5, -5, 5, 5))
    assert graph.route((-4.0, 0.0), [(0.0, 0.0)]) is None
    assert graph.routes((-4.0, 0.0), [(0.0, 0.0), (4.0, 0.0)])[1] is not None


def test_a_target_inside_an_obstacle_is_unreachable() -> None:
    graph = VisibilityGraph([square(0, 0, 1)], (-5, -5, 5, 5))
    assert graph.route((-3.0, 0.0), [(0.0, 0.0)]) is None


def test_a_start_inside_an_inflation_escapes_to_its_boundary() -> None:
    obstacle = square(0.0, 0.0, 0.5).inflated(0.3)
    graph = VisibilityGraph([obstacle], (-5, -5, 5, 5))
    # The robot touches the box's east face (0.5 + its radius 0.2) but lies inside the 0.3 inflation.
    route = graph.route((0.7, 0.0), [(3.0, 0.0)])
    assert route is not None
    assert route.points[0] == (0.7, 0.0)
    assert route.points[1][0] == pytest.approx(0.8, abs=1e-5)
    assert route.points[1][1] == pytest.approx(0.0)
    assert route.length == pytest.approx(2.3, abs=1e-5)


@st.composite
def boxes(draw: st.DrawFn) -> list[ConvexPolygon]:
    """Up to five inflated axis-aligned boxes on a coarse grid (they may overlap)."""
    count = draw(st.integers(0, 5))
    out = []
    for _ in range(count):
        x = draw(st.integers(-3, 3)) * 0.5
        y = draw(st.integers(-3, 3)) * 0.5
        hx = draw(st.integers(1, 4)) * 0.1
        hy = draw(st.integers(1, 4)) * 0.1
        out.append(
            ConvexPolygon([(x - hx, y - hy), (x + hx, y - hy), (x + hx, y + hy), (x - hx, y + hy)]).inflated(0.25)
        )
    return out


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    obstacles=boxes(),
    start=st.tuples(st.floats(-4.5, 4.5), st.floats(-4.5, 4.5)),
    target=st.tuples(st.floats(-4.5, 4.5), st.floats(-4.5, 4.5)),
)
def test_routes_are_clear_shortest_and_repeatable(obstacles: list[ConvexPolygon], start: Point, target: Point) -> None:
    graph = VisibilityGraph(obstacles, (-5, -5, 5, 5))
    if not graph.free(start) or not graph.free(target):
        return
    route = graph.route(start, [target])
    shortest = brute_force_length(graph, start, target)
    if route is None:
        assert shortest == math.inf
        return
    assert route.points[0] == start
    assert route.points[-1] == target
    assert route.length == pytest.approx(sum(math.dist(a, b) for a, b in itertools.pairwise(route.points)))
    assert route.length == pytest.approx(shortest, rel=1e-9, abs=1e-9)
    assert route.length >= math.dist(start, target) - 1e-9
    assert not blocked(route, obstacles)
    assert VisibilityGraph(obstacles, (-5, -5, 5, 5)).route(start, [target]) == route


def test_footprint_of_a_rotated_box() -> None:
    body = footprint(Box(size_x=2.0, size_y=1.0), 1.0, 1.0, math.pi / 2)
    xs = sorted(round(x, 9) for x, _ in body.vertices)
    ys = sorted(round(y, 9) for _, y in body.vertices)
    assert (xs[0], xs[-1], ys[0], ys[-1]) == (0.5, 1.5, 0.0, 2.0)
