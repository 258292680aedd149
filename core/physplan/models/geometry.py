"""Planar geometry: poses and shapes, in metres and radians."""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field, model_validator

from physplan.models._base import Finite, FrozenModel

__all__ = ["Box", "Disc", "Polygon", "Pose2D", "Shape", "footprint"]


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
