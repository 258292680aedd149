"""The start state derived from the scene, and the corrections to each problem's published ``:init``."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import physplan
from physplan.models import Atom
from physplan_tamp import BenchmarkFiles, TampProblem, find_problems, load_tamp_problem


def facts(*texts: str) -> set[Atom]:
    result = set()
    for text in texts:
        predicate, *args = text.strip("()").split()
        result.add(Atom(predicate=predicate, args=tuple(args)))
    return result


def test_hanoi3_agrees_with_its_scene(
    bundled: dict[str, BenchmarkFiles], load: Callable[[BenchmarkFiles], TampProblem]
) -> None:
    problem = load(bundled["hanoi3"])
    assert problem.corrections == ()
    assert problem.start.warnings == ()
    assert set(problem.start.init) == set(problem.task.scenario.problem.init)
    assert facts("(on d3 peg1)", "(on d2 d3)", "(on d1 d2)", "(clear d1)", "(clear peg2)", "(clear peg3)") <= set(
        problem.start.derived
    )
    # (smaller X Y): Y may go on X; d1 is the smallest disc, pegs carry any disc
    smaller = {a for a in problem.start.derived if a.predicate == "smaller"}
    assert facts("(smaller d2 d1)", "(smaller d3 d1)", "(smaller d3 d2)", "(smaller peg2 d3)") <= smaller
    assert not facts("(smaller d1 d2)", "(smaller d1 d1)", "(smaller peg1 peg2)") & smaller
    assert len(smaller) == 12
    supports = {s.body: (s.support, s.by) for s in problem.start.supports}
    assert supports["disc3"] == ("peg1", "geometry")  # the pegs have no <attachments>
    assert supports["disc1"] == ("disc2", "attachments")


def test_blocksworld_c_corrections(
    bundled: dict[str, BenchmarkFiles], load: Callable[[BenchmarkFiles], TampProblem]
) -> None:
    problem = load(bundled["blocksworldC"])
    corrections = problem.start.corrections
    assert corrections[0] == (
        "blocksworld_pb_C.pddl line 8: (clear d) names 'd': no body of blocksworldC.xml matches it and "
        "the problem declares no such object; removed"
    )
    assert (
        "(clear b) holds in blocksworldC.xml (nothing rests on block_b) but the problem lacks it; added" in corrections
    )
    assert (
        "(on-surface a blue-tray) does not hold in blocksworldC.xml (block_a rests on table, not on blue_tray); removed"
        in corrections
    )
    assert len(corrections) == 8
    assert set(problem.scenario.problem.init) == facts(
        "(on-surface a table)",
        "(on-surface b blue-tray)",
        "(on-surface c red-tray)",
        "(clear a)",
        "(clear b)",
        "(clear c)",
        "(arm-empty)",
    )
    # the goal alternatives are kept as the problem gives them
    assert problem.scenario.problem.goal == problem.task.scenario.problem.goal
    assert len(problem.scenario.problem.goal) == 3
    # and every change, the repairs to read the files first
    assert problem.corrections[:2] == problem.task.repairs


def test_the_corrected_blocksworld_c_can_be_planned_the_published_one_cannot(
    bundled: dict[str, BenchmarkFiles], load: Callable[[BenchmarkFiles], TampProblem]
) -> None:
    problem = load(bundled["blocksworldC"])
    assert physplan.plan_all(problem.task.scenario, max_plans=1).status == "unsolvable"  # b is never clear
    plans = physplan.plan_all(problem.scenario, max_plans=3)
    assert plans.status == "solved"
    assert [str(a) for a in plans.plans[0].actions] == [
        "(pickup b blue-tray)",
        "(stack b a)",
        "(pickup c red-tray)",
        "(stack c b)",
    ]


def test_nonmono_agrees_with_its_scene(
    bundled: dict[str, BenchmarkFiles], load: Callable[[BenchmarkFiles], TampProblem]
) -> None:
    problem = load(bundled["nonmono"])
    assert problem.start.corrections == ()
    assert problem.start.warnings == ()
    assert problem.start.support_of("stick_red1") == "target_red1"
    assert problem.start.support_of("target_red1") == "table1"
    assert all(s.contact is not None and s.contact.holds for s in problem.start.supports if s.support)


def test_upstream_larger_sizes(upstream_tree: Path) -> None:
    """Hanoi 4-6 agree with their scenes; Blocksworld D-J put the three bottom blocks elsewhere than their scenes."""
    seen = 0
    for files in find_problems(upstream_tree):
        problem = load_tamp_problem(files.xml, files.problem)
        removed = {c.split(" does not hold")[0] for c in problem.start.corrections if c.endswith("removed")}
        added = {c.split(" holds in")[0] for c in problem.start.corrections if c.endswith("added")}
        if files.name.startswith("hanoi") or files.name in ("clutter", "nonmono"):
            assert problem.start.corrections == (), files.name
        elif files.name != "blocksworldC":
            assert removed == {"(on-surface a blue-tray)", "(on-surface b table)", "(on-surface c table)"}, files.name
            assert added == {"(on-surface a table)", "(on-surface b blue-tray)", "(on-surface c red-tray)"}, files.name
        seen += 1
    assert seen == 14


def test_clutter_has_two_pairs_of_sticks_in_one_place(upstream_tree: Path) -> None:
    (files,) = [f for f in find_problems(upstream_tree) if f.name == "clutter"]
    problem = load_tamp_problem(files.xml, files.problem)
    assert problem.start.warnings == (
        "clutter.xml: stick_blue7 and stick_red11 occupy the same space at the start (100% of the smaller one's box)",
        "clutter.xml: stick_red9 and stick_red10 occupy the same space at the start (100% of the smaller one's box)",
    )
