"""PDDL objects → scene bodies, by name rules that hold for every size of a problem."""

from __future__ import annotations

import shutil
from collections.abc import Callable
from pathlib import Path

import pytest
from physplan.errors import ScenarioError
from physplan_tamp import (
    BenchmarkFiles,
    MatchRule,
    TampProblem,
    find_problems,
    load_tamp_problem,
    map_objects,
    read_scene,
)
from physplan_tamp.mapping import name_tokens


@pytest.mark.parametrize(
    ("name", "words", "numbers"),
    [
        ("stick_red10", ("stick", "red"), (10,)),
        ("cubeA", ("cube", "a"), ()),
        ("red-tray", ("red", "tray"), ()),
        ("d1", ("d",), (1,)),
        ("rs14", ("rs",), (14,)),
        ("table_ceiling", ("table", "ceiling"), ()),
    ],
)
def test_name_tokens(name: str, words: tuple[str, ...], numbers: tuple[int, ...]) -> None:
    assert name_tokens(name) == (words, numbers)


def test_hanoi3(bundled: dict[str, BenchmarkFiles], load: Callable[[BenchmarkFiles], TampProblem]) -> None:
    mapping = load(bundled["hanoi3"]).mapping
    assert mapping.bodies() == {
        "peg1": "peg1",
        "peg2": "peg2",
        "peg3": "peg3",
        "d1": "disc1",
        "d2": "disc2",
        "d3": "disc3",
    }
    assert {e.pddl: e.rule for e in mapping.mapped}["d1"] is MatchRule.ABBREVIATION
    assert mapping.unmapped == ()
    assert mapping.scene_only == ("table",)


def test_the_pegs_keep_the_benchmarks_order(
    bundled: dict[str, BenchmarkFiles], load: Callable[[BenchmarkFiles], TampProblem]
) -> None:
    """peg1 is where the discs start, in the PDDL and in the scene; the goal peg3 is the third rod."""
    problem = load(bundled["hanoi3"])
    assert problem.start.support_of("disc3") == problem.mapping.body("peg1")
    rods = [o.name for o in problem.scene.objects if o.mesh_name == "rod.obj"]
    assert rods == ["peg1", "peg2", "peg3"]


def test_blocksworld_c(bundled: dict[str, BenchmarkFiles], load: Callable[[BenchmarkFiles], TampProblem]) -> None:
    mapping = load(bundled["blocksworldC"]).mapping
    assert mapping.bodies() == {
        "table": "table",
        "red-tray": "red_tray",
        "blue-tray": "blue_tray",
        "a": "block_a",
        "b": "block_b",
        "c": "block_c",
    }
    assert mapping.scene_only == ("table_ceiling",)


def test_nonmono(bundled: dict[str, BenchmarkFiles], load: Callable[[BenchmarkFiles], TampProblem]) -> None:
    mapping = load(bundled["nonmono"]).mapping
    bodies = mapping.bodies()
    assert bodies["rs1"] == "stick_red1"
    assert bodies["bs4"] == "stick_blue4"
    assert bodies["gs2"] == "stick_green2"
    assert bodies["rt3"] == "target_red3"
    assert bodies["bt1"] == "target_blue1"
    assert bodies["gt3"] == "target_green3"
    assert bodies["table2"] == "table2"
    assert len(bodies) == 24
    assert mapping.scene_only == ("split1", "split2", "arena")


def test_every_upstream_problem_maps_completely(upstream_tree: Path) -> None:
    found = find_problems(upstream_tree)
    assert sorted(f.name for f in found) == sorted(
        [*(f"hanoi{n}" for n in (3, 4, 5, 6)), *(f"blocksworld{c}" for c in "CDEFGHIJ"), "clutter", "nonmono"]
    )
    for files in found:
        problem = load_tamp_problem(files.xml, files.problem)
        mapping = problem.mapping
        assert mapping.unmapped == (), files.name
        if files.name.startswith("hanoi"):
            count = int(files.name[-1])
            assert {f"d{i}": f"disc{i}" for i in range(1, count + 1)}.items() <= mapping.bodies().items()
        if files.name.startswith("blocksworld"):
            last = files.name[-1].lower()
            assert mapping.body(last) == f"block_{last}"
        if files.name == "clutter":
            assert mapping.body("rs14") == "stick_red14"
            assert mapping.body("table4") == "table4"


def test_a_unique_mesh_name_is_a_second_name(bundled: dict[str, BenchmarkFiles]) -> None:
    scene = read_scene(bundled["blocksworldC"].xml)
    mapping = map_objects(["cubeB", "tray-blue"], scene)
    assert mapping.bodies() == {"cubeB": "block_b", "tray-blue": "blue_tray"}
    assert {e.pddl: (e.via, e.rule) for e in mapping.mapped} == {
        "cubeB": ("cubeB", MatchRule.SAME_NAME),  # the mesh file cubeB.obj
        "tray-blue": ("tray_blue", MatchRule.SAME_NAME),  # tray_blue.obj, before the words of blue_tray
    }
    shared = read_scene(bundled["hanoi3"].xml)
    assert map_objects(["rod2"], shared).unmapped == ("rod2",)  # rod.obj belongs to three pegs: no second name


def test_the_more_complete_abbreviation_wins(bundled: dict[str, BenchmarkFiles]) -> None:
    scene = read_scene(bundled["nonmono"].xml)
    # 'a' spells the word of no body whole; 'arena' starts with it
    assert map_objects(["a"], scene).bodies() == {"a": "arena"}
    blocks = read_scene(bundled["blocksworldC"].xml)
    assert map_objects(["a"], blocks).bodies() == {"a": "block_a"}


def test_an_unmapped_object_is_named_with_the_bodies(bundled: dict[str, BenchmarkFiles]) -> None:
    scene = read_scene(bundled["hanoi3"].xml)
    mapping = map_objects(["peg1", "d1", "x"], scene)
    assert mapping.unmapped == ("x",)
    assert mapping.messages == (
        "PDDL object 'x' has no body in hanoi3.xml; bodies: disc1, disc2, disc3, table, peg1, peg2, peg3",
    )


def test_an_ambiguous_object_is_unmapped(bundled: dict[str, BenchmarkFiles]) -> None:
    scene = read_scene(bundled["nonmono"].xml)
    mapping = map_objects(["s1"], scene)  # stick_red1, stick_blue1 or stick_green1?
    assert mapping.unmapped == ("s1",)
    assert mapping.messages[0].startswith("PDDL object 's1' names several bodies of nonmono.xml equally well:")


def test_unmapped_pddl_object_is_a_one_line_error(tmp_path: Path, bundled: dict[str, BenchmarkFiles]) -> None:
    source = Path(bundled["hanoi3"].problem)
    shutil.copyfile(source.with_name("hanoi.pddl"), tmp_path / "hanoi.pddl")
    problem = tmp_path / "hanoi_pb_3.pddl"
    problem.write_text(
        source.read_text(encoding="utf-8").replace(
            "(:objects peg1 peg2 peg3 d1 d2 d3)", "(:objects peg1 peg2 peg3 d1 d2 d3 x)"
        ),
        encoding="utf-8",
    )
    with pytest.raises(ScenarioError) as error:
        load_tamp_problem(bundled["hanoi3"].xml, problem)
    assert str(error.value) == (
        f"{problem}: PDDL object 'x': has no body in hanoi3.xml; bodies: disc1, disc2, disc3, table, peg1, peg2, peg3"
    )
    lenient = load_tamp_problem(bundled["hanoi3"].xml, problem, require_mapping=False)
    assert lenient.mapping.unmapped == ("x",)
