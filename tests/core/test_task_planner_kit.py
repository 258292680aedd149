"""The task-planner conformance kit: the bundled planners pass, broken ones are caught.

A sound planner (the bundled GraphPlan, looked up by name) is wrapped with one
defect at a time; the matching check must fail.
"""

from __future__ import annotations

import os
import unittest
from collections.abc import Iterator
from typing import Any

import physplan
import pytest
from physplan.errors import PlanningError
from physplan.models import Domain, GroundAction, PlanLimits, PlanStatus, Problem, TaskPlan
from physplan.testing.task_planners import CHECKS, TaskPlannerConformance, conformance_tests


def graphplan() -> Any:
    return physplan.component("planner", "graphplan").create()


class Stream:
    def __init__(self, plans: list[TaskPlan], horizon: int | None, status: PlanStatus) -> None:
        self.plans, self.horizon, self.status = plans, horizon, status

    def __iter__(self) -> Iterator[TaskPlan]:
        return iter(self.plans)


class Wrapper:
    """Delegates to GraphPlan; subclasses change what comes out."""

    def plans(self, domain: Domain, problem: Problem, limits: PlanLimits) -> Stream:
        stream = graphplan().plans(domain, problem, limits)
        plans = list(stream)
        return Stream(self.change(plans, domain, problem, limits), stream.horizon, stream.status)

    def change(self, plans: list[TaskPlan], domain: Domain, problem: Problem, limits: PlanLimits) -> list[TaskPlan]:
        return plans


class Padded(Wrapper):
    def change(self, plans: list[TaskPlan], domain: Domain, problem: Problem, limits: PlanLimits) -> list[TaskPlan]:
        if domain.name != "rooms":
            return plans
        # a round trip first: still a plan, never a justified one
        detour = tuple((GroundAction.parse(a),) for a in ("(go bot hall office)", "(go bot office hall)"))
        return [p.model_copy(update={"steps": detour + p.steps}) for p in plans]


class Sequential(Wrapper):
    def change(self, plans: list[TaskPlan], domain: Domain, problem: Problem, limits: PlanLimits) -> list[TaskPlan]:
        return [p.model_copy(update={"steps": tuple((a,) for a in p.actions)}) for p in plans]


class WrongGoal(Wrapper):
    def change(self, plans: list[TaskPlan], domain: Domain, problem: Problem, limits: PlanLimits) -> list[TaskPlan]:
        return [p.model_copy(update={"goal": p.goal + 1}) for p in plans]


class Duplicates(Wrapper):
    def change(self, plans: list[TaskPlan], domain: Domain, problem: Problem, limits: PlanLimits) -> list[TaskPlan]:
        return [p for p in plans for _ in range(2)]


class Reversed(Wrapper):
    def change(self, plans: list[TaskPlan], domain: Domain, problem: Problem, limits: PlanLimits) -> list[TaskPlan]:
        return plans[::-1]


class Shuffled(Wrapper):
    def change(self, plans: list[TaskPlan], domain: Domain, problem: Problem, limits: PlanLimits) -> list[TaskPlan]:
        return plans[1:] + plans[:1] if os.urandom(1)[0] % 2 else plans


class IgnoresMaxPlans(Wrapper):
    def plans(self, domain: Domain, problem: Problem, limits: PlanLimits) -> Stream:
        return super().plans(domain, problem, limits.model_copy(update={"max_plans": None}))


class RaisesWhenUnsolvable(Wrapper):
    def change(self, plans: list[TaskPlan], domain: Domain, problem: Problem, limits: PlanLimits) -> list[TaskPlan]:
        if not plans and limits.horizon is None:
            raise PlanningError("no plan")
        return plans


class AcceptsAnyMode(Wrapper):
    def plans(self, domain: Domain, problem: Problem, limits: PlanLimits) -> Stream:
        if limits.mode not in ("all", "shortest"):
            limits = limits.model_copy(update={"mode": "all"})
        return super().plans(domain, problem, limits)


class DropsTheLast(Wrapper):
    def change(self, plans: list[TaskPlan], domain: Domain, problem: Problem, limits: PlanLimits) -> list[TaskPlan]:
        return plans[:-1] if len(plans) > 1 else plans


def test_the_bundled_graphplan_passes_everything_but_agreement_with_itself() -> None:
    kit = TaskPlannerConformance.for_component(physplan.component("planner", "graphplan"))
    assert kit.run_all() == ["agreement"]


def test_a_sound_wrapper_passes_agreement() -> None:
    TaskPlannerConformance(Wrapper).run("agreement")


@pytest.mark.parametrize(
    ("broken", "check", "message"),
    [
        (Padded, "valid_and_justified", "not perfectly justified"),
        (Sequential, "valid_and_justified", "not in Foata normal form"),
        (WrongGoal, "valid_and_justified", "says goal alternative"),
        (Duplicates, "distinct_classes", "are the same trace class"),
        (Reversed, "distinct_classes", "not listed by"),
        (IgnoresMaxPlans, "limits", "max_plans=1 gave 2 plans"),
        (RaisesWhenUnsolvable, "unsolvable", "raised PlanningError"),
        (AcceptsAnyMode, "bad_input", "unknown mode was accepted"),
        (DropsTheLast, "agreement", "differ from 'graphplan'"),
    ],
)
def test_each_defect_is_caught(broken: type, check: str, message: str) -> None:
    with pytest.raises(AssertionError, match=message):
        TaskPlannerConformance(broken).run(check)


def test_nondeterminism_is_caught() -> None:
    kit = TaskPlannerConformance(Shuffled)
    messages = []
    for _ in range(20):  # a coin flip per run: twenty runs miss it with probability 2^-20 per problem
        try:
            kit.run("determinism")
        except AssertionError as exc:
            messages.append(str(exc))
            break
    assert messages, "a planner that shuffles its plans passed the determinism check"
    assert "two runs gave different plans" in messages[0]


def test_capabilities_choose_the_problems_and_checks() -> None:
    kit = TaskPlannerConformance(Wrapper, capabilities={"typing"})
    assert [label for label, _, _ in kit.problems()] == ["parallel"]
    assert kit.mode == "shortest"
    with pytest.raises(unittest.SkipTest, match="does not declare all-plans"):
        kit.run("agreement")
    kit.run("valid_and_justified")


def test_a_planner_that_is_not_available_is_skipped() -> None:
    def unavailable() -> Any:
        raise physplan.NotAvailableError("planner 'x' needs a library that is not installed")

    with pytest.raises(unittest.SkipTest, match="not installed"):
        TaskPlannerConformance(unavailable).run("determinism")


def test_unknown_check_is_refused() -> None:
    with pytest.raises(ValueError, match="unknown conformance check"):
        TaskPlannerConformance(Wrapper).run("teleport")
    assert "agreement" in CHECKS


@pytest.mark.parametrize(("name", "skipped"), [("up:symk", []), ("up:fast-downward", ["agreement"])])
def test_the_up_planners_pass_the_kit(name: str, skipped: list[str]) -> None:
    """A top-k engine (every class) and a one-plan engine (its plan, justified) through Unified Planning."""
    assert TaskPlannerConformance.for_component(physplan.component("planner", name)).run_all() == skipped


test_conformance_tests_helper = conformance_tests(Wrapper)
"""The one-line form a third party uses: every check, against a sound wrapper of GraphPlan."""
