"""Overlap tests between footprints (convex polygons), for model checks and In(obj, region) facts."""

from __future__ import annotations

from physplan.models import Pose2D, footprint

__all__ = ["outline", "penetration"]

Polygon = tuple[tuple[float, float], ...]


def outline(shape: object, pose: Pose2D) -> Polygon:
    """The footprint of a shape at a pose, as convex polygon vertices [m] (discs: 32 corners)."""
    return footprint(shape, pose, segments=32)  # type: ignore[arg-type]


def _axes(poly: Polygon) -> list[tuple[float, float]]:
    axes = []
    for (x0, y0), (x1, y1) in zip(poly, poly[1:] + poly[:1], strict=True):
        nx, ny = y1 - y0, x0 - x1
        length = (nx * nx + ny * ny) ** 0.5
        if length > 0:
            axes.append((nx / length, ny / length))
    return axes


def penetration(a: Polygon, b: Polygon) -> float:
    """How deep two convex polygons overlap [m]: the smallest projected overlap over the separating axes.

    Zero or negative means they do not overlap (negative: the gap along the best separating axis).
    """
    depth = float("inf")
    for ax, ay in _axes(a) + _axes(b):
        pa = [x * ax + y * ay for x, y in a]
        pb = [x * ax + y * ay for x, y in b]
        overlap = min(max(pa), max(pb)) - max(min(pa), min(pb))
        depth = min(depth, overlap)
    return depth
