"""A user adds an action or a predicate in Turtle, without code."""

from __future__ import annotations

from pathlib import Path

import physplan
import pytest
from physplan.knowledge.load import bundled_scenarios
from physplan.knowledge.pddl_export import domain_text

EXTRA = """
@prefix pd: <https://w3id.org/physplan/paper-domain#> .
@prefix xsd: <http://www.w3.org/2001/XMLSchema#> .

# A new predicate and a new action: the robot may "inspect" a region it reached, unless it
# already did; static facts say which regions are worth inspecting.
:inspected a pp:Predicate ; pp:arity 1 ; pp:argType1 pp:Region .
:worth a pp:Predicate ; pp:arity 1 ; pp:argType1 pp:Region .
:inspect a pp:ActionSchema ; pp:motionKind "none" ;
    pp:parameter :inspect-r, :inspect-g, :inspect-p ;
    pp:precondition :inspect-pre1, :inspect-pre2, :inspect-pre3 ;
    pp:addEffect :inspect-add1 .
:inspect-r a pp:Parameter ; pp:paramIndex 1 ; pp:varName "?r" ; pp:paramType pp:Robot ; pp:role "robot" .
:inspect-g a pp:Parameter ; pp:paramIndex 2 ; pp:varName "?g" ; pp:paramType pp:Region .
:inspect-p a pp:Parameter ; pp:paramIndex 3 ; pp:varName "?p" ; pp:paramType pp:Path .
:inspect-pre1 a pp:Atom ; pp:predicate pd:at ; pp:arg1 :inspect-r ; pp:arg2 :inspect-g ; pp:arg3 :inspect-p .
:inspect-pre2 a pp:Atom ; pp:predicate :inspected ; pp:arg1 :inspect-g ; pp:negated true .
:inspect-pre3 a pp:Atom ; pp:predicate :worth ; pp:arg1 :inspect-g .
:inspect-add1 a pp:Atom ; pp:predicate :inspected ; pp:arg1 :inspect-g .

:goal-is-worth a pp:StaticFact ; pp:statement :goal-is-worth-atom .
:goal-is-worth-atom a pp:Atom ; pp:predicate :worth ; pp:arg1 :goal .
"""


def _extended(tmp_path: Path) -> Path:
    path = tmp_path / "extended.ttl"
    path.write_text(bundled_scenarios()["two-rooms"].read_text() + EXTRA)
    return path


def test_new_action_and_predicates_appear_in_the_domain(tmp_path: Path) -> None:
    scenario = physplan.load_scenario(_extended(tmp_path))
    names = [a.name for a in scenario.domain.actions]
    assert names == ["inspect", "move", "push"]
    inspect = scenario.domain.action("inspect")
    assert [(p.name, p.type) for p in inspect.parameters] == [("?r", "robot"), ("?g", "region"), ("?p", "path")]
    assert [str(a) for a in inspect.preconditions] == ["(at ?r ?g ?p)", "(worth ?g)"]
    assert [str(a) for a in inspect.negative_preconditions] == ["(inspected ?g)"]
    assert [str(a) for a in inspect.add] == ["(inspected ?g)"]
    assert inspect.kind is None
    assert {p.name: p.types for p in scenario.domain.predicates}["worth"] == ("region",)
    assert "(worth goal)" in [str(a) for a in scenario.problem.init]
    assert ":negative-preconditions" in domain_text(scenario.domain)


def test_extended_scenario_validates_clean(tmp_path: Path, physplan_cli) -> None:
    result = physplan_cli("validate", str(_extended(tmp_path)))
    assert result.exit_code == 0, result.output


def test_constants_in_schemas_become_domain_constants(tmp_path: Path) -> None:
    path = tmp_path / "constant.ttl"
    path.write_text(
        bundled_scenarios()["two-rooms"].read_text()
        + """
@prefix pd: <https://w3id.org/physplan/paper-domain#> .
:wave a pp:ActionSchema ; pp:parameter :wave-r ; pp:precondition :wave-pre1 .
:wave-r a pp:Parameter ; pp:paramIndex 1 ; pp:varName "?r" ; pp:paramType pp:Robot .
:wave-pre1 a pp:Atom ; pp:predicate pd:has-access ; pp:arg1 :wave-r ; pp:arg2 :p1 .
"""
    )
    scenario = physplan.load_scenario(path)
    assert [str(a) for a in scenario.domain.action("wave").preconditions] == ["(has-access ?r p1)"]
    assert [(c.name, c.type) for c in scenario.domain.constants] == [("p1", "path")]
    text = domain_text(scenario.domain)
    assert "(:constants p1 - path)" in text
    from physplan.knowledge.pddl_export import problem_text

    assert " p1 " not in problem_text(scenario.problem, scenario.domain).split("(:init")[0]


def test_user_subclasses_are_understood(tmp_path: Path) -> None:
    """A class the user derives from a physplan class is read through rdfs:subClassOf."""
    text = bundled_scenarios()["two-rooms"].read_text().replace(":box_c a pp:ManipulatableObject", ":box_c a :Crate")
    path = tmp_path / "crate.ttl"
    path.write_text(text + "\n:Crate a owl:Class ; rdfs:subClassOf pp:ManipulatableObject .\n")
    scenario, original = physplan.load_scenario(path), physplan.load_scenario("two-rooms")
    assert scenario.problem.objects == original.problem.objects
    assert scenario.problem.init == original.problem.init
    assert scenario.world == original.world


def test_static_fact_about_an_unknown_object(tmp_path: Path) -> None:
    from physplan.errors import ScenarioError

    text = (
        _extended(tmp_path)
        .read_text()
        .replace(
            ":goal-is-worth-atom a pp:Atom ; pp:predicate :worth ; pp:arg1 :goal .",
            ":goal-is-worth-atom a pp:Atom ; pp:predicate :worth ; pp:arg1 :gaol .",
        )
    )
    path = tmp_path / "typo.ttl"
    path.write_text(text)
    with pytest.raises(ScenarioError, match=r"\(worth gaol\): static fact names 'gaol', which is not an object"):
        physplan.load_scenario(path)
