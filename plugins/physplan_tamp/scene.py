"""The benchmark's XML scene: bodies, their poses, grasp families, stable orientations and placement regions.

The format (Lagriffoul et al., RA-L 2018) is a ``<problem>`` with ``<objects>``
(one ``<obj>`` per body) and ``<robots>``. Poses are 3×4 row-major ``R | t``
matrices in the world frame, lengths in metres. Every mistake in a file is a
:class:`~physplan.errors.ScenarioError` of one line naming the file and the
element, e.g. ``hanoi3.xml: <obj name="disc2"> <pose>: 11 numbers, a 3x4 matrix needs 12``.

Meshes are looked up when the scene is read (a missing one is an error), but
loaded only by :mod:`physplan_tamp.meshes`.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Sequence
from enum import StrEnum
from pathlib import Path, PurePosixPath

import numpy as np
import numpy.typing as npt
from physplan.errors import ScenarioError
from physplan.models import FrozenModel
from pydantic import Field, model_validator

__all__ = [
    "MAX_SCENE_BYTES",
    "ROTATION_TOLERANCE",
    "GraspFamily",
    "GraspType",
    "JointGroup",
    "Matrix3",
    "Matrix4",
    "PlacementRegion",
    "RobotSpec",
    "SceneObject",
    "StableOrientation",
    "TampScene",
    "Vector3",
    "mesh_folders",
    "read_scene",
    "rotation_problem",
]

Vector3 = tuple[float, float, float]
"""A 3-vector (x, y, z)."""
Matrix3 = tuple[Vector3, Vector3, Vector3]
"""A 3×3 matrix, row by row."""
Row4 = tuple[float, float, float, float]
Matrix4 = tuple[Row4, Row4, Row4, Row4]
"""A 4×4 homogeneous transform, row by row: rotation in the upper left 3×3, translation [m] in the last column."""

MAX_SCENE_BYTES = 16 * 1024 * 1024
"""The largest XML scene read, in bytes (the benchmark's largest is 24 kB)."""

ROTATION_TOLERANCE = 2e-3
"""How far ``RᵀR`` may be from the identity, entry by entry, for ``R`` to count as a rotation.

The benchmark writes matrices with three decimals: a 45° rotation written
``0.707`` is 3·10⁻⁴ off; a typing mistake is far more.
"""


class GraspType(StrEnum):
    """How the gripper approaches the object, as the benchmark names it."""

    SIDE = "side"
    TOP = "top"


class GraspFamily(FrozenModel):
    """A continuous family of grasps (``<gc>``): ``template`` rotated about ``axis`` by any angle."""

    type: GraspType = Field(description="approach direction named by the benchmark")
    template: Matrix4 = Field(description="gripper frame relative to the object frame; translation [m]")
    axis: Vector3 = Field(description="unit rotation axis in the object frame; the family is every angle about it")


class StableOrientation(FrozenModel):
    """Stable orientations of a moveable object (``<sop>``): ``template`` rotated about ``axis`` by any angle.

    An orientation ``R`` (relative to the surface it rests on) is in the family when
    ``R · templateᵀ`` is a rotation about ``axis``.
    """

    template: Matrix3 = Field(description="one stable orientation of the object (a rotation)")
    axis: Vector3 = Field(description="unit axis, in the surface's frame, about which any rotation stays stable")
    distance: float = Field(description="the benchmark's <distance> of the family [m] (0 in every published problem)")


class PlacementRegion(FrozenModel):
    """Where objects may be placed on a surface (``<sssp>``): a box in the surface's own frame.

    A placed object's origin lies in the box. Every bound equal to its opposite
    (``min == max``) makes a single point, as on a peg or on top of a block.
    """

    minimum: Vector3 = Field(description="(xmin, ymin, zmin) in the surface's frame [m]")
    maximum: Vector3 = Field(description="(xmax, ymax, zmax) in the surface's frame [m]; each >= its minimum")

    @model_validator(mode="after")
    def _ordered(self) -> PlacementRegion:
        for axis, low, high in zip("xyz", self.minimum, self.maximum, strict=True):
            if low > high:
                raise ValueError(f"{axis}min {low} m is above {axis}max {high} m")
        return self

    @property
    def is_point_xy(self) -> bool:
        """Whether the region is a single point seen from above (x and y fixed)."""
        return self.minimum[0] == self.maximum[0] and self.minimum[1] == self.maximum[1]

    @property
    def is_point(self) -> bool:
        """Whether the region is a single point (all three bounds fixed)."""
        return self.is_point_xy and self.minimum[2] == self.maximum[2]


class SceneObject(FrozenModel):
    """One ``<obj>``: a rigid body with a mesh, a pose and what the benchmark says about handling it."""

    name: str = Field(min_length=1, description="the body's name in the XML")
    mesh_name: str = Field(min_length=1, description="the <geom> file name as written")
    mesh: str = Field(min_length=1, description="path of the mesh file found for <geom> (a Wavefront .obj) [m]")
    pose: Matrix4 = Field(description="object frame in the world frame; translation [m]")
    moveable: bool = Field(description="whether the robot may move it")
    grasps: tuple[GraspFamily, ...] = Field((), description="grasp families (<grasps><gc>)")
    stable_orientations: tuple[StableOrientation, ...] = Field((), description="stable orientations (<sop>)")
    regions: tuple[PlacementRegion, ...] = Field((), description="placement regions on it (<sssp>)")
    attachments: tuple[str, ...] = Field((), description="bodies resting on it at the start (<attachments>)")
    mass: float | None = Field(
        None, gt=0, description="mass [kg] (<mass>, physplan's addition to the format); None: from its volume"
    )
    friction: float | None = Field(
        None, ge=0, le=10, description="friction coefficient [-] (<friction>, physplan's addition); None: default"
    )

    def pose_array(self) -> npt.NDArray[np.float64]:
        """The pose as a new 4×4 numpy array."""
        return np.array(self.pose, dtype=float)


class JointGroup(FrozenModel):
    """A named group of joint values of the benchmark's robot (``<torso>``, ``<left_arm>``...)."""

    name: str = Field(description="the element's tag")
    values: tuple[float, ...] = Field(description="joint values as written [rad or m, per joint]")


class RobotSpec(FrozenModel):
    """The robot the benchmark's authors used (``<robot>``); any robot may be used instead."""

    name: str = Field(description="robot name (pr2 in every published problem)")
    urdf: str | None = Field(None, description="the robot model file the authors name, if any")
    base_pose: Matrix4 = Field(description="robot base frame in the world frame; translation [m]")
    movebase: bool = Field(description="whether the base may move (false: a fixed base)")
    joints: tuple[JointGroup, ...] = Field((), description="initial joint values by group, in file order")


class TampScene(FrozenModel):
    """One benchmark XML file: its bodies and robots."""

    source: str = Field(description="the XML file read")
    mesh_dirs: tuple[str, ...] = Field(description="folders searched for meshes, in order")
    objects: tuple[SceneObject, ...] = Field(description="bodies in file order")
    robots: tuple[RobotSpec, ...] = Field((), description="robots in file order")

    @property
    def file_name(self) -> str:
        """The XML file's name without its folder (``hanoi3.xml``)."""
        return Path(self.source).name

    @property
    def names(self) -> tuple[str, ...]:
        """Body names in file order."""
        return tuple(o.name for o in self.objects)

    def object(self, name: str) -> SceneObject:
        """The body called ``name``; ``KeyError`` if there is none."""
        for candidate in self.objects:
            if candidate.name == name:
                return candidate
        raise KeyError(name)

    def supporter_of(self, name: str) -> tuple[str, ...]:
        """The bodies whose ``<attachments>`` list ``name``."""
        return tuple(o.name for o in self.objects if name in o.attachments)


def rotation_problem(matrix: npt.ArrayLike, tolerance: float = ROTATION_TOLERANCE) -> str | None:
    """Why a 3×3 matrix is not a rotation, or None if it is one (within ``tolerance``).

    A rotation has orthonormal rows (``RᵀR = I`` entry by entry within
    ``tolerance``) and determinant +1 (−1 is a reflection).
    """
    rotation = np.asarray(matrix, dtype=float)
    if rotation.shape != (3, 3):
        return f"a rotation is 3x3, got shape {rotation.shape}"
    if not np.all(np.isfinite(rotation)):
        return "has a number that is not finite"
    error = float(np.max(np.abs(rotation.T @ rotation - np.eye(3))))
    if error > tolerance:
        return f"not a rotation: its rows are not orthonormal (RᵀR differs from I by up to {error:.3g})"
    determinant = float(np.linalg.det(rotation))
    if determinant < 0:
        return f"not a rotation: a reflection (determinant {determinant:.3f})"
    return None


def mesh_folders(xml_path: Path) -> tuple[Path, ...]:
    """The ``*_meshes`` folders the benchmark lays out for ``xml_path``, most likely first.

    The benchmark puts them beside the XML (``problem4/nonmono.xml`` →
    ``problem4/nonmono_meshes/``) or beside the XML's folder
    (``problem1/hanoi_xml/hanoi3.xml`` → ``problem1/hanoi_meshes/``). A folder
    whose prefix matches the XML's (``hanoi_xml`` ↔ ``hanoi_meshes``,
    ``nonmono.xml`` ↔ ``nonmono_meshes``) comes before the others.
    """
    xml_path = Path(xml_path)
    prefixes = {xml_path.stem.lower(), xml_path.parent.name.lower().removesuffix("_xml")}
    found: list[Path] = []
    for folder in (xml_path.parent, xml_path.parent.parent):
        if not folder.is_dir():
            continue
        candidates = sorted(p for p in folder.glob("*_meshes") if p.is_dir())
        candidates.sort(key=lambda p: p.name.lower().removesuffix("_meshes") not in prefixes)
        found.extend(c for c in candidates if c not in found)
    return tuple(found)


class _Reader:
    """Reads one XML file; ``fail`` raises the one-line error naming the file and the element."""

    def __init__(self, path: Path, mesh_dirs: Sequence[Path]) -> None:
        self.path = path
        self.source = str(path)
        self.mesh_dirs = tuple(mesh_dirs)

    def error(self, where: str, message: str) -> ScenarioError:
        return ScenarioError(message, source=self.source, element=where)

    # --- scalar elements -----------------------------------------------------------------------

    def optional(self, element: ET.Element, tag: str, where: str) -> ET.Element | None:
        found = element.findall(tag)
        if len(found) > 1:
            raise self.error(f"{where} <{tag}>", f"given {len(found)} times, expected once")
        return found[0] if found else None

    def required(self, element: ET.Element, tag: str, where: str) -> ET.Element:
        found = self.optional(element, tag, where)
        if found is None:
            raise self.error(where, f"has no <{tag}>")
        return found

    def text(self, element: ET.Element, where: str) -> str:
        value = (element.text or "").strip()
        if not value:
            raise self.error(where, "is empty")
        if len(element):
            raise self.error(where, f"expected text, found the element <{element[0].tag}> inside")
        return value

    def numbers(self, element: ET.Element, where: str, count: int | None = None, what: str = "") -> list[float]:
        values: list[float] = []
        for token in self.text(element, where).split():
            try:
                value = float(token)
            except ValueError:
                raise self.error(where, f"{token!r} is not a number") from None
            if not math.isfinite(value):
                raise self.error(where, f"{token!r} is not a finite number")
            values.append(value)
        if count is not None and len(values) != count:
            noun = "number" if len(values) == 1 else "numbers"
            raise self.error(where, f"{len(values)} {noun}, {what or 'it'} needs {count}")
        return values

    def number(self, element: ET.Element, tag: str, where: str) -> float:
        child = self.required(element, tag, where)
        return self.numbers(child, f"{where} <{tag}>", 1, "a value")[0]

    def boolean(self, element: ET.Element, where: str) -> bool:
        value = self.text(element, where)
        if value.lower() == "true":
            return True
        if value.lower() == "false":
            return False
        raise self.error(where, f"{value!r} is not a boolean; expected true or false")

    # --- matrices --------------------------------------------------------------------------------

    def transform(self, element: ET.Element, where: str) -> Matrix4:
        values = self.numbers(element, where, 12, "a 3x4 matrix")
        matrix = np.array(values).reshape(3, 4)
        problem = rotation_problem(matrix[:, :3])
        if problem:
            raise self.error(where, f"the rotation part {problem}")
        rows = [tuple(float(v) for v in row) for row in matrix]
        return (_row4(rows[0]), _row4(rows[1]), _row4(rows[2]), (0.0, 0.0, 0.0, 1.0))

    def rotation(self, element: ET.Element, where: str) -> Matrix3:
        values = self.numbers(element, where, 9, "a 3x3 matrix")
        problem = rotation_problem(np.array(values).reshape(3, 3))
        if problem:
            raise self.error(where, problem)
        return (_vec3(values[0:3]), _vec3(values[3:6]), _vec3(values[6:9]))

    def axis(self, element: ET.Element, where: str) -> Vector3:
        values = np.array(self.numbers(element, where, 3, "an axis"))
        norm = float(np.linalg.norm(values))
        if norm < 1e-9:
            raise self.error(where, "is the zero vector, an axis needs a direction")
        return _vec3(values / norm)

    # --- elements --------------------------------------------------------------------------------

    def check_children(self, element: ET.Element, where: str, allowed: Iterable[str]) -> None:
        known = tuple(allowed)
        for child in element:
            if child.tag not in known:
                raise self.error(f"{where} <{child.tag}>", f"unknown element; {where} takes {', '.join(known)}")

    def grasp(self, element: ET.Element, where: str) -> GraspFamily:
        kind = element.get("type")
        if kind is None:
            raise self.error(where, f"has no type attribute; types: {', '.join(t.value for t in GraspType)}")
        where = f'{where.removesuffix(">")} type="{kind}">'
        try:
            grasp_type = GraspType(kind.strip().lower())
        except ValueError:
            known = ", ".join(t.value for t in GraspType)
            raise self.error(where, f"unknown grasp type {kind!r}; types: {known}") from None
        self.check_children(element, where, ("template", "axis"))
        template = self.required(element, "template", where)
        axis = self.required(element, "axis", where)
        return GraspFamily(
            type=grasp_type,
            template=self.transform(template, f"{where} <template>"),
            axis=self.axis(axis, f"{where} <axis>"),
        )

    def stable_orientation(self, element: ET.Element, where: str) -> StableOrientation:
        self.check_children(element, where, ("template", "axis", "distance"))
        template = self.required(element, "template", where)
        axis = self.required(element, "axis", where)
        return StableOrientation(
            template=self.rotation(template, f"{where} <template>"),
            axis=self.axis(axis, f"{where} <axis>"),
            distance=self.number(element, "distance", where),
        )

    def region(self, element: ET.Element, where: str) -> PlacementRegion:
        bounds = ("xmin", "xmax", "ymin", "ymax", "zmin", "zmax")
        self.check_children(element, where, bounds)
        value = {tag: self.number(element, tag, where) for tag in bounds}
        for axis in "xyz":
            if value[f"{axis}min"] > value[f"{axis}max"]:
                raise self.error(where, f"{axis}min {value[f'{axis}min']} m is above {axis}max {value[f'{axis}max']} m")
        return PlacementRegion(
            minimum=(value["xmin"], value["ymin"], value["zmin"]),
            maximum=(value["xmax"], value["ymax"], value["zmax"]),
        )

    def mesh(self, name: str, where: str) -> str:
        relative = PurePosixPath(name.replace("\\", "/"))
        if relative.is_absolute() or ".." in relative.parts:
            raise self.error(where, f"{name!r} must be a file name inside the meshes folder")
        if not self.mesh_dirs:
            raise self.error(
                where,
                f"no *_meshes folder beside {self.path.name} or its folder to find {name!r} in; give mesh_dirs",
            )
        for folder in self.mesh_dirs:
            candidate = folder / relative
            if candidate.is_file():
                return str(candidate)
        looked = ", ".join(f"{folder.name}/" for folder in self.mesh_dirs)
        raise self.error(where, f"mesh file {name!r} not found (looked in {looked})")

    def obj(self, element: ET.Element, index: int) -> SceneObject:
        name_element = self.required(element, "name", f"<obj> #{index}")
        name = self.text(name_element, f"<obj> #{index} <name>")
        where = f'<obj name="{name}">'
        self.check_children(
            element,
            where,
            ("name", "geom", "pose", "moveable", "grasps", "sop", "sssp", "attachments", "mass", "friction"),
        )
        geom = self.required(element, "geom", where)
        pose = self.required(element, "pose", where)
        moveable = self.required(element, "moveable", where)
        mesh_name = self.text(geom, f"{where} <geom>")
        grasps: list[GraspFamily] = []
        for holder in element.findall("grasps"):
            self.check_children(holder, f"{where} <grasps>", ("gc",))
            families = holder.findall("gc")
            for i, family in enumerate(families, start=1):
                label = "<gc>" if len(families) == 1 else f"<gc[{i}]>"
                grasps.append(self.grasp(family, f"{where} <grasps> {label}"))
        sops = element.findall("sop")
        sssps = element.findall("sssp")
        attachments: list[str] = []
        for holder in element.findall("attachments"):
            self.check_children(holder, f"{where} <attachments>", ("name",))
            for entry in holder.findall("name"):
                attachments.append(self.text(entry, f"{where} <attachments> <name>"))
        mass = self.optional(element, "mass", where)
        mass_value = self.numbers(mass, f"{where} <mass>", 1, "a mass")[0] if mass is not None else None
        if mass_value is not None and mass_value <= 0:
            raise self.error(f"{where} <mass>", f"{mass_value:g} kg: a mass must be > 0")
        friction = self.optional(element, "friction", where)
        friction_value = (
            self.numbers(friction, f"{where} <friction>", 1, "a coefficient")[0] if friction is not None else None
        )
        if friction_value is not None and not 0 <= friction_value <= 10:
            raise self.error(f"{where} <friction>", f"{friction_value:g}: a friction coefficient is in [0, 10]")
        return SceneObject(
            name=name,
            mesh_name=mesh_name,
            mass=mass_value,
            friction=friction_value,
            mesh=self.mesh(mesh_name, f"{where} <geom>"),
            pose=self.transform(pose, f"{where} <pose>"),
            moveable=self.boolean(moveable, f"{where} <moveable>"),
            grasps=tuple(grasps),
            stable_orientations=tuple(
                self.stable_orientation(s, f"{where} <sop>" if len(sops) == 1 else f"{where} <sop[{i}]>")
                for i, s in enumerate(sops, start=1)
            ),
            regions=tuple(
                self.region(s, f"{where} <sssp>" if len(sssps) == 1 else f"{where} <sssp[{i}]>")
                for i, s in enumerate(sssps, start=1)
            ),
            attachments=tuple(attachments),
        )

    def robot(self, element: ET.Element, index: int) -> RobotSpec:
        name_element = self.required(element, "name", f"<robot> #{index}")
        name = self.text(name_element, f"<robot> #{index} <name>")
        where = f'<robot name="{name}">'
        base = self.required(element, "basepose", where)
        movebase = self.required(element, "movebase", where)
        urdf = self.optional(element, "urdf", where)
        joints = [
            JointGroup(name=child.tag, values=tuple(self.numbers(child, f"{where} <{child.tag}>")))
            for child in element
            if child.tag not in ("name", "urdf", "basepose", "movebase")
        ]
        return RobotSpec(
            name=name,
            urdf=self.text(urdf, f"{where} <urdf>") if urdf is not None else None,
            base_pose=self.transform(base, f"{where} <basepose>"),
            movebase=self.boolean(movebase, f"{where} <movebase>"),
            joints=tuple(joints),
        )

    def read(self) -> TampScene:
        root = self.parse()
        if root.tag != "problem":
            raise self.error(f"<{root.tag}>", "expected the root element <problem>")
        self.check_children(root, "<problem>", ("objects", "robots"))
        objects_element = self.required(root, "objects", "<problem>")
        self.check_children(objects_element, "<objects>", ("obj",))
        objects = [self.obj(e, i) for i, e in enumerate(objects_element.findall("obj"), start=1)]
        if not objects:
            raise self.error("<objects>", "has no <obj>")
        robots: list[RobotSpec] = []
        robots_element = self.optional(root, "robots", "<problem>")
        if robots_element is not None:
            self.check_children(robots_element, "<robots>", ("robot",))
            robots = [self.robot(e, i) for i, e in enumerate(robots_element.findall("robot"), start=1)]
        self.check_names(objects)
        return TampScene(
            source=self.source,
            mesh_dirs=tuple(str(d) for d in self.mesh_dirs),
            objects=tuple(objects),
            robots=tuple(robots),
        )

    def parse(self) -> ET.Element:
        if not self.path.is_file():
            raise ScenarioError("no such file" if not self.path.exists() else "is not a file", source=self.source)
        size = self.path.stat().st_size
        if size > MAX_SCENE_BYTES:
            raise ScenarioError(f"is {size} bytes, more than a scene may be ({MAX_SCENE_BYTES})", source=self.source)
        data = self.path.read_bytes()
        if b"<!DOCTYPE" in data or b"<!ENTITY" in data:
            # Entities are never used by the benchmark; refusing them rules out entity expansion attacks.
            raise ScenarioError("has a DOCTYPE or ENTITY declaration, which scenes may not use", source=self.source)
        try:
            return ET.fromstring(data)
        except ET.ParseError as exc:
            line, column = exc.position
            reason = str(exc).split(":")[0]
            raise ScenarioError(
                f"malformed XML: {reason}", source=self.source, element=f"line {line}, column {column + 1}"
            ) from None

    def check_names(self, objects: Sequence[SceneObject]) -> None:
        seen: set[str] = set()
        for obj in objects:
            if obj.name in seen:
                raise self.error(f'<obj name="{obj.name}">', "a second body of that name")
            seen.add(obj.name)
        for obj in objects:
            for attached in obj.attachments:
                where = f'<obj name="{obj.name}"> <attachments>'
                if attached == obj.name:
                    raise self.error(where, "a body cannot rest on itself")
                if attached not in seen:
                    raise self.error(where, f"names {attached!r}, which is no body of this scene")


def _vec3(values: Sequence[float] | npt.NDArray[np.float64]) -> Vector3:
    return (float(values[0]), float(values[1]), float(values[2]))


def _row4(values: Sequence[float]) -> Row4:
    return (float(values[0]), float(values[1]), float(values[2]), float(values[3]))


def read_scene(xml_path: str | Path, mesh_dirs: Path | str | Sequence[Path | str] | None = None) -> TampScene:
    """Read a benchmark XML scene.

    :param xml_path: the XML file.
    :param mesh_dirs: folder(s) to find the ``<geom>`` files in, searched in
        order; default: the ``*_meshes`` folders the benchmark lays out beside
        the XML or its folder (see :func:`mesh_folders`).
    :returns: the scene; each body's ``mesh`` is the path of the file found.
    :raises ScenarioError: one line naming the file and the element: malformed XML,
        a missing or repeated element, an unknown element or value, a matrix with
        the wrong count of numbers or that is not a rotation, a missing mesh file,
        attachments naming no body.
    """
    path = Path(xml_path)
    if mesh_dirs is None:
        folders = mesh_folders(path)
    elif isinstance(mesh_dirs, str | Path):
        folders = (Path(mesh_dirs),)
    else:
        folders = tuple(Path(d) for d in mesh_dirs)
    return _Reader(path, folders).read()
