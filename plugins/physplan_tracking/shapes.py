"""Planar convex geometry for the tracker: footprints, inflation, containment, crossings, sweeps.

Every polygon here is convex and counter-clockwise, in world coordinates [m].
A box or a polygon footprint is its convex hull; a disc *obstacle* is the
regular polygon circumscribed about it (it contains the disc, so a path clear
of the polygon is clear of the disc). Comparisons take a tolerance
:data:`TOLERANCE` so that touching — a path along an inflated edge, a target
on an inflated boundary — counts as clear, and rounding does not decide.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from physplan.models import Box, Disc, Polygon

__all__ = [
    "TOLERANCE",
    "ConvexPolygon",
    "Point",
    "convex_hull",
    "footprint",
    "overlap",
]

Point = tuple[float, float]

TOLERANCE = 1e-7
"""Distances [m] below this are rounding: a point this close to an edge is on it."""

_DISC_SIDES = 16
"""Sides of the polygon that stands for a disc."""


def convex_hull(points: Sequence[Point]) -> tuple[Point, ...]:
    """The convex hull of ``points``, counter-clockwise, without collinear vertices.

    Andrew's monotone chain over the sorted points; fewer than three distinct
    points give themselves back (sorted).
    """
    pts = sorted(set(points))
    if len(pts) < 3:
        return tuple(pts)

    def turn(o: Point, a: Point, b: Point) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    def chain(ordered: Sequence[Point]) -> list[Point]:
        out: list[Point] = []
        for p in ordered:
            while len(out) >= 2 and turn(out[-2], out[-1], p) <= 0:
                out.pop()
            out.append(p)
        return out

    lower = chain(pts)
    upper = chain(pts[::-1])
    return tuple(lower[:-1] + upper[:-1])


class ConvexPolygon:
    """A convex polygon with its edges' half-planes, for fast tests.

    :param vertices: counter-clockwise vertices [m] (at least three, not collinear).
    :raises ValueError: for fewer than three vertices or a clockwise or degenerate outline.
    """

    __slots__ = ("box", "planes", "vertices")

    def __init__(self, vertices: Sequence[Point]) -> None:
        if len(vertices) < 3:
            raise ValueError(f"a convex polygon needs three vertices, got {len(vertices)}")
        area = 0.0
        n = len(vertices)
        for i in range(n):
            (x0, y0), (x1, y1) = vertices[i], vertices[(i + 1) % n]
            area += x0 * y1 - x1 * y0
        if not area > 0:
            raise ValueError(f"polygon is clockwise or degenerate (twice its signed area is {area:.3g} m²)")
        self.vertices: tuple[Point, ...] = tuple((float(x), float(y)) for x, y in vertices)
        planes: list[tuple[float, float, float]] = []
        for i in range(n):
            (x0, y0), (x1, y1) = self.vertices[i], self.vertices[(i + 1) % n]
            ex, ey = x1 - x0, y1 - y0
            length = math.hypot(ex, ey)
            if length <= 0:
                continue
            nx, ny = ey / length, -ex / length  # outward normal of a counter-clockwise edge
            planes.append((nx, ny, nx * x0 + ny * y0))
        self.planes: tuple[tuple[float, float, float], ...] = tuple(planes)
        xs = [p[0] for p in self.vertices]
        ys = [p[1] for p in self.vertices]
        self.box = (min(xs), min(ys), max(xs), max(ys))

    @classmethod
    def hull(cls, points: Sequence[Point]) -> ConvexPolygon:
        """The convex hull of ``points`` as a polygon. :raises ValueError: if they span no area."""
        return cls(convex_hull(points))

    def contains(self, p: Point, tol: float = TOLERANCE) -> bool:
        """Whether ``p`` lies inside or on the boundary (within ``tol`` [m])."""
        x, y = p
        return all(nx * x + ny * y - c <= tol for nx, ny, c in self.planes)

    def strictly_contains(self, p: Point, tol: float = TOLERANCE) -> bool:
        """Whether ``p`` lies inside by more than ``tol`` [m] (a point on the boundary does not)."""
        x, y = p
        return all(nx * x + ny * y - c < -tol for nx, ny, c in self.planes)

    def depth(self, p: Point) -> float:
        """How far [m] ``p`` lies inside (positive) or outside (negative) the nearest edge line."""
        x, y = p
        return -max(nx * x + ny * y - c for nx, ny, c in self.planes)

    def crossed_by(self, a: Point, b: Point, tol: float = TOLERANCE) -> bool:
        """Whether segment ``a``–``b`` passes through the interior (shrunk by ``tol``); touching does not count.

        Cyrus–Beck clipping of the segment against the edges' half-planes.
        """
        x0, y0, x1, y1 = self.box
        if max(a[0], b[0]) < x0 or min(a[0], b[0]) > x1 or max(a[1], b[1]) < y0 or min(a[1], b[1]) > y1:
            return False
        dx, dy = b[0] - a[0], b[1] - a[1]
        enter, leave = 0.0, 1.0
        for nx, ny, c in self.planes:
            num = nx * a[0] + ny * a[1] - (c - tol)
            den = nx * dx + ny * dy
            if abs(den) < 1e-15:
                if num >= 0:
                    return False
                continue
            t = -num / den
            if den < 0:
                enter = max(enter, t)
            else:
                leave = min(leave, t)
            if enter >= leave:
                return False
        return leave - enter > 1e-12

    def ray_interval(self, origin: Point, direction: Point) -> tuple[float, float] | None:
        """The open interval of t [m per unit of ``direction``] for which ``origin + t·direction`` is strictly
        inside, over the whole line (t may be negative); None when the line misses the interior."""
        enter, leave = -math.inf, math.inf
        for nx, ny, c in self.planes:
            num = nx * origin[0] + ny * origin[1] - c
            den = nx * direction[0] + ny * direction[1]
            if abs(den) < 1e-15:
                if num >= -TOLERANCE:
                    return None
                continue
            t = -num / den
            if den < 0:
                enter = max(enter, t)
            else:
                leave = min(leave, t)
        if leave - enter <= TOLERANCE:
            return None
        return enter, leave

    def closest_point(self, p: Point) -> Point:
        """The point of the polygon (boundary or interior) nearest to ``p``."""
        if self.contains(p, 0.0):
            return p
        best = p
        best_d = math.inf
        n = len(self.vertices)
        for i in range(n):
            (ax, ay), (bx, by) = self.vertices[i], self.vertices[(i + 1) % n]
            ex, ey = bx - ax, by - ay
            length2 = ex * ex + ey * ey
            t = 0.0 if length2 == 0 else max(0.0, min(1.0, ((p[0] - ax) * ex + (p[1] - ay) * ey) / length2))
            q = (ax + t * ex, ay + t * ey)
            d = math.hypot(p[0] - q[0], p[1] - q[1])
            if d < best_d:
                best, best_d = q, d
        return best

    def distance(self, p: Point) -> float:
        """Distance [m] from ``p`` to the polygon; 0 inside."""
        q = self.closest_point(p)
        return math.hypot(p[0] - q[0], p[1] - q[1])

    def inflated(self, delta: float, max_turn: float = math.pi / 4) -> ConvexPolygon:
        """A convex polygon containing every point within ``delta`` [m] of this one.

        Edges move out by ``delta``; each corner's arc is replaced by tangent
        segments turning at most ``max_turn`` [rad] each, so the polygon
        circumscribes the rounded Minkowski sum (a 90° corner gets two
        vertices, 1.08·delta from it). ``delta`` = 0 gives the polygon itself.
        """
        if delta <= 0:
            return self
        normals = [(nx, ny) for nx, ny, _ in self.planes]
        # planes[i] belongs to the edge from vertex i to vertex i+1, so corner i lies between edges i-1 and i.
        points: list[Point] = []
        n = len(normals)
        for i in range(n):
            vx, vy = self.vertices[i]
            ax = math.atan2(normals[i - 1][1], normals[i - 1][0])
            turn = (math.atan2(normals[i][1], normals[i][0]) - ax) % (2 * math.pi)
            pieces = max(1, math.ceil(turn / max_turn - 1e-9))
            step = turn / pieces
            reach = delta / math.cos(step / 2)
            for k in range(pieces):
                angle = ax + (k + 0.5) * step
                points.append((vx + reach * math.cos(angle), vy + reach * math.sin(angle)))
        return ConvexPolygon.hull(points)

    def inset(self, depth: float) -> ConvexPolygon | Point | None:
        """The points at least ``depth`` [m] inside: a polygon, a single point when that is all there is
        (a square as wide as ``2·depth``), or None when nothing is that deep."""
        if depth <= 0:
            return self
        return _clipped(list(self.vertices), [(nx, ny, c - depth) for nx, ny, c in self.planes])

    def eroded(self, body: ConvexPolygon) -> ConvexPolygon | Point | None:
        """The translations t [m] for which ``body`` moved by t lies inside this polygon (boundary included):
        a polygon, a single point when that is all there is, or None when ``body`` fits nowhere.

        ``body + t`` lies inside exactly when, for every edge's half-plane n·p ≤ c,
        n·t ≤ c − max over ``body`` of n·b: the same half-planes, each moved in
        by ``body``'s support along its normal. ``body`` need not contain the
        origin (a held object beside the robot's centre), so the result need not
        lie inside this polygon: the clipping starts from a rectangle that holds it.
        """
        x0, y0, x1, y1 = self.box
        bx0, by0, bx1, by1 = body.box
        start: list[Point] = [(x0 - bx1 - 1, y0 - by1 - 1), (x1 - bx0 + 1, y0 - by1 - 1)]
        start += [(x1 - bx0 + 1, y1 - by0 + 1), (x0 - bx1 - 1, y1 - by0 + 1)]
        return _clipped(start, [(nx, ny, c - body.support((nx, ny))) for nx, ny, c in self.planes])

    def minkowski(self, other: ConvexPolygon) -> ConvexPolygon:
        """Every sum p + q of a point p of this polygon and a point q of ``other`` (convex: the hull of the
        vertices' sums) [m]."""
        return ConvexPolygon.hull([(x + u, y + v) for x, y in self.vertices for u, v in other.vertices])

    def reflected(self) -> ConvexPolygon:
        """This polygon turned by 180° about the origin: −p for every point p [m]."""
        return ConvexPolygon([(-x, -y) for x, y in self.vertices])

    def translated(self, dx: float, dy: float) -> ConvexPolygon:
        """This polygon moved by (dx, dy) [m]."""
        return ConvexPolygon([(x + dx, y + dy) for x, y in self.vertices])

    def swept(self, dx: float, dy: float) -> ConvexPolygon:
        """Every point this polygon covers while it translates by (dx, dy) [m] (a convex hull)."""
        return ConvexPolygon.hull([*self.vertices, *((x + dx, y + dy) for x, y in self.vertices)])

    def support(self, direction: Point) -> float:
        """max over the polygon of ``p · direction`` [m for a unit direction]."""
        return max(x * direction[0] + y * direction[1] for x, y in self.vertices)

    def centroid(self) -> Point:
        """The mean of the vertices [m] (inside, as the polygon is convex)."""
        n = len(self.vertices)
        return (sum(p[0] for p in self.vertices) / n, sum(p[1] for p in self.vertices) / n)


_ON_PLANE = 1e-12
"""How near a plane [m] a point counts as on it when clipping (rounding errors of metre-scale sums)."""


def _clipped(region: list[Point], planes: Sequence[tuple[float, float, float]]) -> ConvexPolygon | Point | None:
    """The convex ``region`` clipped by the half-planes n·p ≤ c: a polygon, a point, or None when empty.

    A point within :data:`_ON_PLANE` of a plane counts as on it, so an exact fit (a body as wide as the
    region, whose opposite planes then cross by a rounding error) is the point it is, not nothing.
    """
    for nx, ny, limit in planes:
        clipped: list[Point] = []
        m = len(region)
        for i in range(m):
            p, q = region[i], region[(i + 1) % m]
            fp, fq = nx * p[0] + ny * p[1] - limit, nx * q[0] + ny * q[1] - limit
            if abs(fp) <= _ON_PLANE:
                fp = 0.0
            if abs(fq) <= _ON_PLANE:
                fq = 0.0
            if fp <= 0:
                clipped.append(p)
            if (fp < 0 < fq) or (fq < 0 < fp):
                t = fp / (fp - fq)
                clipped.append((p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])))
        region = clipped
        if not region:
            return None
    hull = convex_hull(region)
    if len(hull) >= 3:
        try:
            return ConvexPolygon(hull)
        except ValueError:
            pass
    xs = [p[0] for p in region]
    ys = [p[1] for p in region]
    return (sum(xs) / len(xs), sum(ys) / len(ys))


