"""physplan.knowledge.pddl_export: a Domain + Problem as PDDL text other planners accept."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from pddl.parser.domain import DomainParser
from pddl.parser.problem import ProblemParser
from pddl.requirements import Requirements
from physplan.errors import PhysplanError
from physplan.knowledge.pddl_export import domain_text, problem_text, requirements, write_pddl
from physplan.models import (
    ActionSchema,
    Atom,
    Domain,
    GroundAction,
    Parameter,
    Predicate,
    Problem,
    RoleBinding,
    TypeDeclaration,
    TypedObject,
)


def _atom(text: str) -> Atom:
    name, *args = text.strip("()").split()
    return Atom(predicate=name, args=tuple(args))


DOMAIN = Domain(
    name="lights",
    types=(
        TypeDeclaration(name="room"),
        TypeDeclaration(name="lamp"),
        TypeDeclaration(name="desk-lamp", parent="lamp"),
    ),
    predicates=(
        Predicate(name="on", types=("lamp",)),
        Predicate(name="in", types=("lamp", "room")),
        Predicate(name="ready"),
    ),
    actions=(
        ActionSchema(
            name="switch",
            parameters=(Parameter(name="?l", type="lamp"), Parameter(name="?r", type="room")),
            preconditions=(_atom("(in ?l ?r)"),),
            negative_preconditions=(_atom("(on ?l)"),),
            add=(_atom("(on ?l)"),),
            kind=None,
            roles=(RoleBinding(role="object", parameter="?l"),),
        ),
        ActionSchema(name="reset", delete=(_atom("(ready)"),)),
        ActionSchema(name="noop"),
    ),
    requirements=(":strips", ":typing"),
)


def _problem(goal: tuple[tuple[Atom, ...], ...]) -> Problem:
    return Problem(
        name="two-lamps",
        domain="lights",
        objects=(
            TypedObject(name="l1", type="lamp"),
            TypedObject(name="l2", type="desk-lamp"),
            TypedObject(name="kitchen", type="room"),
        ),
        init=(_atom("(in l1 kitchen)"), _atom("(in l2 kitchen)"), _atom("(ready)")),
        goal=goal,
    )


def _parse(domain: str, problem: str, disjunctive: bool) -> tuple[object, object]:
    limit = getattr(sys, "tracebacklimit", None)
    try:
        parsed = DomainParser()(domain)
        parser = ProblemParser()
        if disjunctive:
            # pddl 0.5.1 ignores a problem's own :requirements when it checks an `or`.
            parser._transformer._domain_transformer._extended_requirements = {Requirements.DIS_PRECONDITION}
        return parsed, parser(problem)
    finally:
        sys.tracebacklimit = limit


def test_single_goal_round_trips_through_the_pddl_package() -> None:
    problem = _problem(((_atom("(on l1)"), _atom("(on l2)")),))
    domain, parsed = _parse(domain_text(DOMAIN, problem), problem_text(problem, DOMAIN), disjunctive=False)
    assert domain.name == "lights"
    assert {a.name for a in domain.actions} == {"switch", "reset", "noop"}
    assert {p.name for p in domain.predicates} == {"on", "in", "ready"}
    assert parsed.name == "two-lamps"
    assert len(parsed.init) == 3
    assert "(:goal (and (on l1) (on l2)))" in problem_text(problem, DOMAIN)
    assert ":disjunctive-preconditions" not in domain_text(DOMAIN, problem)


def test_goal_alternatives_become_an_or() -> None:
    problem = _problem(((_atom("(on l1)"),), (_atom("(on l2)"), _atom("(ready)"))))
    text = problem_text(problem, DOMAIN)
    assert "(:goal (or\n          (and (on l1))\n          (and (on l2) (ready))))" in text
    assert ":disjunctive-preconditions" in domain_text(DOMAIN, problem)
    _, parsed = _parse(domain_text(DOMAIN, problem), text, disjunctive=True)
    assert type(parsed.goal).__name__ == "Or"


def test_domain_text_details() -> None:
    text = domain_text(DOMAIN)
    assert "(:requirements :strips :typing :negative-preconditions)" in text
    assert "(:types room lamp - object desk-lamp - lamp)" in text
    assert "(on ?x1 - lamp)" in text
    assert "(ready)" in text
    assert ":precondition (and (in ?l ?r) (not (on ?l)))" in text
    assert ":effect (on ?l))" in text
    assert ":effect (not (ready)))" in text
    assert "(:action noop\n    :parameters ()\n    :precondition (and)\n    :effect (and))" in text
    assert "; kind: none; roles: object=?l" in text
    assert requirements(DOMAIN) == (":strips", ":typing", ":negative-preconditions")


def test_objects_are_grouped_by_type() -> None:
    text = problem_text(_problem(((_atom("(ready)"),),)))
    assert "(:objects l1 - lamp l2 - desk-lamp kitchen - room)" in text


def test_write_creates_the_directory(tmp_path: Path) -> None:
    problem = _problem(((_atom("(ready)"),),))
    domain_file, problem_file = write_pddl(DOMAIN, problem, tmp_path / "a" / "b")
    assert domain_file.read_text() == domain_text(DOMAIN, problem)
    assert problem_file.read_text() == problem_text(problem, DOMAIN)


def test_write_refuses_to_overwrite(tmp_path: Path) -> None:
    problem = _problem(((_atom("(ready)"),),))
    (tmp_path / "problem.pddl").write_text("keep")
    with pytest.raises(PhysplanError, match=r"problem.pddl: already exists; use --force to overwrite"):
        write_pddl(DOMAIN, problem, tmp_path)
    assert not (tmp_path / "domain.pddl").exists()
    assert (tmp_path / "problem.pddl").read_text() == "keep"
    write_pddl(DOMAIN, problem, tmp_path, force=True)
    assert (tmp_path / "problem.pddl").read_text().startswith("(define (problem two-lamps)")


def test_write_into_a_file_is_an_error(tmp_path: Path) -> None:
    target = tmp_path / "file"
    target.write_text("x")
    with pytest.raises(PhysplanError, match="exists and is not a directory"):
        write_pddl(DOMAIN, _problem(((_atom("(ready)"),),)), target)


CLASHING = Domain(
    name="clash",
    types=(TypeDeclaration(name="robot"), TypeDeclaration(name="go"), TypeDeclaration(name="robot-type")),
    predicates=(Predicate(name="go", types=("robot",)), Predicate(name="at", types=("robot", "go"))),
    actions=(
        ActionSchema(
            name="go",
            parameters=(Parameter(name="?r", type="robot"), Parameter(name="?p", type="go")),
            add=(_atom("(go ?r)"), _atom("(at ?r ?p)")),
        ),
    ),
)
CLASHING_PROBLEM = Problem(
    name="p",
    domain="clash",
    objects=(TypedObject(name="robot", type="robot"), TypedObject(name="at", type="go")),
    goal=((_atom("(at robot at)"),),),
)


def test_names_used_twice_are_renamed_by_precedence_consistently_in_both_files() -> None:
    from physplan.knowledge.pddl_export import pddl_names

    names = pddl_names(CLASHING, CLASHING_PROBLEM)
    # objects keep their names, then actions, predicates, types; suffixes avoid every other name
    assert names.object("robot") == "robot"
    assert names.object("at") == "at"
    assert names.action("go") == "go"
    assert names.predicate("go") == "go-pred"
    assert names.predicate("at") == "at-pred"
    assert names.type("robot") == "robot-type-2"  # "robot-type" is already a type
    assert names.type("robot-type") == "robot-type"
    assert names.type("go") == "go-type"
    domain, problem = domain_text(CLASHING, CLASHING_PROBLEM), problem_text(CLASHING_PROBLEM, CLASHING)
    assert "(:types robot-type-2 go-type robot-type - object)" in domain
    assert "(go-pred ?x1 - robot-type-2)" in domain
    assert ":parameters (?r - robot-type-2 ?p - go-type)" in domain
    assert ":effect (and (go-pred ?r) (at-pred ?r ?p)))" in domain
    assert "(:objects robot - robot-type-2 at - go-type)" in problem
    assert "(:goal (at-pred robot at))" in problem
    assert names.ground_action_from_pddl("GO", ["Robot", "at"]) == GroundAction(name="go", args=("robot", "at"))


def test_names_without_clashes_are_unchanged() -> None:
    from physplan.knowledge.pddl_export import pddl_names

    problem = _problem(((_atom("(ready)"),),))
    names = pddl_names(DOMAIN, problem)
    for kind in (names.objects, names.actions, names.predicates, names.types):
        assert all(k == v for k, v in kind.items())
