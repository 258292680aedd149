"""What rests on what, from poses and mesh bounds: the geometry behind start facts and goal checks.

Pure functions of 4×4 poses (world frame, metres) and each body's
:class:`BodyGeometry`. A body *rests on* a support when all of these hold:

* **placement height** — its origin, in the support's frame, is within
  ``height`` of one of the support's placement regions (``<sssp>``) along z;
  the benchmark places every object by its origin (a disc's origin is its
  bottom, and sits at the peg's origin although the peg is inside its socket);
* **placement in x, y** — its origin is within ``centre`` of a point region
  (a peg, the top of a block or disc: the object must be centred), or inside an
  area region (a tray, a table) widened by ``margin``;
* **over the support** — its centre of mass, seen from above, is over the
  support's footprint (the bounding box of its mesh) widened by ``margin``:
  the support carries it;
* **upright** — if it has stable orientations (``<sop>``), its orientation
  relative to the support is one of them within ``tilt``;
* **at rest** — if velocities are given, it moves slower than ``speed`` and turns
  slower than ``spin``.

A body with no placement region supports nothing (the benchmark's ceiling,
arena and discs without ``<sssp>``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
import numpy.typing as npt
from physplan.models import FrozenModel
from pydantic import Field

from physplan_tamp.meshes import MeshInfo
from physplan_tamp.scene import PlacementRegion, StableOrientation, TampScene, Vector3

__all__ = [
    "BodyGeometry",
    "Contact",
    "ContactTolerances",
    "Velocity",
    "body_geometries",
    "footprint",
    "may_carry",
    "pose_matrix",
    "rests_on",
    "scene_poses",
    "tilt",
    "world_box",
]

Pose = npt.ArrayLike
"""A 4×4 homogeneous transform (rotation, translation [m]): a numpy array or nested sequences."""


class ContactTolerances(FrozenModel):
    """How far a pose may be from the ideal placement and still count as resting there."""

    height: float = Field(
        0.015,
        gt=0,
        description="|origin height − placement height| allowed [m]; the benchmark's start poses are up to 10 mm off",
    )
    centre: float = Field(0.02, gt=0, description="distance of the origin from a point region, seen from above [m]")
    margin: float = Field(0.005, ge=0, description="widening of area regions and support footprints [m]")
    tilt: float = Field(0.1, gt=0, le=math.pi, description="angle from the nearest stable orientation [rad]")
    speed: float = Field(0.01, gt=0, description="largest linear speed of a body at rest [m/s]")
    spin: float = Field(0.1, gt=0, description="largest angular speed of a body at rest [rad/s]")


class Velocity(FrozenModel):
    """How fast a body moves, to tell whether it is at rest."""

    linear: float = Field(ge=0, description="speed of its origin [m/s]")
    angular: float = Field(0, ge=0, description="angular speed [rad/s]")


class BodyGeometry(FrozenModel):
    """What the contact tests need of a body: its mesh bounds and the benchmark's placement data."""

    name: str = Field(description="body name in the scene")
    moveable: bool = Field(description="whether the robot may move it")
    bounds_min: Vector3 = Field(description="mesh bounding box, lower corner, body frame [m]")
    bounds_max: Vector3 = Field(description="mesh bounding box, upper corner, body frame [m]")
    mass_centre: Vector3 = Field(description="centre of mass (surface centroid if the mesh is open), body frame [m]")
    regions: tuple[PlacementRegion, ...] = Field((), description="where objects may be placed on it")
    stable_orientations: tuple[StableOrientation, ...] = Field((), description="its stable orientations")

    @property
    def footprint_size(self) -> float:
        """The larger of its bounding box's x and y extents [m]: how wide it is seen from above."""
        return max(self.bounds_max[0] - self.bounds_min[0], self.bounds_max[1] - self.bounds_min[1])

    @property
    def height(self) -> float:
        """Its bounding box's z extent [m]."""
        return self.bounds_max[2] - self.bounds_min[2]


class Contact(FrozenModel):
    """The verdict of :func:`rests_on` and the measurements behind it."""

    top: str = Field(description="the body that would rest")
    support: str = Field(description="the body that would carry it")
    holds: bool = Field(description="whether top rests on support")
    height_gap: float | None = Field(
        description="origin height above the nearest placement height [m] (negative: below); None: no region"
    )
    centre_offset: float | None = Field(
        description="distance from the region seen from above [m] (0 inside an area); None: no region"
    )
    over_support: bool = Field(description="whether the centre of mass is over the support's footprint")
    tilt: float | None = Field(description="angle from the nearest stable orientation [rad]; None: no <sop>")
    point_region: bool = Field(False, description="whether the region used is a point seen from above")
    reason: str = Field(description="one sentence: why it holds or the first test that fails")