def overlap(a: ConvexPolygon, b: ConvexPolygon, tol: float = TOLERANCE) -> bool:
    """Whether two convex polygons share interior deeper than ``tol`` [m] (separating-axis test)."""
    if a.box[2] < b.box[0] or b.box[2] < a.box[0] or a.box[3] < b.box[1] or b.box[3] < a.box[1]:
        return False
    for nx, ny, _ in a.planes + b.planes:
        pa = [nx * x + ny * y for x, y in a.vertices]
        pb = [nx * x + ny * y for x, y in b.vertices]
        if min(max(pa) - min(pb), max(pb) - min(pa)) <= tol:
            return False
    return True


def footprint(shape: Box | Disc | Polygon, x: float, y: float, yaw: float) -> ConvexPolygon:
    """The convex footprint [m] of ``shape`` at pose (x [m], y [m], yaw [rad]).

    A disc gives the regular polygon circumscribed about it; a polygon its convex hull.
    """
    if isinstance(shape, Box):
        hx, hy = shape.size_x / 2, shape.size_y / 2
        local: list[Point] = [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
    elif isinstance(shape, Disc):
        reach = shape.radius / math.cos(math.pi / _DISC_SIDES)
        local = [
            (
                reach * math.cos(2 * math.pi * (k + 0.5) / _DISC_SIDES),
                reach * math.sin(2 * math.pi * (k + 0.5) / _DISC_SIDES),
            )
            for k in range(_DISC_SIDES)
        ]
    else:
        local = list(shape.points)
    c, s = math.cos(yaw), math.sin(yaw)
    return ConvexPolygon.hull([(x + c * px - s * py, y + s * px + c * py) for px, py in local])
