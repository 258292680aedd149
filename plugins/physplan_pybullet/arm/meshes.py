"""Triangle meshes from Wavefront ``.obj`` files: vertices, centroid, and a cached convex decomposition.

Bullet can simulate a *dynamic* body only with convex pieces. Given a concave
mesh, ``GEOM_MESH`` silently takes its convex hull (a cup becomes a solid
lump; stacked parts overlap and are thrown apart), and
``GEOM_FORCE_CONCAVE_TRIMESH`` works for static bodies only. A dynamic mesh
body is therefore built from a volumetric convex decomposition (pybullet's
V-HACD), which takes seconds per mesh, so the result is cached on disk under
the SHA-256 of the mesh file's bytes and the decomposition settings.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt
from physplan.errors import PhysicsError

__all__ = ["DecompositionSettings", "MeshData", "convex_decomposition", "read_obj"]


@dataclass(frozen=True)
class MeshData:
    """The geometry of one ``.obj`` file, scaled.

    :ivar vertices: (n, 3) vertex positions [m] in the mesh's own frame, scale applied.
    :ivar triangles: (m, 3) vertex indices, polygons fanned into triangles.
    :ivar centroid: centre of mass of a solid of uniform density [m]; for a mesh
        that encloses no volume (open surface), the area-weighted centroid of its surface.
    :ivar volume: enclosed volume [m³] (0 for an open surface).
    """

    vertices: npt.NDArray[np.float64]
    triangles: npt.NDArray[np.int64]
    centroid: tuple[float, float, float]
    volume: float


def read_obj(path: Path, scale: tuple[float, float, float] = (1.0, 1.0, 1.0)) -> MeshData:
    """Read the vertices and faces of a Wavefront ``.obj`` file and scale them per axis.

    Only ``v`` and ``f`` records matter (``f 1/2/3 ...`` and negative indices
    are understood); every object or group in the file is part of one mesh.

    :raises PhysicsError: when the file cannot be read or has no triangle.
    """
    try:
        text = Path(path).read_text(encoding="utf-8", errors="replace")
    except OSError as exc:
        raise PhysicsError(f"mesh {path}: cannot read it ({exc.strerror})") from None
    vertices: list[tuple[float, float, float]] = []
    triangles: list[tuple[int, int, int]] = []
    for number, line in enumerate(text.splitlines(), start=1):
        fields = line.split()
        if not fields:
            continue
        try:
            if fields[0] == "v":
                vertices.append((float(fields[1]), float(fields[2]), float(fields[3])))
            elif fields[0] == "f":
                corners = [int(field.split("/")[0]) for field in fields[1:]]
                corners = [c - 1 if c > 0 else len(vertices) + c for c in corners]
                triangles.extend((corners[0], corners[k], corners[k + 1]) for k in range(1, len(corners) - 1))
        except (IndexError, ValueError):
            raise PhysicsError(f"mesh {path}, line {number}: cannot read {line.strip()!r}") from None
    if not triangles:
        raise PhysicsError(f"mesh {path}: no faces")
    v = np.array(vertices, dtype=np.float64) * np.array(scale, dtype=np.float64)
    t = np.array(triangles, dtype=np.int64)
    if t.min() < 0 or t.max() >= len(v):
        raise PhysicsError(f"mesh {path}: a face refers to a vertex that does not exist")
    centroid, volume = _mass_centre(v, t)
    return MeshData(vertices=v, triangles=t, centroid=centroid, volume=volume)


def _mass_centre(v: npt.NDArray[np.float64], t: npt.NDArray[np.int64]) -> tuple[tuple[float, float, float], float]:
    """Volume centroid by the divergence theorem (signed tetrahedra from the origin); surface centroid if no volume."""
    a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    signed = np.einsum("ij,ij->i", a, np.cross(b, c)) / 6.0
    volume = float(signed.sum())
    extent = float(np.ptp(v, axis=0).max()) if len(v) else 0.0
    if abs(volume) > 1e-9 * max(extent, 1e-9) ** 3:
        centre = (signed[:, None] * (a + b + c) / 4.0).sum(axis=0) / volume
        return (float(centre[0]), float(centre[1]), float(centre[2])), abs(volume)
    areas = np.linalg.norm(np.cross(b - a, c - a), axis=1) / 2.0
    if areas.sum() <= 0:
        mean = v.mean(axis=0)
        return (float(mean[0]), float(mean[1]), float(mean[2])), 0.0
    centre = (areas[:, None] * (a + b + c) / 3.0).sum(axis=0) / areas.sum()
    return (float(centre[0]), float(centre[1]), float(centre[2])), 0.0


@dataclass(frozen=True)
class DecompositionSettings:
    """Settings of pybullet's V-HACD that change its result (they are part of the cache key).

    :ivar resolution: voxels of the volumetric grid (more is finer and slower).
    :ivar concavity: largest concavity a piece may keep [relative to the mesh size].

    The defaults keep Hanoi 3's stacked discs (a 5 mm wall round a socket, the disc below's handle inside)
    within 2 mm of their neighbours: at 100 000 voxels and concavity 0.0025 their pieces overlapped 15 mm
    and the stack climbed apart by 26 mm in a second; now it settles within 3 mm (18 s once for the three
    discs, then cached). Hanoi 4's wider discs still overlap 11 mm and its top disc wanders 22 mm in 3 s;
    at 1 000 000 and 0.0005 that stack stays within 5 mm, but the 120 mm disc's socket is still cut by
    the chords of 4 wall pieces to a 14.6 mm radius, less than its peg's 15 mm, and Hanoi 3's discs then
    catch on the handle below when stacked: neither setting solves Hanoi 4.
    :ivar max_vertices: most vertices per convex piece.
    """

    resolution: int = 400_000
    concavity: float = 0.001
    max_vertices: int = 64


def convex_decomposition(mesh: Path, cache_dir: Path, settings: DecompositionSettings | None = None) -> Path:
    """A ``.obj`` of convex pieces approximating ``mesh``: computed once, then read from ``cache_dir``.

    The cache file is named by the SHA-256 of the mesh file's bytes and the
    settings, so an edited mesh gets a new decomposition and renaming one does
    not. V-HACD's console output is discarded.

    :raises PhysicsError: when the mesh cannot be read or V-HACD writes nothing.
    """
    settings = settings or DecompositionSettings()
    try:
        content = Path(mesh).read_bytes()
    except OSError as exc:
        raise PhysicsError(f"mesh {mesh}: cannot read it ({exc.strerror})") from None
    key = hashlib.sha256(content)
    key.update(repr(settings).encode())
    cache_dir = Path(cache_dir)
    cache_dir.mkdir(parents=True, exist_ok=True)
    target = cache_dir / f"vhacd-{key.hexdigest()[:24]}.obj"
    if target.exists() and target.stat().st_size > 0:
        return target
    from physplan_pybullet.engine import pybullet

    partial = target.with_suffix(f".{os.getpid()}.tmp.obj")
    log = target.with_suffix(".log")
    with _quiet_stdout():
        pybullet.vhacd(
            str(mesh),
            str(partial),
            str(log),
            resolution=settings.resolution,
            concavity=settings.concavity,
            maxNumVerticesPerCH=settings.max_vertices,
        )
    if not partial.exists() or partial.stat().st_size == 0:
        raise PhysicsError(f"mesh {mesh}: V-HACD produced no convex pieces (log: {log})")
    partial.replace(target)  # atomic: a concurrent reader never sees half a file
    return target


@contextlib.contextmanager
def _quiet_stdout() -> Iterator[None]:
    """Send file descriptor 1 to /dev/null (V-HACD prints its progress from C)."""
    sys.stdout.flush()
    try:
        saved = os.dup(1)
    except OSError:
        yield
        return
    try:
        with open(os.devnull, "wb") as sink:
            os.dup2(sink.fileno(), 1)
            yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)
