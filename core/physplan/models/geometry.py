"""Planar geometry: poses and shapes, in metres and radians, and the distances and overlaps of footprints.

The footprint functions (:class:`ConvexShape`, :func:`penetration_depth`,
:func:`point_polygon_distance`...) are pure Python, shared by the motion
planners' validity tests and the action kinds' goal tests. Every footprint is
treated as a convex polygon in world coordinates [m]: boxes and discs are
convex; a :class:`Polygon` is replaced by its convex hull (an
over-approximation, on the safe side for walls).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Annotated, Literal

from pydantic import Field, model_validator

from physplan.models._base import Finite, FrozenModel

__all__ = [
    "Box",
    "ConvexShape",
    "Disc",
    "Polygon",
    "Pose2D",
    "Shape",
    "bounding_radius",
    "convex_hull",
    "convex_pieces",
    "disc_polygon_clearance",
    "footprint",
    "is_convex",
    "mean_radius",
    "penetration_depth",
    "point_polygon_distance",
    "shape_at",
]


class Pose2D(FrozenModel):
    """A position and heading in the world's horizontal plane."""

    x: Finite = Field(description="x position [m]")
    y: Finite = Field(description="y position [m]")
    yaw: Finite = Field(0.0, description="heading about the vertical axis [rad]")


class Box(FrozenModel):
    """A rectangular cuboid centred on its pose."""

    kind: Literal["box"] = "box"
    size_x: Finite = Field(gt=0, description="extent along the body's x axis [m]")
    size_y: Finite = Field(gt=0, description="extent along the body's y axis [m]")
    size_z: Finite = Field(0.5, gt=0, description="height [m]")


class Disc(FrozenModel):
    """A vertical cylinder (a disc seen from above) centred on its pose."""

    kind: Literal["disc"] = "disc"
    radius: Finite = Field(gt=0, description="radius [m]")
    height: Finite = Field(0.5, gt=0, description="height [m]")


class Polygon(FrozenModel):
    """A simple polygon in body coordinates, counter-clockwise or clockwise."""

    kind: Literal["polygon"] = "polygon"
    points: tuple[tuple[Finite, Finite], ...] = Field(min_length=3, description="vertices (x, y) [m] in body frame")
    height: Finite = Field(0.5, gt=0, description="height [m]")

    @model_validator(mode="after")
    def _non_degenerate(self) -> Polygon:
        area = 0.0
        pts = self.points
        for (x0, y0), (x1, y1) in zip(pts, pts[1:] + pts[:1], strict=True):
            area += x0 * y1 - x1 * y0
        if abs(area) < 1e-12:
            raise ValueError(f"polygon has zero area (points {pts!r} [m])")
        return self


Shape = Annotated[Box | Disc | Polygon, Field(discriminator="kind")]
"""Any shape a body or region may have."""


def footprint(shape: Box | Disc | Polygon, pose: Pose2D, *, segments: int = 16) -> tuple[tuple[float, float], ...]:
    """The shape's outline in world coordinates, as polygon vertices [m].

    A disc is approximated by a regular polygon with ``segments`` corners.
    """
    if isinstance(shape, Box):
        hx, hy = shape.size_x / 2, shape.size_y / 2
        local = [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
    elif isinstance(shape, Disc):
        local = [
            (shape.radius * math.cos(2 * math.pi * i / segments), shape.radius * math.sin(2 * math.pi * i / segments))
            for i in range(segments)
        ]
    else:
        local = list(shape.points)
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    return tuple((pose.x + c * px - s * py, pose.y + s * px + c * py) for px, py in local)


def bounding_radius(shape: Box | Disc | Polygon) -> float:
    """The radius [m] of the smallest disc about the shape's own origin that holds it."""
    if isinstance(shape, Box):
        return math.hypot(shape.size_x, shape.size_y) / 2
    if isinstance(shape, Disc):
        return shape.radius
    return max(math.hypot(x, y) for x, y in shape.points)


def mean_radius(shape: Box | Disc) -> float:
    """Mean distance [m] of a footprint's points from its centre (uniform floor pressure).

    The floor's friction torque on an object turning in place is μ·m·g times this.
    """
    if isinstance(shape, Disc):
        return 2.0 * shape.radius / 3.0
    p, q = shape.size_x / 2.0, shape.size_y / 2.0
    d = math.hypot(p, q)
    return (d + p * p / (2 * q) * math.log((q + d) / p) + q * q / (2 * p) * math.log((p + d) / q)) / 3.0


def is_convex(points: Sequence[tuple[float, float]]) -> bool:
    """Whether the polygon through ``points`` (either orientation) is convex; collinear corners allowed."""
    sign = 0.0
    n = len(points)
    for k in range(n):
        (x0, y0), (x1, y1), (x2, y2) = points[k], points[(k + 1) % n], points[(k + 2) % n]
        cross = (x1 - x0) * (y2 - y1) - (y1 - y0) * (x2 - x1)
        if abs(cross) < 1e-15:
            continue
        if sign == 0.0:
            sign = cross
        elif sign * cross < 0:
            return False
    return True


def convex_pieces(points: Sequence[tuple[float, float]]) -> list[list[tuple[float, float]]]:
    """Split a simple polygon into convex pieces: itself if convex, else ear-clipped triangles.

    Physics engines take convex shapes only; concave fixed obstacles go through this.

    :raises ValueError: if the polygon is not simple (its edges cross).
    """
    pts: list[tuple[float, float]] = [(float(x), float(y)) for x, y in points]
    if is_convex(pts):
        return [pts]
    signed = sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(pts, [*pts[1:], pts[0]], strict=True))
    if signed < 0:
        pts.reverse()
    idx = list(range(len(pts)))
    triangles: list[list[tuple[float, float]]] = []

    def cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    not_simple = "polygon is not simple, cannot split it into convex pieces"
    guard = 0
    while len(idx) > 3:
        guard += 1
        if guard > 10 * len(pts) ** 2:
            raise ValueError(not_simple)
        for k in range(len(idx)):
            i0, i1, i2 = idx[k - 1], idx[k], idx[(k + 1) % len(idx)]
            a, b, c = pts[i0], pts[i1], pts[i2]
            if cross(a, b, c) <= 1e-15:
                continue
            if any(
                cross(a, b, pts[j]) >= 0 and cross(b, c, pts[j]) >= 0 and cross(c, a, pts[j]) >= 0
                for j in idx
                if j not in (i0, i1, i2)
            ):
                continue
            triangles.append([a, b, c])
            del idx[k]
            break
        else:
            raise ValueError(not_simple)
    triangles.append([pts[i] for i in idx])
    return triangles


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
