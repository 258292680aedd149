"""The motion-planner conformance kit: the bundled OMPL planners pass, broken ones are caught.

A sound planner (OMPL KPIECE1, looked up by name) is wrapped with one defect
at a time; the matching check must fail. Physics is the real pymunk engine.
"""

from __future__ import annotations

import os
import unittest
from typing import Any

import physplan
import pytest
from physplan.errors import NotAvailableError
from physplan.models import ActionOutcome, ActionStatus, MotionRequest
from physplan.testing.motion_planners import CHECKS, MotionPlannerConformance, conformance_tests

pytest.importorskip("ompl")


def kpiece() -> Any:
    return physplan.component("motion", "kpiece1").create()


class Wrapper:
    """Delegates to KPIECE1; subclasses break one rule."""

    def __init__(self) -> None:
        self.inner = kpiece()

    def solve(self, request: MotionRequest, problem: Any, propagator: Any) -> ActionOutcome:
        return self.inner.solve(request, problem, propagator)


class IgnoresBudget(Wrapper):
    def solve(self, request: MotionRequest, problem: Any, propagator: Any) -> ActionOutcome:
        return super().solve(request.model_copy(update={"budget": 10_000}), problem, propagator)


class Unseeded(Wrapper):
    def solve(self, request: MotionRequest, problem: Any, propagator: Any) -> ActionOutcome:
        return super().solve(request.model_copy(update={"seed": 1 + os.urandom(1)[0]}), problem, propagator)


class Overforce(Wrapper):
    def solve(self, request: MotionRequest, problem: Any, propagator: Any) -> ActionOutcome:
        outcome = super().solve(request, problem, propagator)
        controls = tuple((3 * fx, 3 * fy) for fx, fy in outcome.trajectory.controls)
        return outcome.model_copy(update={"trajectory": outcome.trajectory.model_copy(update={"controls": controls})})


class WrongEnd(Wrapper):
    def solve(self, request: MotionRequest, problem: Any, propagator: Any) -> ActionOutcome:
        return super().solve(request, problem, propagator).model_copy(update={"end_state": request.state})


class RaisesOnFailure(Wrapper):
    def solve(self, request: MotionRequest, problem: Any, propagator: Any) -> ActionOutcome:
        outcome = super().solve(request, problem, propagator)
        if outcome.status is not ActionStatus.SOLVED:
            raise RuntimeError(outcome.message)
        return outcome


class CrashesOnBadInput(Wrapper):
    def solve(self, request: MotionRequest, problem: Any, propagator: Any) -> ActionOutcome:
        if len(request.state) != request.world.state_size:
            raise IndexError("state")
        return super().solve(request, problem, propagator)


@pytest.mark.parametrize("name", ["kpiece1", "rrt", "est"])
def test_the_bundled_planners_pass_every_check(name: str) -> None:
    assert MotionPlannerConformance(physplan.component("motion", name).create).run_all() == []


@pytest.mark.parametrize("name", ["sst", "pdst"])
def test_planners_the_bindings_cannot_build_are_skipped_cleanly(name: str) -> None:
    try:
        physplan.component("motion", name).create()
    except NotAvailableError:
        kit = MotionPlannerConformance(physplan.component("motion", name).create)
        assert kit.run_all() == list(CHECKS)
    else:  # a later OMPL release builds it: then it must pass
        assert MotionPlannerConformance(physplan.component("motion", name).create).run_all() == []


@pytest.mark.parametrize(
    ("broken", "check", "message"),
    [
        (IgnoresBudget, "budget", "propagations, budget 30"),
        (Unseeded, "determinism", "different outcomes"),
        (Overforce, "move", "exceeds max_force"),
        (WrongEnd, "move", "end_state is not the trajectory's last state"),
        (RaisesOnFailure, "invalid_start", "solve\\(\\) raised RuntimeError"),
        (CrashesOnBadInput, "bad_input", "raised IndexError"),
    ],
)
def test_each_defect_is_caught(broken: type, check: str, message: str) -> None:
    with pytest.raises(AssertionError, match=message):
        MotionPlannerConformance(broken).run(check)


def test_without_a_propagator_the_checks_are_skipped(plugin_sandbox: Any) -> None:
    planner = Wrapper()
    kit = MotionPlannerConformance(lambda: planner)
    plugin_sandbox(entry_points=False)
    with pytest.raises(unittest.SkipTest, match="not installed"):
        kit.run("move")


def test_unknown_check_is_refused() -> None:
    with pytest.raises(ValueError, match="unknown conformance check"):
        MotionPlannerConformance(Wrapper).run("fly")


test_conformance_tests_helper = conformance_tests(Wrapper)
"""The one-line form a third party uses: every check, against a sound wrapper of KPIECE1."""