def may_carry(wide: BodyGeometry, narrow: BodyGeometry) -> bool:
    """Whether ``narrow`` may be placed on ``wide`` by size (Hanoi's ``(smaller wide narrow)``).

    True when ``narrow`` is moveable, ``wide`` has a placement region, and
    ``wide`` is fixed (a peg carries any disc) or wider than ``narrow`` seen from above.
    """
    return (
        narrow.moveable
        and narrow.name != wide.name
        and bool(wide.regions)
        and (not wide.moveable or wide.footprint_size > narrow.footprint_size)
    )


def pose_matrix(pose: Pose, what: str = "pose") -> npt.NDArray[np.float64]:
    """``pose`` as a 4×4 float array.

    :raises ValueError: if it is not 4×4 or not finite.
    """
    matrix = np.asarray(pose, dtype=float)
    if matrix.shape != (4, 4):
        raise ValueError(f"{what} must be a 4x4 matrix, got shape {matrix.shape}")
    if not np.all(np.isfinite(matrix)):
        raise ValueError(f"{what} has a number that is not finite")
    return matrix


def scene_poses(scene: TampScene) -> dict[str, npt.NDArray[np.float64]]:
    """Body name → its start pose as a 4×4 array."""
    return {o.name: o.pose_array() for o in scene.objects}


def body_geometries(scene: TampScene, meshes: Mapping[str, MeshInfo]) -> dict[str, BodyGeometry]:
    """Body name → :class:`BodyGeometry`, from the scene and its meshes (:func:`~physplan_tamp.meshes.load_meshes`).

    :raises KeyError: if ``meshes`` lacks a body of ``scene``.
    """
    return {
        o.name: BodyGeometry(
            name=o.name,
            moveable=o.moveable,
            bounds_min=meshes[o.name].bounds_min,
            bounds_max=meshes[o.name].bounds_max,
            mass_centre=meshes[o.name].mass_centre,
            regions=o.regions,
            stable_orientations=o.stable_orientations,
        )
        for o in scene.objects
    }


def world_box(body: BodyGeometry, pose: Pose) -> tuple[float, float, float, float, float, float]:
    """The world-frame axis-aligned box (xmin, ymin, zmin, xmax, ymax, zmax) [m] around the body's box at ``pose``."""
    matrix = pose_matrix(pose)
    low, high = body.bounds_min, body.bounds_max
    corners = np.array(
        [[x, y, z, 1.0] for x in (low[0], high[0]) for y in (low[1], high[1]) for z in (low[2], high[2])]
    )
    world = (corners @ matrix.T)[:, :3]
    lower, upper = world.min(axis=0), world.max(axis=0)
    return (
        float(lower[0]),
        float(lower[1]),
        float(lower[2]),
        float(upper[0]),
        float(upper[1]),
        float(upper[2]),
    )


def footprint(body: BodyGeometry, pose: Pose) -> tuple[float, float, float, float]:
    """The world-frame box (xmin, ymin, xmax, ymax) [m] covering the body's box at ``pose``, seen from above."""
    xmin, ymin, _, xmax, ymax, _ = world_box(body, pose)
    return xmin, ymin, xmax, ymax


def _axis_angle_off(rotation: npt.NDArray[np.float64], axis: npt.NDArray[np.float64]) -> float:
    moved = rotation @ axis
    return math.acos(max(-1.0, min(1.0, float(moved @ axis))))


def tilt(rotation: npt.ArrayLike, orientations: Sequence[StableOrientation]) -> float | None:
    """The angle [rad] between ``rotation`` (relative to the support) and the nearest stable orientation.

    ``rotation`` is in the family of ``(template, axis)`` when ``rotation ·
    templateᵀ`` turns about ``axis`` only; the angle is how far it tips ``axis``.
    None when there are no stable orientations.
    """
    if not orientations:
        return None
    matrix = np.asarray(rotation, dtype=float)
    return min(_axis_angle_off(matrix @ np.array(o.template).T, np.array(o.axis, dtype=float)) for o in orientations)


def _region_distance(region: PlacementRegion, point: npt.NDArray[np.float64]) -> tuple[float, float]:
    """(height gap, xy distance) of ``point`` (support frame) from ``region``."""
    low, high = np.array(region.minimum), np.array(region.maximum)
    z = float(point[2])
    gap = z - min(max(z, low[2]), high[2])
    nearest = np.clip(point[:2], low[:2], high[:2])
    return gap, float(np.linalg.norm(point[:2] - nearest))


