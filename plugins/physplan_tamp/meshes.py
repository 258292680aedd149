"""The scene's meshes, loaded with trimesh: triangles, bounds, centroid, volume.

Every ``.obj`` of the benchmark is in metres, in the body's own frame. A mesh
that cannot be read, or holds no triangle, is a
:class:`~physplan.errors.ScenarioError` naming the file.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import trimesh
from physplan.errors import ScenarioError
from physplan.models import FrozenModel
from pydantic import Field

from physplan_tamp.scene import TampScene, Vector3

__all__ = ["MAX_MESH_BYTES", "MeshInfo", "box_obj", "load_mesh", "load_meshes", "load_trimesh"]

MAX_MESH_BYTES = 64 * 1024 * 1024
"""The largest mesh file read, in bytes (the benchmark's largest is 22 kB)."""


class MeshInfo(FrozenModel):
    """One mesh file as trimesh reads it, in the body's frame [m].

    ``vertices`` and ``faces`` are trimesh's processed mesh (duplicate vertices
    merged), not necessarily the file's own numbering. ``volume`` and
    ``center_of_mass`` describe a solid only when ``watertight`` is true; the
    benchmark's Hanoi discs are not watertight (their handle is a separate open
    shell), so for them ``center_of_mass`` is None and ``volume`` is approximate.
    """

    path: str = Field(description="the mesh file")
    vertices: tuple[Vector3, ...] = Field(min_length=3, description="vertex positions in the body frame [m]")
    faces: tuple[tuple[int, int, int], ...] = Field(min_length=1, description="triangles as indices into vertices")
    bounds_min: Vector3 = Field(description="lower corner of the axis-aligned bounding box in the body frame [m]")
    bounds_max: Vector3 = Field(description="upper corner of the axis-aligned bounding box in the body frame [m]")
    centroid: Vector3 = Field(description="area-weighted centroid of the surface, in the body frame [m]")
    center_of_mass: Vector3 | None = Field(
        description="centre of mass of the solid at uniform density [m]; None when the mesh is not watertight"
    )
    volume: float = Field(ge=0, description="enclosed volume [m³]; exact only when watertight")
    watertight: bool = Field(description="whether every edge is shared by exactly two faces")
    convex: bool = Field(description="whether the mesh is convex (so a physics engine may use it as it is)")

    @property
    def extents(self) -> Vector3:
        """Size of the bounding box along the body's x, y and z [m]."""
        low, high = self.bounds_min, self.bounds_max
        return (high[0] - low[0], high[1] - low[1], high[2] - low[2])

    @property
    def mass_centre(self) -> Vector3:
        """Where the body's weight acts, for stability tests [m]: the centre of mass, else the surface centroid."""
        return self.center_of_mass if self.center_of_mass is not None else self.centroid


def _vector(values: Any) -> Vector3:
    return (float(values[0]), float(values[1]), float(values[2]))


def load_trimesh(path: str | Path) -> trimesh.Trimesh:
    """The mesh file as a :class:`trimesh.Trimesh` (materials ignored), for the physics layer.

    :raises ScenarioError: naming the file: missing, too large, unreadable, or no triangles.
    """
    path = Path(path)
    if not path.is_file():
        raise ScenarioError("no such mesh file", source=str(path))
    size = path.stat().st_size
    if size > MAX_MESH_BYTES:
        raise ScenarioError(f"is {size} bytes, more than a mesh may be ({MAX_MESH_BYTES})", source=str(path))
    try:
        loaded = trimesh.load_mesh(str(path), file_type=path.suffix.lstrip(".").lower() or None, skip_materials=True)
    except Exception as exc:  # trimesh raises many kinds of exception on a bad file; all mean the same here
        raise ScenarioError(f"trimesh cannot read the mesh: {type(exc).__name__}: {exc}", source=str(path)) from None
    if isinstance(loaded, trimesh.Scene):
        loaded = loaded.to_mesh() if loaded.geometry else trimesh.Trimesh()
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise ScenarioError("holds no triangle: not a mesh trimesh can read", source=str(path))
    if not np.all(np.isfinite(loaded.vertices)):
        raise ScenarioError("has a vertex that is not a finite number", source=str(path))
    return loaded


def load_mesh(path: str | Path) -> MeshInfo:
    """Read one mesh file with trimesh.

    :raises ScenarioError: naming the file, for a file trimesh cannot read or one with no triangle.
    """
    mesh = load_trimesh(path)
    watertight = bool(mesh.is_watertight)
    return MeshInfo(
        path=str(path),
        vertices=tuple(_vector(v) for v in mesh.vertices),
        faces=tuple((int(f[0]), int(f[1]), int(f[2])) for f in mesh.faces),
        bounds_min=_vector(mesh.bounds[0]),
        bounds_max=_vector(mesh.bounds[1]),
        centroid=_vector(mesh.centroid),
        center_of_mass=_vector(mesh.center_mass) if watertight else None,
        volume=abs(float(mesh.volume)),
        watertight=watertight,
        convex=bool(mesh.is_convex),
    )


def load_meshes(scene: TampScene) -> dict[str, MeshInfo]:
    """Body name → its mesh, for every body of ``scene``; a file several bodies share is read once.

    :raises ScenarioError: naming the mesh file and the body that uses it.
    """
    by_path: dict[str, MeshInfo] = {}
    result: dict[str, MeshInfo] = {}
    for body in scene.objects:
        if body.mesh not in by_path:
            try:
                by_path[body.mesh] = load_mesh(body.mesh)
            except ScenarioError as exc:
                raise ScenarioError(
                    f"{exc.detail} (the <geom> of body {body.name!r} in {scene.file_name})", source=body.mesh
                ) from None
        result[body.name] = by_path[body.mesh]
    return result


def box_obj(boxes: Sequence[tuple[Vector3, Vector3]], *, name: str = "box") -> str:
    """A Wavefront ``.obj`` text of axis-aligned boxes, each ``(lower corner, upper corner)`` [m] in the body frame.

    Twelve outward-facing triangles per box; several boxes make one mesh (a tray: a floor and four walls).
    """
    lines = [
        f"# {name}: {len(boxes)} axis-aligned box(es), metres (written by physplan_tamp.meshes.box_obj)",
        f"o {name}",
    ]
    faces = ((1, 3, 2, 0), (6, 7, 5, 4), (4, 5, 1, 0), (3, 7, 6, 2), (2, 6, 4, 0), (5, 7, 3, 1))
    for k, (low, high) in enumerate(boxes):
        for x in (low[0], high[0]):
            for y in (low[1], high[1]):
                for z in (low[2], high[2]):
                    lines.append(f"v {x:.6f} {y:.6f} {z:.6f}")
        base = 8 * k + 1
        for a, b, c, d in faces:
            lines.append(f"f {base + a} {base + b} {base + c}")
            lines.append(f"f {base + a} {base + c} {base + d}")
    return "\n".join(lines) + "\n"
