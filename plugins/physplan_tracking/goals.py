"""When a move, a push or a place is done, and where the tracker aims for it.

The tests are the task's own (the same as every physplan motion planner's):

* a **move** is done when the robot's centre lies in the ``target`` region;
* a **push** is done when the pushed object's footprint overlaps none of the
  ``critical`` regions;
* a **place** is done when the held object's footprint lies inside the ``to``
  region (the tracker asks the kind's own goal distance, and aims with
  :class:`PlaceGoal`).

The tracker adds what a controller needs: points deep inside the target
region to stop at (:meth:`MoveGoal.stopping_points`), the same footprint test
with a margin (:meth:`PushGoal.clear`), how far the object must travel
along a direction until it is clear (:meth:`PushGoal.clearing_distance`), and
the robot centres at which a held object lies deep inside a placement region
(:meth:`PlaceGoal.stopping_points`).

Regions are taken as convex: a polygon region by its convex hull (a target
point is still checked against the polygon itself), a disc region exactly
for containment and by an inscribed polygon for stopping points.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from physplan.models import Box, Disc, Region, World

from physplan_tracking.shapes import TOLERANCE, ConvexPolygon, Point, footprint, overlap

__all__ = ["MoveGoal", "PlaceGoal", "PushGoal"]


def _region_polygon(region: Region) -> ConvexPolygon:
    """A region's convex outline [m]: a disc by its inscribed 16-gon, anything else by its convex hull."""
    shape = region.shape
    pose = region.pose
    if isinstance(shape, Disc):
        n = 16
        return ConvexPolygon(
            [
                (
                    pose.x + shape.radius * math.cos(2 * math.pi * k / n),
                    pose.y + shape.radius * math.sin(2 * math.pi * k / n),
                )
                for k in range(n)
            ]
        )
    return footprint(shape, pose.x, pose.y, pose.yaw)


class MoveGoal:
    """The robot's centre inside the target region.

    :param region: the region to reach.
    """

    def __init__(self, region: Region) -> None:
        self.region = region
        self._outline = _region_polygon(region)

    def reached(self, x: float, y: float) -> bool:
        """Whether the robot's centre (x, y) [m] lies in the region (its boundary included)."""
        shape, pose = self.region.shape, self.region.pose
        dx, dy = x - pose.x, y - pose.y
        if isinstance(shape, Disc):
            return math.hypot(dx, dy) <= shape.radius + TOLERANCE
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        lx, ly = c * dx + s * dy, -s * dx + c * dy
        if isinstance(shape, Box):
            return abs(lx) <= shape.size_x / 2 + TOLERANCE and abs(ly) <= shape.size_y / 2 + TOLERANCE
        return _inside_polygon((lx, ly), shape.points)

    def stopping_points(self, depth: float, towards: Sequence[Point]) -> list[Point]:
        """Candidate points to stop at, at least ``depth`` [m] inside the region; none when it is not that wide.

        The region shrunk by ``depth`` gives its centre, its corners, its edge
        midpoints and the point of it nearest to each of ``towards`` (the
        graph's nodes and the start: the nearest point from the last waypoint
        ends the shortest route into the region). Only points that lie in the
        region itself are kept (a polygon region is shrunk as its convex hull).
        """
        inner = self._outline.inset(depth)
        return [p for p in _spread(inner, towards) if self.reached(*p)]


class PlaceGoal:
    """The held object's footprint inside the placement region.

    The robot's centre is what the tracker steers: with the object at
    ``relative`` (its footprint relative to the robot's centre, fixed by the
    grip), the centres that put it inside form the region eroded by that
    footprint (:meth:`~physplan_tracking.shapes.ConvexPolygon.eroded`).

    :param world: the world (the region).
    :param region: the placement region's name.
    :raises KeyError: for an unknown region.
    """

    def __init__(self, world: World, region: str) -> None:
        self.region = world.region(region)
        self._outline = _region_polygon(self.region)

    def holds(self, body: ConvexPolygon) -> bool:
        """Whether the footprint ``body`` [m] lies inside the region's outline (its boundary included)."""
        return all(self._outline.contains(p) for p in body.vertices)

    def stopping_points(self, relative: ConvexPolygon, depth: float, towards: Sequence[Point]) -> list[Point]:
        """Robot centres [m] to stop at, at least ``depth`` [m] inside the set of centres that put the object
        (``relative`` to the robot's centre) inside the region; none when there is no such set that deep.

        The same candidates as :meth:`MoveGoal.stopping_points`, over that set.
        """
        centres = self._outline.eroded(relative)
        if centres is None or (isinstance(centres, tuple) and depth > 0):
            return []
        inner = centres if isinstance(centres, tuple) else centres.inset(depth)
        return [p for p in _spread(inner, towards) if self.holds(relative.translated(*p))]


