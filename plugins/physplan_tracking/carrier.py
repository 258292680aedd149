"""The body the tracker drives: the robot's disc, or the disc with what it holds, translating as one.

**The bare robot** is a disc of radius r: the visibility graph inflates every
obstacle by r plus the margin (:meth:`~physplan_tracking.shapes.ConvexPolygon.inflated`)
and shrinks the workspace by the same amount, exactly as the moves and
pushes always planned.

**The robot holding objects** (a ``place``, or any action with a grip) carries
each held object at its grip offset: the robot never turns and the grip's
joint pins the object's centre, with no floor friction or contact to turn it,
so the compound body *translates*. Its route is planned in the configuration
space of that translation: every obstacle O becomes O ⊕ (−H), the Minkowski
sum with the reflected *hull* H of the compound (the convex hull of the
robot's circumscribed 16-gon and the held footprints, relative to the
robot's centre), inflated by the margin; the workspace shrinks by H's extent
on each side. The robot's centre outside every such polygon means H, hence
the disc and every held object, is at least the margin away from every
obstacle. This is conservative three times over: the 16-gon contains the
disc, the hull contains the disc and the objects (it also fills the gap of at
most the pick's reach between them, which nothing can pass through anyway),
and the inflation circumscribes the rounded margin. It is exact for a
translation, so the only other error is how far the controller strays from
the route, which the margin and the :class:`Clearance` prediction cover.

**Clearance** is the distance from the body to the fixed obstacles and the
bounds (what a fixed-obstacle contact or leaving the workspace would break),
and for a robot holding something to the other objects too (a bump could
knock the held object out of the grip), seen from the robot's centre: the distance from the centre to an obstacle's
footprint less r for the bare disc, to O ⊕ (−H) for the compound (a point at
distance g from O ⊕ (−H) puts H exactly g from O). The controller predicts it
along each period's motion (:func:`~physplan_tracking.controller.follow`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

from physplan.models import Disc, World

from physplan_tracking.shapes import ConvexPolygon, Point, footprint
from physplan_tracking.visibility import VisibilityGraph

__all__ = ["Carrier", "Clearance"]

Rectangle = tuple[float, float, float, float]
"""(x_min, y_min, x_max, y_max) [m]."""


@dataclass(frozen=True)
class Clearance:
    """How far the driven body is from the fixed obstacles and the bounds, as a function of the robot's centre.

    :param obstacles: (polygon, offset) pairs: the body clears the polygon's obstacle by the distance from the
        robot's centre to the polygon less the offset [m].
    :param box: the rectangle the robot's centre must stay in (the bounds shrunk by the body's extent) [m].
    :param required: the clearance [m] the controller keeps along its predicted motion (half the route's margin).
    """

    obstacles: tuple[tuple[ConvexPolygon, float], ...]
    box: Rectangle
    required: float = 0.0

    def gap(self, p: Point) -> float:
        """The body's clearance [m] with its centre at ``p``: the least distance to an obstacle or to the
        bounds (≤ −offset when it overlaps an obstacle, negative out of the box)."""
        x, y = p
        x0, y0, x1, y1 = self.box
        best = min(x - x0, x1 - x, y - y0, y1 - y)
        for polygon, offset in self.obstacles:
            bx0, by0, bx1, by1 = polygon.box
            dx = max(bx0 - x, 0.0, x - bx1)
            dy = max(by0 - y, 0.0, y - by1)
            if math.hypot(dx, dy) - offset >= best:
                continue  # its bounding box is already further than the best gap
            best = min(best, polygon.distance(p) - offset)
        return best

    def keeping(self, required: float) -> Clearance:
        """The same clearance with another ``required`` value [m]."""
        return replace(self, required=required)


@dataclass(frozen=True)
class Carrier:
    """The robot's disc of ``radius`` [m], with ``hull`` — the convex hull of its 16-gon and the held objects'
    footprints, relative to its centre [m] — when it holds something (None: the bare disc)."""

    radius: float
    hull: ConvexPolygon | None = None

    @classmethod
    def of(cls, world: World, state: Sequence[float], held: Sequence[str]) -> Carrier:
        """The robot of ``world`` holding the objects ``held`` where they are in ``state``, relative to the robot."""
        radius = world.robot.shape.radius
        if not held:
            return cls(radius)
        points = list(footprint(Disc(radius=radius), 0.0, 0.0, 0.0).vertices)
        for name in held:
            o = world.object_offset(name)
            shape = world.movable[world.movable_index(name)].shape
            points += footprint(shape, state[o] - state[0], state[o + 1] - state[1], state[o + 2]).vertices
        return cls(radius, ConvexPolygon.hull(points))

    def extent(self) -> Rectangle:
        """How far the body reaches from the robot's centre: (min x, min y, max x, max y) [m]."""
        if self.hull is None:
            r = self.radius
            return (-r, -r, r, r)
        return self.hull.box

    def obstacle(self, polygon: ConvexPolygon, margin: float) -> ConvexPolygon:
        """Where the robot's centre may not be for the body to clear ``polygon`` by ``margin`` [m]."""
        if self.hull is None:
            return polygon.inflated(self.radius + margin)
        return polygon.minkowski(self.hull.reflected()).inflated(margin)

    def free_box(self, world: World, margin: float) -> Rectangle:
        """The rectangle the robot's centre must stay in for the body to be ``margin`` [m] inside the bounds
        (its middle point when the bounds are too small)."""
        b = world.bounds
        if self.hull is None:
            delta = self.radius + margin
            box = (b.x_min + delta, b.y_min + delta, b.x_max - delta, b.y_max - delta)
        else:
            x0, y0, x1, y1 = self.hull.box
            box = (b.x_min - x0 + margin, b.y_min - y0 + margin, b.x_max - x1 - margin, b.y_max - y1 - margin)
        if box[0] > box[2] or box[1] > box[3]:
            middle = ((b.x_min + b.x_max) / 2, (b.y_min + b.y_max) / 2)
            box = (*middle, *middle)
        return box

    def graph(self, world: World, state: Sequence[float], movable: Sequence[str], margin: float) -> VisibilityGraph:
        """The visibility graph for the robot's centre: the fixed obstacles and the named movable objects (at
        their poses in ``state``) as :meth:`obstacle` polygons, in :meth:`free_box`."""
        polygons = [
            self.obstacle(footprint(body.shape, body.pose.x, body.pose.y, body.pose.yaw), margin)
            for body in world.fixed
        ]
        for name in movable:
            o = world.object_offset(name)
            shape = world.movable[world.movable_index(name)].shape
            polygons.append(self.obstacle(footprint(shape, state[o], state[o + 1], state[o + 2]), margin))
        return VisibilityGraph(polygons, self.free_box(world, margin))

    def clearance(
        self, world: World, required: float, state: Sequence[float] | None = None, objects: Sequence[str] = ()
    ) -> Clearance:
        """The body's :class:`Clearance` from the fixed obstacles and the bounds, and — for a robot holding
        something — from the named ``objects`` at their poses in ``state`` (a bump could knock what it holds
        out of the grip; the bare robot may touch objects, which frozen only stop it)."""
        walls = [footprint(body.shape, body.pose.x, body.pose.y, body.pose.yaw) for body in world.fixed]
        b = world.bounds
        x0, y0, x1, y1 = self.extent()
        box = (b.x_min - x0, b.y_min - y0, b.x_max - x1, b.y_max - y1)
        if self.hull is None:
            return Clearance(tuple((wall, self.radius) for wall in walls), box, required)
        if state is not None:
            for name in objects:
                o = world.object_offset(name)
                shape = world.movable[world.movable_index(name)].shape
                walls.append(footprint(shape, state[o], state[o + 1], state[o + 2]))
        reflected = self.hull.reflected()
        return Clearance(tuple((wall.minkowski(reflected), 0.0) for wall in walls), box, required)
