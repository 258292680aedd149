"""The PDDL knowledge source: what it reads, and how it reports what it cannot."""

from __future__ import annotations

import shutil
from pathlib import Path

import physplan
import pytest
from physplan.errors import PhysplanError, ScenarioError
from physplan.knowledge.pairs import load_domain_problem
from physplan.models import Atom
from physplan_pddl.reader import parse_domain, parse_problem
from physplan_pddl.source import PddlKnowledgeSource

FIXTURES = Path(__file__).parents[2] / "fixtures" / "pddl"

DOMAIN = """(define (domain d)
  (:requirements :strips :typing :negative-preconditions)
  (:types thing - object place)
  (:predicates (at ?t - thing ?p - place) (ready))
  (:action go
    :parameters (?t - thing ?from ?to - place)
    :precondition (and (at ?t ?from) (not (at ?t ?to)) (ready))
    :effect (and (at ?t ?to) (not (at ?t ?from)))))
"""

PROBLEM = """(define (problem p) (:domain d)
  (:objects box - thing a b - place)
  (:init (at box a) (ready))
  (:goal (at box b)))
"""


def source() -> PddlKnowledgeSource:
    return PddlKnowledgeSource()


def write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.write_text(text, encoding="utf-8")
    return path


def test_two_rooms_is_the_papers_domain() -> None:
    scenario = source().load(FIXTURES / "two-rooms" / "problem.pddl")
    assert scenario.world is None
    assert scenario.knowledge == "pddl"
    assert scenario.id == "two-rooms"
    domain, problem = scenario.domain, scenario.problem
    assert {t.name for t in domain.types} == {"robot", "box", "region", "path"}
    assert {p.name for p in domain.predicates} == {
        "has-access",
        "at",
        "in",
        "manip-region",
        "opens",
        "starts-at",
        "leads-to",
    }
    push = domain.action("push")
    assert [p.name for p in push.parameters] == ["?r", "?o", "?m", "?c", "?pa", "?pt"]
    assert [str(a) for a in push.add] == ["(has-access ?r ?pa)"]
    assert [str(a) for a in push.delete] == ["(in ?o ?c)"]
    assert problem.goal == (
        (Atom(predicate="at", args=("robot", "goal", "p4")),),
        (Atom(predicate="at", args=("robot", "goal", "p5")),),
    )
    assert len(problem.init) == 21


def test_typing_negative_preconditions_and_zero_ary() -> None:
    domain = parse_domain(DOMAIN, "d.pddl")
    go = domain.action("go")
    assert [(p.name, p.type) for p in go.parameters] == [("?t", "thing"), ("?from", "place"), ("?to", "place")]
    assert [str(a) for a in go.negative_preconditions] == ["(at ?t ?to)"]
    assert [str(a) for a in go.preconditions] == ["(at ?t ?from)", "(ready)"]
    problem = parse_problem(PROBLEM, "p.pddl", domain)
    assert [(o.name, o.type) for o in problem.objects] == [("box", "thing"), ("a", "place"), ("b", "place")]
    assert problem.goal == ((Atom(predicate="at", args=("box", "b")),),)


def test_upper_case_keywords_and_names_are_lower_cased() -> None:
    scenario = source().load(FIXTURES / "blocks" / "probBLOCKS-4-0.pddl")
    assert scenario.domain.name == "blocks"
    assert Atom(predicate="handempty") in scenario.problem.init
    assert all(o.name == o.name.lower() for o in scenario.problem.objects)


def test_or_of_conjunctions_gives_alternatives() -> None:
    domain = parse_domain(DOMAIN, "d.pddl")
    text = PROBLEM.replace("(:goal (at box b))", "(:GOAL (OR (AND (at box b) (ready)) (at box a)))")
    problem = parse_problem(text, "p.pddl", domain)
    assert problem.goal == (
        (Atom(predicate="at", args=("box", "b")), Atom(predicate="ready")),
        (Atom(predicate="at", args=("box", "a")),),
    )


@pytest.mark.parametrize(
    "path",
    [
        "gripper/prob01.pddl",
        "blocks/probBLOCKS-6-0.pddl",
        "logistics/probLOGISTICS-4-0.pddl",
        "depot/p01.pddl",
        "doors/problem.pddl",
        "pigeons/problem.pddl",
    ],
)
def test_ipc_and_fixture_files_load(path: str) -> None:
    scenario = source().load(FIXTURES / path)
    assert scenario.problem.goal
    assert scenario.domain.actions


def test_finds_the_domain_by_name_when_not_called_domain_pddl(tmp_path: Path) -> None:
    write(tmp_path, "my-domain.pddl", DOMAIN)
    problem = write(tmp_path, "task.pddl", PROBLEM)
    scenario = source().load(problem)
    assert scenario.domain.name == "d"


def test_two_file_api_and_catalog(tmp_path: Path) -> None:
    domain = write(tmp_path, "x.pddl", DOMAIN)
    problem = write(tmp_path, "y.pddl", PROBLEM)
    assert source().load_pair(domain, problem).problem.name == "p"
    assert load_domain_problem(domain, problem).knowledge == "pddl"
    # a problem path through the catalog picks the pddl source
    shutil.copy(domain, tmp_path / "domain.pddl")
    assert physplan.load_scenario(problem).domain.name == "d"


