"""The reader on what Fast Downward accepts and on hostile nesting: no recursion limit, one clear error line."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from physplan.errors import ScenarioError
from physplan.models import Atom, Domain
from physplan_pddl.reader import parse_domain, parse_problem
from physplan_pddl.source import PddlKnowledgeSource

FIXTURES = Path(__file__).parents[2] / "fixtures" / "pddl"

PREDICATES = "(at ?t - thing ?p - place) (ready) (open ?p - place)"
CONJUNCTS = ["(at ?t ?from)", "(ready)", "(not (at ?t ?to))", "(open ?to)"]


def domain_with(precondition: str, effect: str = "(and (at ?t ?to) (not (at ?t ?from)))") -> str:
    return f"""(define (domain d) (:requirements :strips :typing :negative-preconditions)
  (:types thing place) (:predicates {PREDICATES})
  (:action go :parameters (?t - thing ?from ?to - place)
    :precondition {precondition}
    :effect {effect}))
"""


def go(domain: Domain) -> tuple[list[str], list[str], list[str], list[str]]:
    action = domain.action("go")
    return (
        [str(a) for a in action.preconditions],
        [str(a) for a in action.negative_preconditions],
        [str(a) for a in action.add],
        [str(a) for a in action.delete],
    )


FLAT = go(parse_domain(domain_with("(and " + " ".join(CONJUNCTS) + ")"), "flat.pddl"))


def test_a_question_mark_starts_a_token_as_in_fast_downward() -> None:
    glued = domain_with("(and (at?t?from) (ready) (not (at ?t?to)) (open?to))").replace(
        ":parameters (?t - thing ?from ?to - place)", ":parameters (?t - thing ?from?to - place)"
    )
    assert go(parse_domain(glued, "glued.pddl")) == FLAT


def test_zenotravel_reads_and_plans() -> None:
    # its domain writes '(aircraft?a)' (line 35), which Fast Downward accepts
    scenario = PddlKnowledgeSource().load(FIXTURES / "zenotravel" / "p01.pddl")
    refuel = scenario.domain.action("refuel")
    assert "(aircraft ?a)" in [str(a) for a in refuel.preconditions]
    import physplan

    found = physplan.plan_all(scenario)
    assert found.plans
    assert found.horizon == 1


@pytest.mark.parametrize("depth", [1000, 20000])
def test_deeply_nested_conjunctions_are_flattened(depth: int) -> None:
    precondition = " ".join(CONJUNCTS[1:])
    nested = CONJUNCTS[0]
    for _ in range(depth):
        nested = f"(and {nested})"
    text = domain_with(f"(and {nested} {precondition})")
    effect = "(at ?t ?to)"
    for _ in range(depth):
        effect = f"(and {effect})"
    domain = parse_domain(
        text.replace("(and (at ?t ?to) (not (at ?t ?from)))", f"(and {effect} (not (at ?t ?from)))"), "deep.pddl"
    )
    assert go(domain) == FLAT
    goal = "(at box b)"
    for _ in range(depth):
        goal = f"(and {goal})"
    problem = parse_problem(
        f"(define (problem p) (:domain d) (:objects box - thing a b - place) (:init (at box a)) (:goal {goal}))",
        "p.pddl",
        domain,
    )
    assert problem.goal == ((Atom(predicate="at", args=("box", "b")),),)


def test_deep_nesting_of_something_wrong_is_one_line_with_the_line_number(tmp_path: Path) -> None:
    nested = "(at ?t ?nowhere)"
    for _ in range(5000):
        nested = f"(and\n{nested})"
    with pytest.raises(ScenarioError) as info:
        parse_domain(domain_with(nested), str(tmp_path / "deep.pddl"))
    text = str(info.value)
    assert "\n" not in text
    assert "undeclared parameter ?nowhere" in text
    assert "line 5004" in text  # the line the bad atom is on
    unbalanced = "(and " * 5000 + "(ready)"
    with pytest.raises(ScenarioError, match="is never closed"):
        parse_domain(domain_with(unbalanced), "unbalanced.pddl")


@st.composite
def nestings(draw: st.DrawFn) -> str:
    """The conjuncts of FLAT, each wrapped in random levels of (and ...), in random groups."""
    parts = list(CONJUNCTS)
    groups: list[str] = []
    while parts:
        size = draw(st.integers(1, len(parts)))
        group, parts = parts[:size], parts[size:]
        text = " ".join(group)
        for _ in range(draw(st.integers(0, 4))):
            text = f"(and {text})"
        if draw(st.booleans()):
            text = f"(and {text} (and))"
        groups.append(text)
    return "(and " + draw(st.sampled_from([" ", "\n", " \t "])).join(groups) + ")"


@settings(max_examples=200, deadline=None, derandomize=True)
@given(precondition=nestings())
def test_any_nesting_of_and_reads_as_the_flat_conjunction(precondition: str) -> None:
    assert go(parse_domain(domain_with(precondition), "random.pddl")) == FLAT


@settings(max_examples=200, deadline=None, derandomize=True)
@given(noise=st.text(alphabet="()? ;\nab-", max_size=60))
def test_random_noise_is_a_clean_error_or_a_domain(noise: str) -> None:
    message = ""
    try:
        parse_domain(domain_with(f"(and (ready) {noise})"), "noise.pddl")
    except ScenarioError as exc:
        message = str(exc)
    if message:
        assert "\n" not in message
        assert message.startswith("noise.pddl")
