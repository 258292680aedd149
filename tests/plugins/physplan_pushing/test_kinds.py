"""The bundled kinds ``move`` and ``push``: their declarations, problems, refusals and cost terms."""

from __future__ import annotations

import math

import physplan
import pytest
from physplan.errors import PlanningError
from physplan.models import (
    ActionOutcome,
    ActionStatus,
    Application,
    ControlProblem,
    GroundAction,
    MotionRequest,
    Refusal,
    merge_applications,
)
from physplan.physics.playout import with_terms
from physplan.testing.motion_planners import move_request, push_request, push_world
from physplan_pushing.terms import contact_force, contact_power, control_power, drive_effort


def test_kinds_are_registered_through_the_hook_with_their_plugin() -> None:
    move = physplan.component("action", "move")
    push = physplan.component("action", "push")
    assert move.plugin == push.plugin == "pushing"
    assert {r.name for r in push.create().spec.roles} == {"robot", "object", "from", "critical", "opens", "path"}
    assert push.create().spec.role("critical").repeated  # type: ignore[union-attr]
    assert move.create().spec.family == push.create().spec.family == "control"
    assert {t.quantity for t in push.create().spec.terms} == {"object_power", "control_power"}


def test_move_problem_is_the_distance_to_the_target_region() -> None:
    request = move_request()
    problem = physplan.component("action", "move").create().problem(request)
    assert isinstance(problem, ControlProblem)
    assert problem.moving == ()
    assert problem.projection == (0, 1)
    state = list(request.state)
    assert problem.distance(state) == pytest.approx(1.5 - 0.5)  # robot at x = -1.5, target square x in [-0.5, 0.5]
    state[0] = 0.0
    assert problem.distance(state) == 0.0


def test_push_problem_moves_the_object_and_projects_on_it() -> None:
    request = push_request()
    problem = physplan.component("action", "push").create().problem(request)
    assert isinstance(problem, ControlProblem)
    assert problem.moving == ("crate",)
    assert problem.subject == "crate"
    assert problem.projection == (4, 5, 0)
    state = list(request.state)
    assert problem.distance(state) > 0
    state[4] = 2.0  # the crate well out of the 1 m lane
    assert problem.distance(state) == 0.0


def test_too_heavy_push_is_refused_before_planning() -> None:
    request = push_request(push_world(mass=100.0))
    refusal = physplan.component("action", "push").create().problem(request)
    assert isinstance(refusal, Refusal)
    assert refusal.status is ActionStatus.TOO_HEAVY
    assert refusal.subject == "crate"
    assert "294 N to slide" in refusal.message
    assert "100 N" in refusal.message


@pytest.mark.parametrize(
    ("request_", "roles", "match"),
    [
        (push_request(), (("object", "crate"),), "critical"),
        (move_request(), (("robot", "robot"),), "'target' role"),
        (move_request(), (("target", "nowhere"),), "not a region"),
    ],
)
def test_requests_without_their_roles_are_one_line_errors(
    request_: MotionRequest, roles: tuple[tuple[str, str], ...], match: str
) -> None:
    kind = physplan.component("action", str(request_.kind)).create()
    with pytest.raises(PlanningError, match=match) as caught:
        kind.problem(request_.model_copy(update={"roles": roles}))
    assert "\n" not in str(caught.value)


def test_terms_do_not_depend_on_how_the_path_is_cut() -> None:
    whole = Application(
        force=(3.0, 4.0), duration=0.6, robot_distance=0.9, displacements=(0.0, 0.3), impulses=(0.0, 1.2)
    )
    pieces = [
        Application(force=(3.0, 4.0), duration=0.2, robot_distance=0.3, displacements=(0.0, 0.1), impulses=(0.0, 0.4))
        for _ in range(3)
    ]
    merged = merge_applications(pieces)
    assert len(merged) == 1
    assert merged[0].duration == pytest.approx(0.6)
    assert merged[0].impulses == pytest.approx((0.0, 1.2))
    assert drive_effort(pieces) == pytest.approx(drive_effort([whole])) == pytest.approx(5.0 * 0.6 * 0.9)
    # The force on the object: 1.2 N·s over 0.6 s = 2 N.
    assert contact_power(pieces, 1) == pytest.approx(contact_power([whole], 1)) == pytest.approx(2.0 * 0.3 / 0.6)
    assert control_power(pieces, 1) == pytest.approx(control_power([whole], 1)) == pytest.approx(5.0 * 0.3 / 0.6)
    # Different forces stay separate applications: n·f·d/Δt for n equal ones, eq. (1).
    alternating = [
        Application(force=(f, 0.0), duration=0.5, robot_distance=0.1, displacements=(0.2,), impulses=(f / 4,))
        for f in (2.0, 1.0, 2.0)
    ]
    assert len(merge_applications(alternating)) == 3
    assert control_power(alternating, 0) == pytest.approx((2.0 + 1.0 + 2.0) * 0.2 / 0.5)
    assert contact_power(alternating, 0) == pytest.approx((1.0 + 0.5 + 1.0) * 0.2 / 0.5)


def test_contact_power_reads_the_force_on_the_object() -> None:
    app = Application(force=(6.0, 8.0), duration=2.0, robot_distance=1.5, displacements=(0.5, 1.0), impulses=(3.0, 8.0))
    assert contact_force(app, 1) == pytest.approx(4.0)
    assert contact_power([app], 1) == pytest.approx(4.0 * 1.0 / 2.0)
    assert control_power([app], 1) == pytest.approx(10.0 * 1.0 / 2.0)


def test_a_push_without_contact_impulses_cannot_be_measured_by_contact() -> None:
    app = Application(force=(1.0, 0.0), duration=1.0, robot_distance=1.0, displacements=(1.0,))
    with pytest.raises(ValueError, match="no contact impulses.*paper-control"):
        contact_power([app], 0)
    assert control_power([app], 0) == pytest.approx(1.0)


def _push_outcome(**update: object) -> ActionOutcome:
    app = Application(
        force=(10.0, 0.0), duration=1.0, robot_distance=1.0, displacements=(0.5, 2.0, 0.0), impulses=(0.0, 10.0, 0.0)
    )
    outcome = ActionOutcome(
        action=GroundAction.parse("(push robot box_b m_b1 corridor1 p4 p2)"),
        kind="push",
        status=ActionStatus.SOLVED,
        applications=(app,),
        end_state=(0.0,) * 22,
        object="box_b",
        object_index=1,
    )
    return outcome.model_copy(update=update)


def test_push_terms_use_the_pushed_object_displacement() -> None:
    push = physplan.component("action", "push").create()
    measured = with_terms(push, _push_outcome())
    assert measured.term("contact_power") == pytest.approx(20.0)
    assert measured.term("control_power") == pytest.approx(20.0)
    with pytest.raises(PlanningError, match="object_index"):
        push.measure(None, _push_outcome(object_index=None))


def test_unsolved_actions_get_every_declared_term_unmeasured() -> None:
    push = physplan.component("action", "push").create()
    failed = with_terms(push, _push_outcome(status=ActionStatus.NO_PATH))
    assert [(t.name, t.quantity, t.unit, t.value) for t in failed.terms] == [
        ("contact_power", "object_power", "J/s", None),
        ("control_power", "control_power", "J/s", None),
    ]
    assert math.inf not in [t.value for t in failed.terms]