def test_can_load_and_validate(tmp_path: Path) -> None:
    assert source().can_load(Path("a/b.PDDL"))
    assert not source().can_load(Path("a/b.ttl"))
    assert source().validate(FIXTURES / "two-rooms" / "problem.pddl") == []
    bad = write(tmp_path, "p.pddl", PROBLEM.replace("(at box a)", "(at box a"))
    write(tmp_path, "domain.pddl", DOMAIN)
    problems = source().validate(bad)
    assert len(problems) == 1
    assert "p.pddl" in problems[0]


@pytest.mark.parametrize(
    ("where", "old", "new", "message"),
    [
        ("domain", "(ready))\n  (:action", "(ready)\n  (:action", "line 4: '(' is never closed"),
        ("domain", "(and (at ?t ?to) (not", "(and (att ?t ?to) (not", "line 8: action go: unknown predicate att"),
        ("domain", "(not (at ?t ?from))", "(not (at ?t))", "line 8: action go: (at ...) has 1 arguments, at takes 2"),
        (
            "domain",
            "(ready))\n    :effect",
            "(ready ?x))\n    :effect",
            "line 7: action go: (ready ...) has 1 arguments",
        ),
        ("domain", "(at ?t ?from) (not", "(at ?u ?from) (not", "line 7: action go: undeclared parameter ?u"),
        ("domain", "?from ?to - place)", "?from ?to - spot)", "line 6: unknown type spot"),
        (
            "domain",
            "?from ?to - place)",
            "?from ?to - (either place thing))",
            "line 6: 'either' types are not supported",
        ),
        ("domain", ":negative-preconditions)", ":negative-preconditions :fluents)", "line 2: requirement :fluents"),
        (
            "domain",
            "(and (at ?t ?to) (not (at ?t ?from)))",
            "(when (ready) (at ?t ?to))",
            "line 8: action go: 'when' in the effect",
        ),
        ("problem", "(at box a) (ready)", "(at box c) (ready)", "line 3: init: unknown object c"),
        (
            "problem",
            "(at box a) (ready)",
            "(at a box) (ready)",
            "line 3: init: (at ...) argument 1 must be of type thing, but a is a place",
        ),
        (
            "problem",
            "(:goal (at box b))",
            "(:goal (at box box))",
            "line 4: goal: (at ...) argument 2 must be of type place, but box is a thing",
        ),
        ("problem", "(:domain d)", "(:domain other)", "line 1: problem is for domain other"),
        ("problem", "(:goal (at box b))", "", "line 1: problem has no (:goal ...)"),
        ("problem", "(:goal (at box b))", "(:goal (not (at box b)))", "line 4: goal: negative literals"),
        ("problem", "(ready))\n", "(ready)))\n", "line 4: unexpected '(' after the end of the definition"),
    ],
)
def test_errors_name_file_line_and_cause(tmp_path: Path, where: str, old: str, new: str, message: str) -> None:
    texts = {"domain": DOMAIN, "problem": PROBLEM}
    assert old in texts[where]
    texts[where] = texts[where].replace(old, new)
    domain = write(tmp_path, "domain.pddl", texts["domain"])
    problem = write(tmp_path, "problem.pddl", texts["problem"])
    before = (domain.read_text(), problem.read_text())
    with pytest.raises(ScenarioError) as info:
        source().load(problem)
    text = str(info.value)
    assert "\n" not in text
    assert text.startswith(str(domain if where == "domain" else problem))
    assert message in text, text
    assert (domain.read_text(), problem.read_text()) == before


def test_a_domain_file_given_as_problem_says_what_to_do() -> None:
    with pytest.raises(ScenarioError, match="is a domain file"):
        source().load(FIXTURES / "two-rooms" / "domain.pddl")


def test_missing_domain_and_missing_file(tmp_path: Path) -> None:
    problem = write(tmp_path, "problem.pddl", PROBLEM)
    with pytest.raises(ScenarioError, match="no domain file for domain 'd'"):
        source().load(problem)
    with pytest.raises(PhysplanError, match="no such file"):
        load_domain_problem(tmp_path / "nope.pddl", problem)


def test_objects_of_a_subtype_fit_an_argument_of_its_parent_type(tmp_path: Path) -> None:
    domain = write(
        tmp_path, "domain.pddl", DOMAIN.replace("(:types thing - object place)", "(:types crate - thing thing place)")
    )
    problem = write(tmp_path, "problem.pddl", PROBLEM.replace("box - thing", "box - crate"))
    scenario = source().load_pair(domain, problem)
    assert scenario.problem.init[0].args == ("box", "a")


def test_an_ill_typed_init_fact_is_one_line_exit_2_and_the_file_untouched(physplan_cli, tmp_path: Path) -> None:
    fixture = Path(__file__).parents[2] / "fixtures" / "pddl" / "two-rooms"
    text = (fixture / "problem.pddl").read_text(encoding="utf-8").replace("(in box_a m_b1)", "(in p1 m_b1)")
    problem = write(tmp_path, "problem.pddl", text)
    result = physplan_cli("plans", str(fixture / "domain.pddl"), str(problem))
    assert result.exit_code == 2
    assert result.stderr == (
        f"physplan: error: {problem}: line 11: init: (in ...) argument 1 must be of type box, but p1 is a path\n"
    )
    assert problem.read_text(encoding="utf-8") == text