def _spread(inner: ConvexPolygon | Point | None, towards: Sequence[Point]) -> list[Point]:
    """Points of ``inner`` (without repeats, in a fixed order): a point itself; of a polygon its centroid,
    corners, edge midpoints and the point nearest to each of ``towards``."""
    if inner is None:
        return []
    if isinstance(inner, tuple):
        points: list[Point] = [inner]
    else:
        n = len(inner.vertices)
        points = [inner.centroid(), *inner.vertices]
        points += [
            (
                (inner.vertices[i][0] + inner.vertices[(i + 1) % n][0]) / 2,
                (inner.vertices[i][1] + inner.vertices[(i + 1) % n][1]) / 2,
            )
            for i in range(n)
        ]
        points += [inner.closest_point(p) for p in towards]
    seen: set[Point] = set()
    kept: list[Point] = []
    for p in points:
        if p not in seen:
            seen.add(p)
            kept.append(p)
    return kept


class PushGoal:
    """The pushed object's footprint clear of every critical region.

    :param world: the world (the object's shape).
    :param obj: name of the pushed object.
    :param critical: the regions it must leave.
    :raises KeyError: for an unknown object or region.
    """

    def __init__(self, world: World, obj: str, critical: Sequence[str]) -> None:
        self.object = world.movable[world.movable_index(obj)]
        self.regions = tuple(_region_polygon(world.region(name)) for name in critical)

    def footprint(self, x: float, y: float, yaw: float, margin: float = 0.0) -> ConvexPolygon:
        """The object's footprint at (x [m], y [m], yaw [rad]), grown by ``margin`` [m]."""
        return footprint(self.object.shape, x, y, yaw).inflated(margin)

    def clear(self, x: float, y: float, yaw: float, margin: float = 0.0) -> bool:
        """Whether the footprint at that pose, grown by ``margin`` [m], overlaps none of the critical regions."""
        body = self.footprint(x, y, yaw, margin)
        return not any(overlap(body, region) for region in self.regions)

    def clearing_distance(self, body: ConvexPolygon, direction: Point) -> float:
        """The shortest travel t ≥ 0 [m] along the unit ``direction`` after which ``body`` (a footprint,
        grown by the push margin) overlaps no critical region.

        ``body + t·direction`` overlaps a convex region R exactly when
        ``t·direction`` lies inside the Minkowski difference R ⊕ (−body), so
        each region blocks an open interval of t; the answer is the first t ≥ 0
        outside all of them (a gap between two regions counts).
        """
        blocked: list[tuple[float, float]] = []
        for region in self.regions:
            difference = ConvexPolygon.hull(
                [(rx - bx, ry - by) for rx, ry in region.vertices for bx, by in body.vertices]
            )
            interval = difference.ray_interval((0.0, 0.0), direction)
            if interval is not None:
                blocked.append(interval)
        t = 0.0
        moved = True
        while moved:
            moved = False
            for low, high in blocked:
                if low < t < high:
                    t = high
                    moved = True
        return t


def _inside_polygon(p: Point, points: Sequence[tuple[float, float]]) -> bool:
    """Whether ``p`` lies inside the simple polygon through ``points`` (even–odd rule; the boundary counts)."""
    x, y = p
    inside = False
    n = len(points)
    for i in range(n):
        (x0, y0), (x1, y1) = points[i], points[(i + 1) % n]
        ex, ey = x1 - x0, y1 - y0
        length = math.hypot(ex, ey)
        if length > 0 and abs(ex * (y - y0) - ey * (x - x0)) / length <= TOLERANCE:
            t = ((x - x0) * ex + (y - y0) * ey) / (length * length)
            if -1e-12 <= t <= 1 + 1e-12:
                return True
        if (y0 > y) != (y1 > y):
            cross_x = x0 + (y - y0) * ex / ey
            if x < cross_x:
                inside = not inside
    return inside
