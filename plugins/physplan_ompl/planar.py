"""Planar geometry the motion planner needs: footprints, distances, overlaps.

Pure Python (no OMPL) so the goal and validity tests can be checked on their
own. Every footprint is treated as a convex polygon in world coordinates
[m]: boxes and discs are convex; a :class:`~physplan.Polygon` is replaced by
its convex hull (documented over-approximation, on the safe side for walls).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from physplan.models import Box, Disc, Polygon, Pose2D, footprint

__all__ = [
    "ConvexShape",
    "convex_hull",
    "disc_polygon_clearance",
    "penetration_depth",
    "point_polygon_distance",
    "shape_at",
]

Point = tuple[float, float]


def convex_hull(points: Sequence[Point]) -> tuple[Point, ...]:
    """The convex hull of ``points``, counter-clockwise (monotone chain)."""
    pts = sorted(set(points))
    if len(pts) <= 2:
        return tuple(pts)

    def cross(o: Point, a: Point, b: Point) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[Point] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[Point] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return tuple(lower[:-1] + upper[:-1])


class ConvexShape:
    """A body footprint that can be placed anywhere: a disc or a convex polygon.

    :param shape: the model shape (a polygon is replaced by its convex hull).
    """

    def __init__(self, shape: Box | Disc | Polygon) -> None:
        self.radius: float | None = shape.radius if isinstance(shape, Disc) else None
        origin = Pose2D(x=0.0, y=0.0, yaw=0.0)
        self.local: tuple[Point, ...] = convex_hull(footprint(shape, origin))
        self.bounding_radius: float = max(math.hypot(x, y) for x, y in self.local)
        if self.radius is not None:
            self.bounding_radius = self.radius

    def placed(self, x: float, y: float, yaw: float) -> tuple[Point, ...]:
        """The polygon's vertices in world coordinates for pose (x [m], y [m], yaw [rad])."""
        c, s = math.cos(yaw), math.sin(yaw)
        return tuple((x + c * px - s * py, y + s * px + c * py) for px, py in self.local)


def shape_at(shape: Box | Disc | Polygon, pose: Pose2D) -> tuple[Point, ...]:
    """The convex footprint of ``shape`` at ``pose`` (world coordinates [m])."""
    return ConvexShape(shape).placed(pose.x, pose.y, pose.yaw)


def point_polygon_distance(x: float, y: float, polygon: Sequence[Point]) -> float:
    """Distance [m] from (x, y) to a convex polygon; 0 inside or on the boundary."""
    inside = True
    best = math.inf
    n = len(polygon)
    area = 0.0
    for i in range(n):
        x0, y0 = polygon[i]
        x1, y1 = polygon[(i + 1) % n]
        area += x0 * y1 - x1 * y0
    orientation = 1.0 if area >= 0 else -1.0
    for i in range(n):
        x0, y0 = polygon[i]
        x1, y1 = polygon[(i + 1) % n]
        ex, ey = x1 - x0, y1 - y0
        if orientation * (ex * (y - y0) - ey * (x - x0)) < 0:
            inside = False
        length2 = ex * ex + ey * ey
        t = 0.0 if length2 == 0 else max(0.0, min(1.0, ((x - x0) * ex + (y - y0) * ey) / length2))
        best = min(best, math.hypot(x - (x0 + t * ex), y - (y0 + t * ey)))
    return 0.0 if inside else best


def _axes(polygon: Sequence[Point]) -> list[Point]:
    axes = []
    n = len(polygon)
    for i in range(n):
        x0, y0 = polygon[i]
        x1, y1 = polygon[(i + 1) % n]
        nx, ny = y0 - y1, x1 - x0
        norm = math.hypot(nx, ny)
        if norm > 0:
            axes.append((nx / norm, ny / norm))
    return axes


def penetration_depth(a: Sequence[Point], b: Sequence[Point]) -> float:
    """How far [m] convex polygon ``a`` must still travel to stop overlapping ``b``.

    The minimum translation distance of the separating-axis test: 0 when the
    polygons are apart or only touch, positive while their interiors overlap.
    """
    depth = math.inf
    for ax, ay in _axes(a) + _axes(b):
        a_proj = [ax * x + ay * y for x, y in a]
        b_proj = [ax * x + ay * y for x, y in b]
        overlap = min(max(a_proj) - min(b_proj), max(b_proj) - min(a_proj))
        if overlap <= 0:
            return 0.0
        depth = min(depth, overlap)
    return depth


def disc_polygon_clearance(x: float, y: float, radius: float, polygon: Sequence[Point]) -> float:
    """Gap [m] between a disc and a convex polygon; negative when they overlap."""
    return point_polygon_distance(x, y, polygon) - radius
