"""Shortest paths of a disc robot among convex obstacles: a visibility graph and Dijkstra.

The robot (a disc of radius r) becomes a point by inflating every obstacle by
``r + margin`` (:meth:`~physplan_tracking.shapes.ConvexPolygon.inflated`,
which circumscribes the rounded Minkowski sum) and shrinking the workspace
rectangle by the same amount. The shortest path among convex polygons runs
through their vertices, so the graph's nodes are the inflated vertices that
lie in free space, and two points are joined when the segment between them
crosses no inflated interior (running along an inflated edge is allowed).

Only *tangent* edges are tried: a shortest path bends at an obstacle's vertex
only by wrapping around it, so an edge that leaves a vertex with the
obstacle's two neighbouring vertices on opposite sides of it can be no part
of one, and is skipped before the (expensive) crossing test. The other
obstacles' vertices inside an obstacle are no nodes: the path never bends at
them, nor where two inflated obstacles' edges cross (those are concave
corners of the free space).

Everything is deterministic: nodes are numbered in obstacle order, then
vertex order; Dijkstra's queue orders equal distances by node number; so the
same obstacles, start and targets always give the same path, bit for bit.

A start inside an inflated obstacle (a robot that has just pushed a box
touches it, so it lies inside the box's inflation) first *escapes*: the
route begins with a straight step to the nearest free point on the boundary
of the obstacles that hold it. That first step is not checked against the
obstacles: it is at most ``margin`` plus the contact's penetration long and
leads away from the obstacle that holds the start.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence
from dataclasses import dataclass

from physplan_tracking.shapes import TOLERANCE, ConvexPolygon, Point

__all__ = ["Route", "VisibilityGraph"]


@dataclass(frozen=True)
class Route:
    """A collision-free polyline for the robot's centre.

    :param points: from the start (the robot's centre) to the target [m].
    :param length: its length [m].
    :param target: index of the target it reaches, in the targets asked for.
    """

    points: tuple[Point, ...]
    length: float
    target: int


class VisibilityGraph:
    """Obstacles already inflated by the robot's radius plus margin, and the rectangle the centre must stay in.

    :param obstacles: convex inflated obstacles [m].
    :param free_box: (x_min, y_min, x_max, y_max) [m] the robot's centre must stay inside
        (the workspace shrunk by the same inflation).
    :raises ValueError: for an empty rectangle.
    """

    def __init__(self, obstacles: Sequence[ConvexPolygon], free_box: tuple[float, float, float, float]) -> None:
        x0, y0, x1, y1 = free_box
        if not (x0 <= x1 and y0 <= y1):
            raise ValueError(f"the free rectangle {free_box!r} [m] is empty")
        self.obstacles: tuple[ConvexPolygon, ...] = tuple(obstacles)
        self.free_box = free_box
        nodes: list[Point] = []
        sides: list[tuple[Point, Point]] = []
        for polygon in self.obstacles:
            ring = polygon.vertices
            for k, vertex in enumerate(ring):
                if self.free(vertex):
                    nodes.append(vertex)
                    sides.append((ring[k - 1], ring[(k + 1) % len(ring)]))
        self.nodes: tuple[Point, ...] = tuple(nodes)
        self._neighbours: tuple[tuple[Point, Point], ...] = tuple(sides)

    # -- tests -------------------------------------------------------------

    def in_box(self, p: Point) -> bool:
        """Whether ``p`` lies in the free rectangle (within the tolerance)."""
        x0, y0, x1, y1 = self.free_box
        return x0 - TOLERANCE <= p[0] <= x1 + TOLERANCE and y0 - TOLERANCE <= p[1] <= y1 + TOLERANCE

    def free(self, p: Point) -> bool:
        """Whether the robot's centre may be at ``p``: in the rectangle, inside no inflated obstacle."""
        return self.in_box(p) and not any(polygon.strictly_contains(p) for polygon in self.obstacles)

    def visible(self, a: Point, b: Point) -> bool:
        """Whether the straight segment a–b crosses no inflated obstacle (the rectangle is convex, so
        free end points keep the whole segment inside it)."""
        return not any(polygon.crossed_by(a, b) for polygon in self.obstacles)

    def escape(self, p: Point) -> Point | None:
        """``p`` itself when free; else the nearest free point among the projections of ``p`` onto the
        edges (and the vertices) of the obstacles that hold it, each also clamped into the rectangle;
        None when there is none."""
        if self.free(p):
            return p
        x0, y0, x1, y1 = self.free_box

        def clamp(q: Point) -> Point:
            return (min(max(q[0], x0), x1), min(max(q[1], y0), y1))

        candidates: list[Point] = [clamp(p)]
        for polygon in self.obstacles:
            if not polygon.strictly_contains(p):
                continue
            for nx, ny, c in polygon.planes:
                # Onto the edge's line, a hair outside, so the point is not "strictly inside" by rounding.
                out = c - (nx * p[0] + ny * p[1]) + 10 * TOLERANCE
                candidates.append((p[0] + out * nx, p[1] + out * ny))
            candidates.extend(polygon.vertices)
        best: Point | None = None
        best_d = math.inf
        for q in candidates:
            for r in (q, clamp(q)):
                if not self.free(r):
                    continue
                d = math.hypot(r[0] - p[0], r[1] - p[1])
                if d < best_d - 1e-12:
                    best, best_d = r, d
        return best

    def _tangent(self, node: int, towards: Point) -> bool:
        """Whether the line from graph node ``node`` (0-based in :attr:`nodes`) to ``towards`` leaves both
        of its obstacle's neighbouring vertices on one side (or on the line)."""
        x, y = self.nodes[node]
        (ax, ay), (bx, by) = self._neighbours[node]
        wx, wy = towards[0] - x, towards[1] - y
        first = wx * (ay - y) - wy * (ax - x)
        second = wx * (by - y) - wy * (bx - x)
        scale = math.hypot(wx, wy) * TOLERANCE
        return not ((first > scale and second < -scale) or (first < -scale and second > scale))

    # -- search ------------------------------------------------------------

    def routes(self, start: Point, targets: Sequence[Point]) -> list[Route | None]:
        """The shortest route from ``start`` to each of ``targets`` (None where a target is not free or
        cannot be reached)."""
        return self._search(start, targets, first_only=False)

    def route(self, start: Point, targets: Sequence[Point]) -> Route | None:
        """The shortest route from ``start`` to the nearest reachable of ``targets``; None when none is."""
        found = [r for r in self._search(start, targets, first_only=True) if r is not None]
        return min(found, key=lambda r: (r.length, r.target)) if found else None

    def _search(self, start: Point, targets: Sequence[Point], *, first_only: bool) -> list[Route | None]:
        result: list[Route | None] = [None] * len(targets)
        origin = self.escape(start)
        if origin is None:
            return result
        lead: tuple[Point, ...] = (start,) if origin == start else (start, origin)
        lead_length = math.hypot(origin[0] - start[0], origin[1] - start[1])
        points: list[Point] = [origin, *self.nodes]
        first_target = len(points)
        target_of: dict[int, int] = {}
        for k, target in enumerate(targets):
            if self.free(target):
                target_of[len(points)] = k
                points.append(target)
        if not target_of:
            return result
        count = len(points)
        node_count = len(self.nodes)  # points[1 : node_count + 1] are the graph's nodes
        dist = [math.inf] * count
        previous = [-1] * count
        done = [False] * count
        dist[0] = 0.0
        queue: list[tuple[float, int]] = [(0.0, 0)]
        remaining = len(target_of)
        while queue:
            d, u = heapq.heappop(queue)
            if done[u]:
                continue
            done[u] = True
            if u >= first_target:
                k = target_of[u]
                path = [u]
                while previous[path[-1]] != -1:
                    path.append(previous[path[-1]])
                chain = tuple(points[i] for i in reversed(path))
                result[k] = Route(points=lead + chain[1:], length=lead_length + d, target=k)
                remaining -= 1
                if first_only or remaining == 0:
                    break
                continue  # a target ends a route: it is no waypoint
            pu = points[u]
            for v in range(1, count):
                if done[v]:
                    continue
                pv = points[v]
                nd = d + math.hypot(pv[0] - pu[0], pv[1] - pu[1])
                if nd >= dist[v] - 1e-12:
                    continue
                if 1 <= u <= node_count and not self._tangent(u - 1, pv):
                    continue
                if 1 <= v <= node_count and not self._tangent(v - 1, pu):
                    continue
                if self.visible(pu, pv):
                    dist[v] = nd
                    previous[v] = u
                    heapq.heappush(queue, (nd, v))
        return result
