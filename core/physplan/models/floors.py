"""Cost floors: lower bounds on what an action will cost, known before it is played.

A best-first search (docs/performance.md) prices the actions of a plan that
have not been played yet by their *floors*. The motion planner, which knows
how it plays an action (at which nominal speed and control period), gives them
through the optional protocol :class:`~physplan.plugin.protocols.CostFloors`:
for one action and what is known of its start (:class:`StartEstimate`) it
returns a lower bound on each cost term its kind measures and what is known of
the state after it (:class:`Floor`). The core chains them along a plan.

An estimate is *sound* when the true start state is one it allows; a floor is
*admissible* when no outcome from any state the estimate allows measures a
term below it. The core checks both on every action it plays: a measured term
below its floor, or an end state outside the end estimate, is a floor
violation and the search's verdict is then not proven.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

__all__ = ["Floor", "StartEstimate", "polygon_distance", "region_distance"]

Point = tuple[float, float]
ConvexSet = tuple[Point, ...]
"""A convex polygon, its vertices in order [m]."""


@dataclass(frozen=True)
class StartEstimate:
    """What is known of the state an action starts from.

    :param state: the last exactly known world state vector (SI units).
    :param exact: the action starts from exactly ``state``.
    :param robot: when not exact: convex polygons [m], one of which contains the robot's centre;
        empty: the robot may be anywhere.
    :param moved: movable objects whose pose may differ from ``state``; None: every object.
    """

    state: tuple[float, ...]
    exact: bool = True
    robot: tuple[ConvexSet, ...] = ()
    moved: frozenset[str] | None = field(default_factory=frozenset)

    def knows_pose(self, name: str) -> bool:
        """Whether object ``name`` is still where ``state`` has it."""
        return self.moved is not None and name not in self.moved

    def robot_distance(self, region: ConvexSet) -> float:
        """A lower bound [m] on the distance from the robot's centre to the convex polygon ``region``."""
        if self.exact:
            return polygon_distance(((self.state[0], self.state[1]),), region)
        if not self.robot:
            return 0.0
        return min(polygon_distance(place, region) for place in self.robot)

    def contains_robot(self, x: float, y: float, tolerance: float = 1e-6) -> bool:
        """Whether the robot's centre at (x, y) [m] is one this estimate allows."""
        if self.exact:
            return math.hypot(x - self.state[0], y - self.state[1]) <= tolerance
        if not self.robot:
            return True
        return any(polygon_distance(((x, y),), place) <= tolerance for place in self.robot)


@dataclass(frozen=True)
class Floor:
    """The floor of one action: a lower bound on each cost term, and what is known of the state after it.

    :param terms: term name → lower bound (in the term's unit); a term not named has floor 0.
    :param end: what is known of the state the action ends in (the next action's start).
    :param costly: the planner expects to search its whole budget on this action (it cannot track it and
        falls back to a sampling planner): a search plays such actions last, so a plan that loses anyway
        is pruned before it costs that much. Never part of a bound.
    """

    terms: Mapping[str, float]
    end: StartEstimate
    costly: bool = False


def _segment_distance(p: Point, a: Point, b: Point) -> float:
    ex, ey = b[0] - a[0], b[1] - a[1]
    length = ex * ex + ey * ey
    t = 0.0 if length <= 0 else max(0.0, min(1.0, ((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / length))
    return math.hypot(p[0] - a[0] - t * ex, p[1] - a[1] - t * ey)


def _inside(p: Point, polygon: ConvexSet) -> bool:
    """Whether ``p`` is inside (or on) the convex polygon (either orientation)."""
    if len(polygon) < 3:
        return False
    sign = 0.0
    for i, a in enumerate(polygon):
        b = polygon[(i + 1) % len(polygon)]
        cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
        if abs(cross) <= 1e-12:
            continue
        if sign == 0.0:
            sign = cross
        elif (cross > 0) != (sign > 0):
            return False
    return True


def _crosses(a: Point, b: Point, c: Point, d: Point) -> bool:
    """Whether segments ab and cd cross (touching counts)."""

    def side(p: Point, q: Point, r: Point) -> float:
        return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])

    d1, d2, d3, d4 = side(c, d, a), side(c, d, b), side(a, b, c), side(a, b, d)
    return (d1 * d2 <= 0) and (d3 * d4 <= 0) and not (d1 == d2 == 0 and d3 == d4 == 0)


def _edges(points: ConvexSet) -> list[tuple[Point, Point]]:
    if len(points) == 1:
        return [(points[0], points[0])]
    return [(points[i], points[(i + 1) % len(points)]) for i in range(len(points))]


def polygon_distance(first: ConvexSet, second: ConvexSet) -> float:
    """The distance [m] between two convex point sets (a single point, a segment or a polygon); 0 if they meet.

    Disjoint convex sets are closest at a vertex of one and an edge of the other; sets that meet either
    hold a vertex of the other or have crossing edges (two bars crossed like a plus sign).
    """
    if any(_inside(p, second) for p in first) or any(_inside(p, first) for p in second):
        return 0.0
    if len(first) > 1 and len(second) > 1:
        for a, b in _edges(first):
            if any(_crosses(a, b, c, d) for c, d in _edges(second)):
                return 0.0
    best = math.inf
    for a, b in _edges(second):
        for p in first:
            best = min(best, _segment_distance(p, a, b))
    for a, b in _edges(first):
        for p in second:
            best = min(best, _segment_distance(p, a, b))
    return best


def region_distance(estimate: StartEstimate, centre: Point, radius: float) -> float:
    """A lower bound [m] on the distance from the robot's centre to the disc of ``radius`` around ``centre``."""
    return max(0.0, estimate.robot_distance((centre,)) - radius)
