"""Reading the benchmark's XML scenes: what comes out, and one test per class of bad input."""

from __future__ import annotations

import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from physplan.errors import ScenarioError
from physplan_tamp import BenchmarkFiles, GraspType, TampScene, read_scene
from physplan_tamp.scene import mesh_folders, rotation_problem


def one_line(error: pytest.ExceptionInfo[ScenarioError]) -> str:
    text = str(error.value)
    assert "\n" not in text
    return text


def hanoi_copy(tmp_path: Path, bundled: dict[str, BenchmarkFiles], edit: str, new: str) -> Path:
    """hanoi3.xml with the first ``edit`` replaced by ``new``, in a benchmark layout beside a copy of its meshes."""
    source = Path(bundled["hanoi3"].xml)
    folder = tmp_path / "problem1"
    (folder / "hanoi_xml").mkdir(parents=True)
    shutil.copytree(source.parents[1] / "hanoi_meshes", folder / "hanoi_meshes")
    text = source.read_text(encoding="utf-8")
    assert edit in text
    path = folder / "hanoi_xml" / "hanoi3.xml"
    path.write_text(text.replace(edit, new, 1), encoding="utf-8")
    return path


DISC2_POSE = (
    "<pose>1.000 0.000 0.000 0.750 0.000 1.000 0.000 0.075 0.000 0.000 1.000 0.166</pose>"  # the first <pose> of disc2
)


# --- the bundled scenes ------------------------------------------------------------------------------


def test_hanoi3_reads_every_element(bundled: dict[str, BenchmarkFiles]) -> None:
    scene = read_scene(bundled["hanoi3"].xml)
    assert scene.names == ("disc1", "disc2", "disc3", "table", "peg1", "peg2", "peg3")
    disc2 = scene.object("disc2")
    assert disc2.mesh_name == "cylinder2.obj"
    assert Path(disc2.mesh).parent.name == "hanoi_meshes"
    assert disc2.moveable is True
    assert disc2.pose == ((1, 0, 0, 0.75), (0, 1, 0, 0.075), (0, 0, 1, 0.166), (0, 0, 0, 1))
    np.testing.assert_allclose(disc2.pose_array()[:3, 3], [0.75, 0.075, 0.166])
    (grasp,) = disc2.grasps
    assert grasp.type is GraspType.SIDE
    assert grasp.axis == (0.0, 0.0, 1.0)
    assert grasp.template[2][3] == pytest.approx(0.12)
    (sop,) = disc2.stable_orientations
    assert sop.template == ((1, 0, 0), (0, 1, 0), (0, 0, 1))
    assert sop.distance == 0.0
    (region,) = disc2.regions
    assert region.is_point
    assert region.minimum == (0.0, 0.0, 0.065)
    assert disc2.attachments == ("disc1",)
    assert scene.object("disc1").regions == ()  # "no sssp needed for disc1"
    table = scene.object("table")
    assert not table.moveable
    assert not table.regions[0].is_point_xy
    assert table.regions[0].minimum == (-0.58, 0.1, 0.78)
    (robot,) = scene.robots
    assert robot.name == "pr2"
    assert robot.urdf == "models/pr2.urdf"
    assert robot.movebase is False
    assert robot.base_pose[2][3] == pytest.approx(-0.67)
    assert [(j.name, len(j.values)) for j in robot.joints] == [("torso", 1), ("left_arm", 7), ("right_arm", 7)]


def test_blocksworld_top_grasp_template_is_a_rotation(bundled: dict[str, BenchmarkFiles]) -> None:
    scene = read_scene(bundled["blocksworldC"].xml)
    block = scene.object("block_a")
    (grasp,) = block.grasps
    assert grasp.type is GraspType.TOP
    rotation = np.array(grasp.template)[:3, :3]
    assert rotation_problem(rotation) is None
    np.testing.assert_allclose(rotation @ [1, 0, 0], [0, 0, -1])  # the gripper approaches from above
    assert scene.object("table_ceiling").regions == ()


def test_nonmono_rotated_table_and_attachments(bundled: dict[str, BenchmarkFiles]) -> None:
    scene = read_scene(bundled["nonmono"].xml)
    assert len(scene.objects) == 27
    table1 = scene.object("table1")
    np.testing.assert_allclose(np.array(table1.pose)[:3, :3], [[0, -1, 0], [1, 0, 0], [0, 0, 1]])
    assert "split1" in table1.attachments
    assert scene.supporter_of("stick_red1") == ("target_red1",)
    # four sticks share one mesh file
    assert len({scene.object(f"stick_blue{i}").mesh for i in range(1, 5)}) == 1


