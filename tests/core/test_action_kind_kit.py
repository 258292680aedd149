"""The action-kind conformance kit: the bundled kinds pass it on both engines; each defect is caught."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import physplan
import pytest
from physplan.models import ActionOutcome, ControlProblem, MotionRequest
from physplan.plugin.protocols import Propagator
from physplan.testing.action_kinds import CHECKS, ActionKindConformance, conformance_tests
from physplan.testing.motion_planners import move_request, push_request


def _kind(name: str) -> Any:
    return physplan.component("action", name).create


test_move_conforms_on_pymunk = conformance_tests(_kind("move"), request=lambda: move_request(budget=10_000))
test_push_conforms_on_pybullet = conformance_tests(
    _kind("push"), request=lambda: push_request(budget=10_000), physics="pybullet"
)


class Wrapped:
    """Delegates to the bundled push; subclasses break one rule."""

    def __init__(self) -> None:
        self.inner = physplan.component("action", "push").create()
        self.spec = self.inner.spec

    def problem(self, request: MotionRequest) -> Any:
        return self.inner.problem(request)

    def check(self, request: MotionRequest, outcome: ActionOutcome, propagator: Propagator) -> ActionOutcome:
        return self.inner.check(request, outcome, propagator)

    def measure(self, request: MotionRequest | None, outcome: ActionOutcome) -> dict[str, float]:
        return self.inner.measure(request, outcome)


class NoTerms(Wrapped):
    def __init__(self) -> None:
        super().__init__()
        self.spec = self.inner.spec.model_copy(update={"terms": ()})


class ProjectsOutside(Wrapped):
    def problem(self, request: MotionRequest) -> Any:
        problem = self.inner.problem(request)
        assert isinstance(problem, ControlProblem)
        return ControlProblem(distance=problem.distance, moving=problem.moving, projection=(0, 999))


class CrashesWithoutRoles(Wrapped):
    def problem(self, request: MotionRequest) -> Any:
        return request.roles[1]  # an IndexError when there are none


class MeasuresTooLittle(Wrapped):
    def measure(self, request: MotionRequest | None, outcome: ActionOutcome) -> dict[str, float]:
        return {"contact_power": 1.0}


class NegativeDistance(Wrapped):
    def problem(self, request: MotionRequest) -> Any:
        problem = self.inner.problem(request)
        assert isinstance(problem, ControlProblem)

        def distance(state: Sequence[float]) -> float:
            return -1.0

        return ControlProblem(distance=distance, moving=problem.moving, projection=problem.projection)


@pytest.mark.parametrize(
    ("broken", "check", "message"),
    [
        (NoTerms, "declaration", "at least one cost term"),
        (ProjectsOutside, "problem", "outside the state vector"),
        (NegativeDistance, "problem", "not a finite number >= 0"),
        (CrashesWithoutRoles, "missing_roles", "raised IndexError"),
        (MeasuresTooLittle, "play_out", "measured control_power|not the declared|finite number"),
    ],
)
def test_each_defect_is_caught(broken: type, check: str, message: str) -> None:
    kit = ActionKindConformance(broken, request=push_request(budget=10_000))
    with pytest.raises((AssertionError, physplan.ComponentError), match=message):
        kit.run(check)


def test_a_request_the_kind_refuses_fails_the_problem_check() -> None:
    from physplan.testing.motion_planners import push_world

    heavy = push_request(push_world(mass=100.0))
    with pytest.raises(AssertionError, match="refused a request it should solve: too-heavy"):
        ActionKindConformance(_kind("push"), request=heavy).run("problem")


def test_checks_are_listed() -> None:
    assert CHECKS == ("declaration", "problem", "missing_roles", "play_out", "determinism")
