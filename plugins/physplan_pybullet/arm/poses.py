"""Rigid transforms: a position [m] and a unit quaternion (x, y, z, w), as pybullet writes them.

``a @ b`` composes two poses the way frames chain: if ``a`` is frame B in
frame A and ``b`` is frame C in frame B, ``a @ b`` is frame C in frame A.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

__all__ = ["IDENTITY", "Pose", "Quaternion", "Vector", "quaternion_about", "rotation_angle"]

Vector = tuple[float, float, float]
"""A 3-vector [m, or unitless for directions]."""
Quaternion = tuple[float, float, float, float]
"""A unit quaternion in pybullet's order (x, y, z, w)."""


def _normalised(q: Sequence[float]) -> Quaternion:
    norm = math.sqrt(sum(v * v for v in q))
    if not (math.isfinite(norm) and norm > 1e-12):
        raise ValueError(f"quaternion {tuple(q)!r} has no direction")
    x, y, z, w = (float(v) / norm for v in q)
    return (x, y, z, w)


def _multiply(a: Quaternion, b: Quaternion) -> Quaternion:
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    )


def _rotate(q: Quaternion, v: Sequence[float]) -> Vector:
    x, y, z, w = q
    vx, vy, vz = (float(c) for c in v)
    # v + 2w (u × v) + 2 u × (u × v), u the vector part: no matrix needed.
    tx = 2.0 * (y * vz - z * vy)
    ty = 2.0 * (z * vx - x * vz)
    tz = 2.0 * (x * vy - y * vx)
    return (
        vx + w * tx + (y * tz - z * ty),
        vy + w * ty + (z * tx - x * tz),
        vz + w * tz + (x * ty - y * tx),
    )


def quaternion_about(axis: Sequence[float], angle: float) -> Quaternion:
    """The rotation by ``angle`` [rad] about ``axis`` (any non-zero length), right-handed."""
    norm = math.sqrt(sum(float(c) * float(c) for c in axis))
    if not norm > 1e-12:
        raise ValueError(f"rotation axis {tuple(axis)!r} has no direction")
    s = math.sin(angle / 2.0) / norm
    return (float(axis[0]) * s, float(axis[1]) * s, float(axis[2]) * s, math.cos(angle / 2.0))


def rotation_angle(a: Quaternion, b: Quaternion) -> float:
    """The angle [rad, 0..π] of the rotation that takes orientation ``a`` to ``b``."""
    dot = abs(sum(x * y for x, y in zip(a, b, strict=True)))
    return 2.0 * math.acos(min(1.0, dot))


@dataclass(frozen=True)
class Pose:
    """A frame: ``position`` [m] and ``orientation`` (unit quaternion x, y, z, w) in a parent frame.

    The orientation is normalised on construction.
    """

    position: Vector = (0.0, 0.0, 0.0)
    orientation: Quaternion = (0.0, 0.0, 0.0, 1.0)

    def __post_init__(self) -> None:
        if len(self.position) != 3 or not all(math.isfinite(float(c)) for c in self.position):
            raise ValueError(f"a position needs 3 finite coordinates [m], got {self.position!r}")
        if len(self.orientation) != 4:
            raise ValueError(f"an orientation is a quaternion (x, y, z, w), got {self.orientation!r}")
        x, y, z = (float(c) for c in self.position)
        object.__setattr__(self, "position", (x, y, z))
        object.__setattr__(self, "orientation", _normalised(self.orientation))

    @classmethod
    def of(cls, position: Sequence[float], orientation: Sequence[float] = (0.0, 0.0, 0.0, 1.0)) -> Pose:
        """A pose from any sequences (pybullet returns tuples, numpy arrays work too)."""
        px, py, pz = (float(c) for c in position)
        qx, qy, qz, qw = (float(c) for c in orientation)
        return cls((px, py, pz), (qx, qy, qz, qw))

    def __matmul__(self, other: Pose) -> Pose:
        moved = _rotate(self.orientation, other.position)
        position = (
            self.position[0] + moved[0],
            self.position[1] + moved[1],
            self.position[2] + moved[2],
        )
        return Pose(position, _multiply(self.orientation, other.orientation))

    def inverse(self) -> Pose:
        """The parent frame expressed in this frame."""
        x, y, z, w = self.orientation
        conjugate = (-x, -y, -z, w)
        back = _rotate(conjugate, self.position)
        return Pose((-back[0], -back[1], -back[2]), conjugate)

    def apply(self, point: Sequence[float]) -> Vector:
        """``point`` given in this frame, expressed in the parent frame [m]."""
        moved = _rotate(self.orientation, point)
        return (self.position[0] + moved[0], self.position[1] + moved[1], self.position[2] + moved[2])

    def rotate(self, vector: Sequence[float]) -> Vector:
        """A direction given in this frame, expressed in the parent frame (no translation)."""
        return _rotate(self.orientation, vector)

    def matrix(self) -> npt.NDArray[np.float64]:
        """The 3×3 rotation matrix of the orientation (columns: this frame's axes in the parent frame)."""
        columns = [self.rotate(axis) for axis in ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))]
        return np.array(columns, dtype=np.float64).T

    def translated(self, offset: Sequence[float]) -> Pose:
        """This pose moved by ``offset`` [m] given in the *parent* frame."""
        return Pose(
            (
                self.position[0] + float(offset[0]),
                self.position[1] + float(offset[1]),
                self.position[2] + float(offset[2]),
            ),
            self.orientation,
        )

    def distance(self, other: Pose) -> tuple[float, float]:
        """(position distance [m], rotation angle [rad]) between this pose and ``other``."""
        d = math.dist(self.position, other.position)
        return d, rotation_angle(self.orientation, other.orientation)


IDENTITY = Pose()
"""The identity transform."""