def test_every_bundled_scene_reads(bundled: dict[str, BenchmarkFiles]) -> None:
    assert sorted(bundled) == ["blocksworldC", "hanoi3", "nonmono"]
    for files in bundled.values():
        scene = read_scene(files.xml)
        assert isinstance(scene, TampScene)
        assert all(Path(o.mesh).is_file() for o in scene.objects)


def test_upstream_scenes_read(upstream_tree: Path) -> None:
    names = []
    for xml in sorted(upstream_tree.rglob("*.xml")):
        scene = read_scene(xml)
        names.append(xml.stem)
        assert scene.objects
    expected = [f"blocksworld{c}" for c in "CDEFGHIJ"] + [f"hanoi{n}" for n in (3, 4, 5, 6)]
    assert sorted(names) == sorted([*expected, "clutter", "nonmono"])


# --- where the meshes are -------------------------------------------------------------------------------


def test_meshes_are_found_beside_the_xml_folder_or_the_xml(bundled: dict[str, BenchmarkFiles]) -> None:
    hanoi = Path(bundled["hanoi3"].xml)
    assert [f.name for f in mesh_folders(hanoi)] == ["hanoi_meshes"]
    nonmono = Path(bundled["nonmono"].xml)
    assert next(f.name for f in mesh_folders(nonmono)) == "nonmono_meshes"


def test_a_folder_the_caller_gives_is_searched(tmp_path: Path, bundled: dict[str, BenchmarkFiles]) -> None:
    xml = tmp_path / "elsewhere" / "hanoi3.xml"
    xml.parent.mkdir()
    shutil.copyfile(bundled["hanoi3"].xml, xml)
    meshes = Path(bundled["hanoi3"].xml).parents[1] / "hanoi_meshes"
    scene = read_scene(xml, mesh_dirs=meshes)
    assert Path(scene.object("peg1").mesh).parent == meshes
    with pytest.raises(ScenarioError) as error:
        read_scene(xml)
    assert "no *_meshes folder" in one_line(error)


# --- one test per class of bad input ---------------------------------------------------------------------


def test_malformed_xml(tmp_path: Path, bundled: dict[str, BenchmarkFiles]) -> None:
    path = hanoi_copy(tmp_path, bundled, "</moveable>", "</moveabel>")
    with pytest.raises(ScenarioError) as error:
        read_scene(path)
    text = one_line(error)
    assert text.startswith(f"{path}: line 8, column 26: ")
    assert "malformed XML: mismatched tag" in text


def test_wrong_matrix_size(tmp_path: Path, bundled: dict[str, BenchmarkFiles]) -> None:
    path = hanoi_copy(tmp_path, bundled, DISC2_POSE, DISC2_POSE.replace(" 0.166", ""))
    with pytest.raises(ScenarioError) as error:
        read_scene(path)
    assert one_line(error) == f'{path}: <obj name="disc2"> <pose>: 11 numbers, a 3x4 matrix needs 12'


def test_not_a_number(tmp_path: Path, bundled: dict[str, BenchmarkFiles]) -> None:
    path = hanoi_copy(tmp_path, bundled, DISC2_POSE, DISC2_POSE.replace("0.166", "0.l66"))
    with pytest.raises(ScenarioError) as error:
        read_scene(path)
    assert one_line(error) == f"{path}: <obj name=\"disc2\"> <pose>: '0.l66' is not a number"


def test_not_a_rotation(tmp_path: Path, bundled: dict[str, BenchmarkFiles]) -> None:
    skewed = DISC2_POSE.replace("<pose>1.000 0.000", "<pose>1.000 0.300")
    path = hanoi_copy(tmp_path, bundled, DISC2_POSE, skewed)
    with pytest.raises(ScenarioError) as error:
        read_scene(path)
    text = one_line(error)
    assert text.startswith(f'{path}: <obj name="disc2"> <pose>: the rotation part not a rotation')
    assert "orthonormal" in text


