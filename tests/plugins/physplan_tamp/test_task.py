"""The benchmark's PDDL, read by physplan's PDDL reader after the repairs the published files need."""

from __future__ import annotations

import shutil
from pathlib import Path

import physplan
import pytest
from physplan.errors import ScenarioError
from physplan.models import Atom
from physplan_tamp import BenchmarkFiles, load_task
from physplan_tamp.task import find_domain, is_domain_file


def test_hanoi_needs_no_repair(bundled: dict[str, BenchmarkFiles]) -> None:
    task = load_task(bundled["hanoi3"].problem)
    assert task.repairs == ()
    assert task.dropped == ()
    assert Path(task.domain_file).name == "hanoi.pddl"
    assert task.scenario.source == bundled["hanoi3"].problem
    assert task.scenario.problem.name == "hanoi3"
    assert Atom(predicate="on", args=("d3", "peg1")) in task.scenario.problem.init


def test_the_published_blocksworld_c_is_refused_as_it_is(bundled: dict[str, BenchmarkFiles]) -> None:
    with pytest.raises(ScenarioError, match="'\\(' is never closed"):
        physplan.load_scenario(bundled["blocksworldC"].problem)


def test_blocksworld_c_repairs(bundled: dict[str, BenchmarkFiles]) -> None:
    task = load_task(bundled["blocksworldC"].problem)
    assert task.repairs == (
        "blocksworld.pddl: types objs, surface used from line 3 but not declared; "
        "read with '(:types objs surface)' and ':typing' added",
        "blocksworld_pb_C.pddl: the '(define' on line 1 is never closed; read with ')' added at the end",
    )
    (dropped,) = task.dropped
    assert dropped.atom == Atom(predicate="clear", args=("d",))
    assert dropped.unknown == ("d",)
    assert dropped.line == 8
    assert dropped.sentence == (
        "blocksworld_pb_C.pddl: line 8: initial fact (clear d) names 'd', which the problem does not declare; left out"
    )
    problem = task.scenario.problem
    assert {o.name: o.type for o in problem.objects} == {
        "table": "surface",
        "red-tray": "surface",
        "blue-tray": "surface",
        "a": "objs",
        "b": "objs",
        "c": "objs",
    }
    assert len(problem.goal) == 3  # the (or ...) stays three alternatives
    assert {str(a) for a in problem.goal[2]} == {"(on-surface a red-tray)", "(on c b)", "(on b a)"}


def test_nonmono_repairs(bundled: dict[str, BenchmarkFiles]) -> None:
    task = load_task(bundled["nonmono"].problem)
    assert [r.split(":")[0] for r in task.repairs] == ["nonmono.pddl", "nonmono_pb.pddl"]
    assert task.scenario.domain.name == "clutter"
    assert len(task.scenario.problem.objects) == 24


def test_upstream_problems_read(upstream_tree: Path) -> None:
    problems = [p for p in sorted(upstream_tree.rglob("*.pddl")) if not is_domain_file(p)]
    assert len(problems) == 14
    for problem in problems:
        task = load_task(problem)
        assert task.scenario.problem.goal
        assert task.dropped == () or problem.name == "blocksworld_pb_C.pddl"


def test_domain_is_found_beside_the_problem(bundled: dict[str, BenchmarkFiles]) -> None:
    assert find_domain(bundled["nonmono"].problem).name == "nonmono.pddl"  # defines (domain clutter)
    assert is_domain_file(find_domain(bundled["hanoi3"].problem))


def test_an_explicit_domain_is_used(tmp_path: Path, bundled: dict[str, BenchmarkFiles]) -> None:
    problem = tmp_path / "p.pddl"
    shutil.copyfile(bundled["hanoi3"].problem, problem)
    with pytest.raises(ScenarioError, match="no domain file for domain 'hanoi'"):
        load_task(problem)
    domain = Path(bundled["hanoi3"].problem).with_name("hanoi.pddl")
    assert load_task(problem, domain).domain_file == str(domain)


def test_other_errors_name_the_original_file_and_line(tmp_path: Path, bundled: dict[str, BenchmarkFiles]) -> None:
    source = Path(bundled["blocksworldC"].problem)
    shutil.copyfile(source.with_name("blocksworld.pddl"), tmp_path / "blocksworld.pddl")
    text = source.read_text(encoding="utf-8").replace("(:goal (or", "(:goal (either")
    problem = tmp_path / "blocksworld_pb_C.pddl"
    problem.write_text(text, encoding="utf-8")
    with pytest.raises(ScenarioError) as error:
        load_task(problem)
    message = str(error.value)
    assert message.startswith(f"{problem}: line ")
    assert "physplan-tamp-" not in message  # not the temporary copy


def test_a_domain_with_a_types_section_gets_the_missing_types(tmp_path: Path) -> None:
    (tmp_path / "domain.pddl").write_text(
        "(define (domain d) (:requirements :strips :typing) (:types thing)\n (:predicates (at ?t - thing ?p - place)))",
        encoding="utf-8",
    )
    (tmp_path / "p.pddl").write_text(
        "(define (problem p) (:domain d) (:objects x - thing y - place) (:init (at x y)) (:goal (at x y)))",
        encoding="utf-8",
    )
    task = load_task(tmp_path / "p.pddl")
    assert task.repairs == (
        "domain.pddl: type place used from line 2 but not declared; read with '(:types place)' added",
    )
    assert [t.name for t in task.scenario.domain.types] == ["thing", "place"]
