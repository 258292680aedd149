"""The meshes, as trimesh reads them: sizes the benchmark implies, and errors naming the file."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import pytest
import trimesh
from physplan.errors import ScenarioError
from physplan_tamp import BenchmarkFiles, load_mesh, load_meshes, load_trimesh, read_scene


def test_hanoi_meshes_have_the_sizes_the_scene_implies(bundled: dict[str, BenchmarkFiles]) -> None:
    scene = read_scene(bundled["hanoi3"].xml)
    meshes = load_meshes(scene)
    assert set(meshes) == set(scene.names)
    widths = [meshes[f"disc{i}"].extents[0] for i in (1, 2, 3)]
    assert widths == pytest.approx([0.06, 0.08, 0.10])
    disc = meshes["disc1"]
    assert disc.bounds_min[2] == pytest.approx(0.0)  # a disc's origin is its bottom
    assert disc.bounds_max[2] == pytest.approx(0.125)
    assert not disc.watertight  # the handle is a separate open shell
    assert disc.center_of_mass is None
    assert disc.mass_centre == disc.centroid
    peg = meshes["peg1"]
    assert peg.watertight
    assert peg.convex
    assert peg.extents == pytest.approx((0.03, 0.03, 0.06))
    assert peg.volume == pytest.approx(math.pi * 0.015**2 * 0.06, rel=0.05)  # a 12-sided prism
    assert peg.center_of_mass is not None
    assert peg.center_of_mass[2] == pytest.approx(0.03)
    # three pegs share one file, read once
    assert meshes["peg1"] is meshes["peg2"] is meshes["peg3"]
    assert len(peg.faces) == 44
    assert all(0 <= i < len(peg.vertices) for face in peg.faces for i in face)


def test_blocks_are_8_cm_cubes_with_the_origin_at_the_bottom(bundled: dict[str, BenchmarkFiles]) -> None:
    meshes = load_meshes(read_scene(bundled["blocksworldC"].xml))
    for block in ("block_a", "block_b", "block_c"):
        assert meshes[block].extents == pytest.approx((0.08, 0.08, 0.08), abs=1e-3)
        assert meshes[block].bounds_min[2] == pytest.approx(0.0, abs=1e-3)
    assert meshes["blue_tray"].extents == pytest.approx((0.3, 0.3, 0.001))
    assert meshes["blue_tray"].convex


def test_every_upstream_mesh_loads(upstream_tree: Path) -> None:
    paths = sorted({*upstream_tree.rglob("*.obj")})
    assert len(paths) == 40  # as upstream has them
    for path in paths:
        info = load_mesh(path)
        assert info.volume > 0
        assert all(low < high for low, high in zip(info.bounds_min, info.bounds_max, strict=True))


def test_the_physics_layer_gets_a_trimesh(bundled: dict[str, BenchmarkFiles]) -> None:
    scene = read_scene(bundled["nonmono"].xml)
    mesh = load_trimesh(scene.object("table1").mesh)
    assert isinstance(mesh, trimesh.Trimesh)
    assert mesh.bounds[1][2] == pytest.approx(0.765)


def test_a_mesh_without_its_mtl_file_still_loads(tmp_path: Path, bundled: dict[str, BenchmarkFiles]) -> None:
    source = Path(read_scene(bundled["hanoi3"].xml).object("peg1").mesh)
    copy = tmp_path / "rod.obj"
    shutil.copyfile(source, copy)
    assert load_mesh(copy).extents == pytest.approx((0.03, 0.03, 0.06))


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("v 0 0 0\nv 1 0 0\nf 1 2 3\n", "trimesh cannot read the mesh: IndexError"),
        ("this is not a mesh\n", "holds no triangle"),
        ("", "holds no triangle"),
    ],
)
def test_bad_mesh_names_the_file(tmp_path: Path, content: str, message: str) -> None:
    path = tmp_path / "broken.obj"
    path.write_text(content, encoding="utf-8")
    with pytest.raises(ScenarioError) as error:
        load_mesh(path)
    text = str(error.value)
    assert "\n" not in text
    assert text.startswith(f"{path}: ")
    assert message in text


def test_a_bad_mesh_in_a_scene_names_the_body(tmp_path: Path, bundled: dict[str, BenchmarkFiles]) -> None:
    source = Path(bundled["hanoi3"].xml)
    folder = tmp_path / "problem1"
    shutil.copytree(source.parents[1], folder)
    (folder / "hanoi_meshes" / "rod.obj").write_text("v 0 0 0\n", encoding="utf-8")
    scene = read_scene(folder / "hanoi_xml" / "hanoi3.xml")
    with pytest.raises(ScenarioError) as error:
        load_meshes(scene)
    text = str(error.value)
    assert text.startswith(f"{folder / 'hanoi_meshes' / 'rod.obj'}: holds no triangle")
    assert "(the <geom> of body 'peg1' in hanoi3.xml)" in text
