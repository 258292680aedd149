"""Grasps of an object: where the Panda's tool frame goes relative to the object.

The tool frame is the URDF's ``panda_grasptarget`` link, between the
fingertips: its z axis is the approach direction (from the hand towards the
fingertips) and its y axis the axis the fingers close along.

A :class:`GraspFamily` is the TAMP benchmark's grasp class: a template
transform (the gripper frame in the object's link frame) turned about one
axis of the object by an angle, any angle or one of a given set. The
benchmark writes its templates for a PR2 gripper (x: approach, y: closing);
``convention="pr2"`` converts them: the Panda tool frame is the template
times a rotation of +90° about y (which takes the template's x axis to the
tool's z axis and keeps y).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from physplan.errors import PlanningError

from physplan_pybullet.arm.poses import Pose, Vector, quaternion_about
from physplan_pybullet.arm.scene import Box, Cylinder, Shape, Sphere

__all__ = ["PANDA_FROM_PR2", "Grasp", "GraspFamily", "sample_grasps", "top_grasps"]

PANDA_FROM_PR2 = Pose(orientation=quaternion_about((0.0, 1.0, 0.0), math.pi / 2.0))
"""The Panda tool frame in a PR2 gripper frame: ``panda = pr2 @ PANDA_FROM_PR2``."""

_DOWN = quaternion_about((1.0, 0.0, 0.0), math.pi)
"""Tool z pointing down the object's −z, tool y along the object's −y."""
_FINGERTIP_BELOW_TOOL = 0.011
"""The fingertips reach this far [m] past the tool frame along its z axis (measured on the URDF's finger mesh)."""
_PALM_ABOVE_TOOL = 0.037
"""Between the fingers, the hand's collision hull comes down to this far [m] above the tool frame (measured)."""
_PALM_CLEARANCE = 0.012
"""Gap [m] kept between the palm and the top of an object grasped from above."""


@dataclass(frozen=True)
class Grasp:
    """One grasp.

    :ivar tool_in_object: the tool frame in the object's link frame.
    :ivar width: the object's width between the fingers [m] (None: unknown, close until the fingers stall).
    :ivar approach: how far [m] the tool stands back along its −z axis before and after grasping.
    :ivar family: name of the family it came from.
    :ivar angle: its angle within the family [rad].
    """

    tool_in_object: Pose
    width: float | None = None
    approach: float = 0.08
    family: str = ""
    angle: float = 0.0

    @property
    def object_in_tool(self) -> Pose:
        """The object's link frame in the tool frame (what the hand carries)."""
        return self.tool_in_object.inverse()

    def tool_pose(self, object_pose: Pose) -> Pose:
        """The tool frame in the world for the object's link frame at ``object_pose``."""
        return object_pose @ self.tool_in_object

    def pregrasp_pose(self, object_pose: Pose) -> Pose:
        """The tool frame ``approach`` metres back from the grasp along its own −z axis."""
        return self.tool_pose(object_pose) @ Pose((0.0, 0.0, -self.approach))


@dataclass(frozen=True)
class GraspFamily:
    """A template grasp turned about an object axis.

    :ivar template: the gripper frame in the object's link frame at angle 0.
    :ivar axis: the object-frame axis the template turns about (through the object's origin).
    :ivar convention: ``"panda"`` (template is the Panda tool frame) or ``"pr2"``
        (x approach, y closing; converted with :data:`PANDA_FROM_PR2`).
    :ivar angles: the allowed angles [rad]; None allows any angle.
    :ivar width: the object's width between the fingers [m], if known.
    :ivar approach: pre-grasp distance [m] of its grasps.
    :ivar name: a label for reports.
    """

    template: Pose
    axis: Vector = (0.0, 0.0, 1.0)
    convention: Literal["panda", "pr2"] = "panda"
    angles: tuple[float, ...] | None = None
    width: float | None = None
    approach: float = 0.08
    name: str = "grasp"

    def __post_init__(self) -> None:
        if self.convention not in ("panda", "pr2"):
            raise PlanningError(
                f"grasp family {self.name!r}: convention must be 'panda' or 'pr2', got {self.convention!r}"
            )
        if self.angles is not None and not self.angles:
            raise PlanningError(f"grasp family {self.name!r}: an empty set of angles allows no grasp")
        if not (math.isfinite(self.approach) and self.approach >= 0):
            raise PlanningError(f"grasp family {self.name!r}: approach must be >= 0 m, got {self.approach!r}")

    def grasp(self, angle: float) -> Grasp:
        """The grasp at ``angle`` [rad] about :attr:`axis`."""
        tool = self.template @ PANDA_FROM_PR2 if self.convention == "pr2" else self.template
        turned = Pose(orientation=quaternion_about(self.axis, angle)) @ tool
        return Grasp(turned, self.width, self.approach, self.name, float(angle))

    def sample(self, rng: np.random.Generator, count: int) -> list[Grasp]:
        """``count`` grasps drawn with ``rng``: uniform angles, or the allowed angles in a random order (repeating)."""
        if self.angles is None:
            return [self.grasp(a) for a in rng.uniform(0.0, 2.0 * math.pi, size=count).tolist()]
        order = rng.permutation(len(self.angles)).tolist()
        return [self.grasp(self.angles[order[k % len(order)]]) for k in range(count)]


def sample_grasps(families: Sequence[GraspFamily], rng: np.random.Generator, count: int) -> list[Grasp]:
    """``count`` grasps taking the families in turn, each family's draws from ``rng`` (deterministic)."""
    if not families:
        raise PlanningError("no grasp family to sample from")
    per = [family.sample(rng, math.ceil(count / len(families))) for family in families]
    out: list[Grasp] = []
    for k in range(count):
        family = per[k % len(per)]
        out.append(family[k // len(per)])
    return out


def top_grasps(shape: Shape, *, max_width: float = 0.1, approach: float = 0.08) -> tuple[GraspFamily, ...]:
    """Grasps from above for a box, an upright cylinder or a sphere, as families in the Panda convention.

    The tool frame sits on the object's vertical axis, its z axis down, at a
    depth below the top that keeps the fingertips about 2 cm above the
    support and the palm 12 mm above the object's top: 20 mm for a 5 cm
    cube, 25 mm for anything taller than 5.5 cm.
    A box gets one family per pair of opposite faces whose distance fits
    between the fingers (``max_width`` [m]), each with the two angles that
    keep the fingers on those faces; cylinders and spheres get any angle.

    :raises PlanningError: for another shape, or when no side fits between the fingers.
    """
    if isinstance(shape, Box):
        sx, sy, height = shape.size
        families = []
        # Angle 0 closes the fingers along the object's y axis; a quarter turn closes them along x.
        for name, width, base in (("top-y", sy, 0.0), ("top-x", sx, math.pi / 2.0)):
            if width <= max_width:
                template = Pose((0.0, 0.0, height / 2.0 - _depth(height)), _DOWN)
                families.append(
                    GraspFamily(
                        template,
                        angles=(base, base + math.pi),
                        width=width,
                        approach=approach,
                        name=name,
                    )
                )
        if not families:
            raise PlanningError(f"box {shape.size!r} m: no side narrower than the {max_width:g} m the fingers open")
        return tuple(families)
    if isinstance(shape, Cylinder | Sphere):
        width = 2.0 * shape.radius
        if width > max_width:
            raise PlanningError(f"diameter {width:g} m is wider than the {max_width:g} m the fingers open")
        height = shape.height if isinstance(shape, Cylinder) else width
        template = Pose((0.0, 0.0, height / 2.0 - _depth(height)), _DOWN)
        return (GraspFamily(template, width=width, approach=approach, name="top"),)
    raise PlanningError(f"no default grasps for a {type(shape).__name__}: give a grasp family")


def _depth(height: float) -> float:
    """Depth [m] of the tool frame below the object's top."""
    clear_of_support = max(height - 0.019 - _FINGERTIP_BELOW_TOOL, 0.01)
    return min(height / 2.0, clear_of_support, _PALM_ABOVE_TOOL - _PALM_CLEARANCE)
