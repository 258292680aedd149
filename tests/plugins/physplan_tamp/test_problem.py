"""A whole problem read at once, the bundled copies, and what the scene itself gets wrong."""

from __future__ import annotations

import fnmatch
import shutil
import tomllib
from collections.abc import Callable
from pathlib import Path

import pytest
from physplan.models import Atom
from physplan_tamp import BenchmarkFiles, TampProblem, find_problems, load_tamp_problem

ROOT = Path(__file__).resolve().parents[3]


def test_the_bundled_problems(
    bundled: dict[str, BenchmarkFiles], load: Callable[[BenchmarkFiles], TampProblem]
) -> None:
    assert {n: (Path(f.xml).name, Path(f.problem).name) for n, f in bundled.items()} == {
        "hanoi3": ("hanoi3.xml", "hanoi_pb_3.pddl"),
        "blocksworldC": ("blocksworldC.xml", "blocksworld_pb_C.pddl"),
        "nonmono": ("nonmono.xml", "nonmono_pb.pddl"),
    }
    for files in bundled.values():
        problem = load(files)
        assert problem.name == files.name
        assert len(problem.geometries) == len(problem.scene.objects)
        assert problem.scenario.source == files.problem
        assert problem.scenario.world is None
        assert problem.scenario.description.startswith(f"TAMP benchmark problem {files.name}")
        assert {m.path for m in problem.meshes} == {o.mesh for o in problem.scene.objects}
    hanoi = load(bundled["hanoi3"])
    assert hanoi.mesh("peg2") is hanoi.mesh("peg3")
    assert hanoi.mesh("disc3").extents[0] == pytest.approx(0.1)


def test_the_bundled_files_ship_with_their_licence_and_readme(bundled_root: Path) -> None:
    assert (bundled_root / "LICENSE.pybullet-planning").read_text(encoding="utf-8").startswith("MIT License")
    readme = (bundled_root / "README.md").read_text(encoding="utf-8")
    assert "caelan/pybullet-planning" in readme
    assert "problems/tmp-benchmark-data" in readme


def test_every_bundled_file_is_package_data() -> None:
    """The pyproject globs of physplan.scenarios take every file under scenarios/tamp (so the wheel has them)."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    globs = config["tool"]["setuptools"]["package-data"]["physplan.scenarios"]
    folder = ROOT / "scenarios"
    files = [p.relative_to(folder).as_posix() for p in (folder / "tamp").rglob("*") if p.is_file()]
    assert len(files) == 61
    missing = [f for f in files if not any(fnmatch.fnmatch(f, g) and f.count("/") == g.count("/") for g in globs)]
    assert missing == []


def test_find_problems_pairs_xml_and_pddl(upstream_tree: Path) -> None:
    pairs = {f.name: Path(f.problem).name for f in find_problems(upstream_tree)}
    assert pairs["hanoi5"] == "hanoi_pb_5.pddl"
    assert pairs["blocksworldH"] == "blocksworld_pb_H.pddl"
    assert pairs["clutter"] == "clutter_pb7.pddl"  # the folder's only problem
    assert pairs["nonmono"] == "nonmono_pb.pddl"


def copy_problem(tmp_path: Path, files: BenchmarkFiles) -> tuple[Path, Path]:
    """A copy of the problem's folder; returns the copied XML and problem file."""
    folder = Path(files.problem).parent
    target = tmp_path / folder.name
    shutil.copytree(folder, target)
    return target / Path(files.xml).relative_to(folder), target / Path(files.problem).name


def test_an_attachment_the_geometry_denies_is_a_warning(tmp_path: Path, bundled: dict[str, BenchmarkFiles]) -> None:
    xml, problem = copy_problem(tmp_path, bundled["hanoi3"])
    text = xml.read_text(encoding="utf-8")
    xml.write_text(
        text.replace("0.000 0.000 1.000 0.232</pose>", "0.000 0.000 1.000 0.300</pose>", 1), encoding="utf-8"
    )
    loaded = load_tamp_problem(xml, problem)
    assert loaded.start.warnings == (
        'hanoi3.xml: <obj name="disc2"> <attachments> lists disc1, but the geometry disagrees: '
        "disc1's origin is 69 mm above disc2's placement height (tolerance 15 mm)",
    )
    assert loaded.start.support_of("disc1") == "disc2"  # the XML's word stands


def test_a_floating_block_rests_on_nothing(tmp_path: Path, bundled: dict[str, BenchmarkFiles]) -> None:
    xml, problem = copy_problem(tmp_path, bundled["blocksworldC"])
    text = xml.read_text(encoding="utf-8")
    xml.write_text(text.replace("-0.100 0.000 0.000 1.000 -0.195", "-0.100 0.000 0.000 1.000 0.000"), encoding="utf-8")
    loaded = load_tamp_problem(xml, problem)
    assert "blocksworldC.xml: moveable body block_a rests on nothing at the start" in loaded.start.warnings
    assert Atom(predicate="on-surface", args=("a", "table")) not in loaded.scenario.problem.init
    assert "(on-surface a blue-tray) does not hold in blocksworldC.xml (block_a rests on nothing); removed" in (
        loaded.start.corrections
    )