def test_a_reflection_is_not_a_rotation(tmp_path: Path, bundled: dict[str, BenchmarkFiles]) -> None:
    mirrored = DISC2_POSE.replace("0.000 0.000 1.000 0.166", "0.000 0.000 -1.000 0.166")
    path = hanoi_copy(tmp_path, bundled, DISC2_POSE, mirrored)
    with pytest.raises(ScenarioError) as error:
        read_scene(path)
    assert "reflection (determinant -1.000)" in one_line(error)


def test_grasp_template_not_a_rotation(tmp_path: Path, bundled: dict[str, BenchmarkFiles]) -> None:
    template = "<template>1.000 0.000 0.000 0.000 0.000 1.000 0.000 0.000 0.000 0.000 1.000 0.120</template>"
    path = hanoi_copy(tmp_path, bundled, template, template.replace("1.000 0.000 0.000 0.000 0.000", "2.0 0 0 0 0", 1))
    with pytest.raises(ScenarioError) as error:
        read_scene(path)
    assert one_line(error).startswith(f'{path}: <obj name="disc1"> <grasps> <gc type="side"> <template>: the rotation')


def test_missing_mesh(tmp_path: Path, bundled: dict[str, BenchmarkFiles]) -> None:
    path = hanoi_copy(tmp_path, bundled, "<geom>cylinder2.obj</geom>", "<geom>cylinder9.obj</geom>")
    with pytest.raises(ScenarioError) as error:
        read_scene(path)
    assert one_line(error) == (
        f"{path}: <obj name=\"disc2\"> <geom>: mesh file 'cylinder9.obj' not found (looked in hanoi_meshes/)"
    )


def test_a_mesh_outside_the_meshes_folder_is_refused(tmp_path: Path, bundled: dict[str, BenchmarkFiles]) -> None:
    path = hanoi_copy(tmp_path, bundled, "<geom>cylinder2.obj</geom>", "<geom>../hanoi_xml/hanoi3.xml</geom>")
    with pytest.raises(ScenarioError) as error:
        read_scene(path)
    assert "must be a file name inside the meshes folder" in one_line(error)


@pytest.mark.parametrize(
    "case",
    [
        (
            "<moveable>true</moveable>",
            "<moveable>yes</moveable>",
            '<obj name="disc1"> <moveable>',
            "'yes' is not a boolean; expected true or false",
        ),
        (
            '<gc type="side">',
            '<gc type="pinch">',
            '<obj name="disc1"> <grasps> <gc type="pinch">',
            "unknown grasp type 'pinch'; types: side, top",
        ),
        (
            "<moveable>true</moveable>",
            "<moveable>true</moveable><colour>red</colour>",
            '<obj name="disc1"> <colour>',
            "unknown element",
        ),
        (
            "<movebase>false</movebase>",
            "<movebase>maybe</movebase>",
            '<robot name="pr2"> <movebase>',
            "'maybe' is not a boolean",
        ),
        (
            "<name>disc1</name>\n         <geom>",
            "<name>disc2</name>\n         <geom>",
            '<obj name="disc2">',
            "a second body of that name",
        ),
        (
            "<attachments> <!-- disc1 attached to disc2 -->\n            <name>disc1</name>",
            "<attachments>\n            <name>disc7</name>",
            '<obj name="disc2"> <attachments>',
            "names 'disc7', which is no body of this scene",
        ),
        (
            "<xmin>-0.58</xmin><xmax>-0.1</xmax>",
            "<xmin>-0.1</xmin><xmax>-0.58</xmax>",
            '<obj name="table"> <sssp>',
            "xmin -0.1 m is above xmax -0.58 m",
        ),
        (
            "<axis>0.0 0.0 1.0</axis>",
            "<axis>0.0 0.0 0.0</axis>",
            '<obj name="disc1"> <grasps> <gc type="side"> <axis>',
            "is the zero vector",
        ),
        (
            "<distance>0.0</distance>",
            "<distance>none</distance>",
            '<obj name="disc1"> <sop> <distance>',
            "'none' is not a number",
        ),
        ("<geom>cylinder1.obj</geom>", "", '<obj name="disc1">', "has no <geom>"),
    ],
)
def test_unknown_or_missing_element_values(
    tmp_path: Path, bundled: dict[str, BenchmarkFiles], case: tuple[str, str, str, str]
) -> None:
    """case: the text to replace, its replacement, the element the error names, what it says."""
    edit, new, element, message = case
    path = hanoi_copy(tmp_path, bundled, edit, new)
    with pytest.raises(ScenarioError) as error:
        read_scene(path)
    text = one_line(error)
    assert text.startswith(f"{path}: {element}: "), text
    assert message in text