def rests_on(
    top: BodyGeometry,
    top_pose: Pose,
    support: BodyGeometry,
    support_pose: Pose,
    *,
    tolerances: ContactTolerances | None = None,
    velocity: Velocity | None = None,
) -> Contact:
    """Whether ``top`` at ``top_pose`` rests on ``support`` at ``support_pose`` (the tests in the module docstring).

    :param velocity: the top body's velocity; None skips the at-rest test.
    :raises ValueError: for a pose that is not a finite 4×4 matrix.
    """
    limits = tolerances or ContactTolerances()
    top_matrix = pose_matrix(top_pose, f"pose of {top.name}")
    support_matrix = pose_matrix(support_pose, f"pose of {support.name}")
    if top.name == support.name or not support.regions:
        reason = (
            f"{top.name} cannot rest on itself"
            if top.name == support.name
            else f"{support.name} has no placement region (<sssp>): nothing rests on it"
        )
        return Contact(
            top=top.name,
            support=support.name,
            holds=False,
            height_gap=None,
            centre_offset=None,
            over_support=False,
            tilt=None,
            reason=reason,
        )
    origin = np.asarray(np.linalg.solve(support_matrix, top_matrix[:, 3])[:3], dtype=np.float64)
    best: tuple[float, PlacementRegion, float, float] | None = None
    for candidate in support.regions:
        candidate_gap, candidate_offset = _region_distance(candidate, origin)
        allowed = limits.centre if candidate.is_point_xy else max(limits.margin, 1e-9)
        badness = max(abs(candidate_gap) / limits.height, candidate_offset / allowed)
        if best is None or badness < best[0]:
            best = (badness, candidate, candidate_gap, candidate_offset)
    assert best is not None
    _, region, gap, offset = best
    centre_world = top_matrix @ np.array([*top.mass_centre, 1.0])
    xmin, ymin, xmax, ymax = footprint(support, support_matrix)
    m = limits.margin
    over = bool(xmin - m <= centre_world[0] <= xmax + m and ymin - m <= centre_world[1] <= ymax + m)
    angle = tilt(support_matrix[:3, :3].T @ top_matrix[:3, :3], top.stable_orientations)
    failure = _failure(
        top, support, region, gap=gap, offset=offset, over=over, angle=angle, velocity=velocity, limits=limits
    )
    if failure is None:
        if region.is_point_xy:
            place = f"centred on {support.name}: origin {offset * 1000:.0f} mm off its centre"
        else:
            place = f"on {support.name}: origin inside its placement region"
        reason = f"{top.name} rests {place}, {gap * 1000:+.0f} mm from its placement height"
        holds = True
    else:
        reason, holds = failure, False
    return Contact(
        top=top.name,
        support=support.name,
        holds=holds,
        height_gap=gap,
        centre_offset=offset,
        over_support=over,
        tilt=angle,
        point_region=region.is_point_xy,
        reason=reason,
    )


def _failure(
    top: BodyGeometry,
    support: BodyGeometry,
    region: PlacementRegion,
    *,
    gap: float,
    offset: float,
    over: bool,
    angle: float | None,
    velocity: Velocity | None,
    limits: ContactTolerances,
) -> str | None:
    """The first failed test of :func:`rests_on`, as a sentence; None if every test passes."""
    mm = 1000.0
    if abs(gap) > limits.height:
        side = "above" if gap > 0 else "below"
        return (
            f"{top.name}'s origin is {abs(gap) * mm:.0f} mm {side} {support.name}'s placement height "
            f"(tolerance {limits.height * mm:.0f} mm)"
        )
    if region.is_point_xy and offset > limits.centre:
        return f"{top.name} is {offset * mm:.0f} mm off {support.name}'s centre (tolerance {limits.centre * mm:.0f} mm)"
    if not region.is_point_xy and offset > limits.margin:
        return f"{top.name}'s origin is {offset * mm:.0f} mm outside {support.name}'s placement region"
    if not over:
        return f"{top.name}'s centre of mass is not over {support.name}"
    if angle is not None and angle > limits.tilt:
        return (
            f"{top.name} is tilted {math.degrees(angle):.0f}° from a stable orientation "
            f"(tolerance {math.degrees(limits.tilt):.0f}°)"
        )
    if velocity is not None and (velocity.linear > limits.speed or velocity.angular > limits.spin):
        return f"{top.name} is not at rest ({velocity.linear:.3f} m/s, {velocity.angular:.3f} rad/s)"
    return None