def test_entities_are_refused(tmp_path: Path, bundled: dict[str, BenchmarkFiles]) -> None:
    path = hanoi_copy(tmp_path, bundled, "<problem>", '<!DOCTYPE p [<!ENTITY x "y">]>\n<problem>')
    with pytest.raises(ScenarioError) as error:
        read_scene(path)
    assert "DOCTYPE or ENTITY" in one_line(error)


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError) as error:
        read_scene(tmp_path / "nope.xml")
    assert one_line(error) == f"{tmp_path / 'nope.xml'}: no such file"


# --- matrices, as a family ----------------------------------------------------------------------------------

unit = st.floats(-1, 1, allow_nan=False)


def rotation_from(q: tuple[float, float, float, float]) -> np.ndarray:
    w, x, y, z = np.array(q) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


quaternions = st.tuples(unit, unit, unit, unit).filter(lambda q: sum(v * v for v in q) > 0.01)
translations = st.tuples(*(st.floats(-5, 5, allow_nan=False),) * 3)


def pose_text(rotation: np.ndarray, translation: tuple[float, float, float], decimals: int) -> str:
    matrix = np.hstack([rotation, np.array(translation).reshape(3, 1)])
    return " ".join(f"{v:.{decimals}f}" for v in matrix.ravel())


@settings(max_examples=40, deadline=None)
@given(q=quaternions, t=translations, decimals=st.integers(3, 9))
def test_any_rotation_written_with_three_or_more_decimals_reads(
    tmp_path_factory: pytest.TempPathFactory,
    bundled: dict[str, BenchmarkFiles],
    q: tuple[float, float, float, float],
    t: tuple[float, float, float],
    decimals: int,
) -> None:
    rotation = rotation_from(q)
    text = pose_text(rotation, t, decimals)
    path = hanoi_copy(tmp_path_factory.mktemp("pose"), bundled, DISC2_POSE, f"<pose>{text}</pose>")
    pose = np.array(read_scene(path).object("disc2").pose)
    np.testing.assert_allclose(pose[:3, :3], rotation, atol=0.6 * 10**-decimals)
    np.testing.assert_allclose(pose[:3, 3], t, atol=0.6 * 10**-decimals)
    np.testing.assert_array_equal(pose[3], [0, 0, 0, 1])


@settings(max_examples=40, deadline=None)
@given(q=quaternions, scale=st.floats(1.01, 3), axis=st.integers(0, 2))
def test_a_stretched_rotation_is_refused(q: tuple[float, float, float, float], scale: float, axis: int) -> None:
    rotation = rotation_from(q)
    stretch = np.eye(3)
    stretch[axis, axis] = scale
    assert "not orthonormal" in (rotation_problem(rotation @ stretch) or "")
    assert rotation_problem(rotation) is None
    mirror = np.eye(3)
    mirror[axis, axis] = -1
    assert "reflection" in (rotation_problem(rotation @ mirror) or "")


@settings(max_examples=25, deadline=None)
@given(count=st.integers(1, 30).filter(lambda n: n != 12))
def test_any_wrong_count_of_numbers_is_named(
    tmp_path_factory: pytest.TempPathFactory, bundled: dict[str, BenchmarkFiles], count: int
) -> None:
    numbers = " ".join(["0.0"] * count)
    path = hanoi_copy(tmp_path_factory.mktemp("count"), bundled, DISC2_POSE, f"<pose>{numbers}</pose>")
    with pytest.raises(ScenarioError) as error:
        read_scene(path)
    noun = "number" if count == 1 else "numbers"
    assert one_line(error).endswith(f'<obj name="disc2"> <pose>: {count} {noun}, a 3x4 matrix needs 12')


def test_rotation_tolerance_is_three_decimals() -> None:
    angle = math.radians(45)
    written = np.round([[math.cos(angle), -math.sin(angle), 0], [math.sin(angle), math.cos(angle), 0], [0, 0, 1]], 3)
    assert rotation_problem(written) is None
    assert re.search(r"up to 0\.0\d", rotation_problem(written * 1.02) or "")
