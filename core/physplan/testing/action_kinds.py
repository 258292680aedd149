"""Conformance kit for :class:`~physplan.plugin.protocols.ActionKind` implementations.

A kind of action (the bundled ``move`` and ``push``, a third party's ``pull``)
proves it keeps the contract of ``docs/plugins/action-kind.md`` with these
checks. They need a factory that returns a fresh kind and a
:class:`~physplan.MotionRequest` the kind should solve (its world, start state
and roles: e.g. ``motion_request(scenario, action)`` of a scenario that uses
the kind); the physics is played out with installed components named by the
caller (default: the reference propagator ``pymunk`` and ``kpiece1``), as the
core plays an action out (:func:`physplan.physics.playout.play_action`).

Use from pytest, one test per check::

    from physplan.testing.action_kinds import conformance_tests

    test_pull = conformance_tests(PullKind, request=pull_request)

The checks:

``declaration``
    ``spec`` is a :class:`~physplan.KindSpec` with at least one role and one
    cost term; the request binds every required role and no role the kind
    does not declare, each non-repeated role once.
``problem``
    ``problem(request)`` is a :class:`~physplan.MotionProblem` (not a refusal:
    the request is one the kind should solve); a
    :class:`~physplan.ControlProblem` has a finite, non-negative goal distance
    at the start, a projection inside the state vector, moving objects and
    attachments that are movable objects of the world (attachments among the
    moving ones), and needs ``attach`` when it attaches; a
    :class:`~physplan.ManipulationProblem` (an arm, in a scene) picks a dynamic
    body of the scene with grasp families of that body, places what the
    request's hand holds, on an area or a placement region of a body of the
    scene, and its kind needs ``grasp``.
``missing_roles``
    The request without its roles is a one-line :class:`~physplan.PhysplanError`
    or a refusal, never another exception.
``play_out``
    Played out with the named propagator and motion planner, the action is
    solved; the outcome names the action and kind; every declared term is
    measured, finite, nothing else; a pick leaves its object in the hand
    (``held``), a place or transfer leaves it out.

In a scene in space the kind's declaration for space (``KindSpec.in_space``)
is the one checked, and the play-out defaults are the ones a scene needs:
``pybullet`` and ``rrtconnect`` (give ``physics=`` and ``motion=`` otherwise).
``determinism``
    Two play-outs of the same request give the same outcome (``planning_time`` and ``physics_time`` aside).
"""

from __future__ import annotations

import math
import unittest
from collections.abc import Callable
from typing import Any

from physplan.errors import ComponentNotFound, PhysplanError
from physplan.models import (
    ActionOutcome,
    ActionStatus,
    ControlProblem,
    KindSpec,
    ManipulationProblem,
    MotionProblem,
    MotionRequest,
    Refusal,
    Scene,
)
from physplan.plugin.protocols import ActionKind
from physplan.testing._kit import ConformanceKit

__all__ = ["CHECKS", "ActionKindConformance", "conformance_tests"]

CHECKS: tuple[str, ...] = ("declaration", "problem", "missing_roles", "play_out", "determinism")
"""Every check :meth:`ActionKindConformance.run` knows."""


class ActionKindConformance(ConformanceKit):
    """The conformance checks for one action kind implementation.

    :param factory: returns a fresh kind; called with no arguments, several times.
    :param request: a request of this kind that physics can solve (its ``kind`` is the kind's name).
    :param physics: the installed propagator to play it out with (default: ``pymunk``; ``pybullet`` in a scene).
    :param motion: the installed motion planner to play it out with (default: ``kpiece1``; ``rrtconnect`` in a
        scene).
    :param physics_options: options of the propagator.
    :param motion_options: options of the motion planner.
    """

    CHECKS = CHECKS

    def __init__(
        self,
        factory: Callable[[], ActionKind],
        *,
        request: MotionRequest | Callable[[], MotionRequest],
        physics: str | None = None,
        motion: str | None = None,
        physics_options: dict[str, Any] | None = None,
        motion_options: dict[str, Any] | None = None,
    ) -> None:
        self.factory = factory
        self._request = request
        self._physics = physics
        self._motion = motion
        self.physics_options = dict(physics_options or {})
        self.motion_options = dict(motion_options or {})

    # -- helpers ----------------------------------------------------------------

    @property
    def request(self) -> MotionRequest:
        """The request under test."""
        return self._request if isinstance(self._request, MotionRequest) else self._request()

    @property
    def physics(self) -> str:
        """The propagator the play-out uses: the one given, else ``pybullet`` in a scene, ``pymunk`` in the plane."""
        if self._physics is not None:
            return self._physics
        return "pybullet" if isinstance(self.request.world, Scene) else "pymunk"

    @property
    def motion(self) -> str:
        """The motion planner the play-out uses: the one given, else ``rrtconnect`` in a scene, ``kpiece1``."""
        if self._motion is not None:
            return self._motion
        return "rrtconnect" if isinstance(self.request.world, Scene) else "kpiece1"

    def _spec(self) -> KindSpec:
        """The kind's declaration for the request's world (its ``in_space`` one in a scene)."""
        spec = self.factory().spec
        if not isinstance(spec, KindSpec):
            raise AssertionError(f"spec must be a KindSpec, got {type(spec).__name__}")
        effective = spec.for_world(isinstance(self.request.world, Scene))
        if effective is None:
            raise AssertionError("the request is in a scene in space, but the kind declares nothing for space")
        return effective

    def _play(self, request: MotionRequest) -> ActionOutcome:
        from physplan.physics.playout import play_action
        from physplan.plugin.manager import get_plugin_manager

        manager = get_plugin_manager()
        try:
            physics = manager.component("propagator", self.physics)
            motion = manager.component("motion", self.motion)
        except ComponentNotFound as exc:
            raise unittest.SkipTest(str(exc)) from None
        return play_action(
            self.factory(),
            request,
            physics=physics,
            motion=motion,
            physics_options=self.physics_options,
            motion_options=self.motion_options,
            kind_label=f"kind {request.kind!r}",
        )

    # -- the checks ---------------------------------------------------------------

    def check_declaration(self) -> None:
        """The declaration is sound and the request binds its roles."""
        spec = self._spec()
        if not spec.roles:
            raise AssertionError("a kind declares at least one role (the robot)")
        if not spec.terms:
            raise AssertionError("a kind declares at least one cost term, or no cost model can price it")
        request = self.request
        counts: dict[str, int] = {}
        for bound, _ in request.roles:
            if spec.role(bound) is None:
                raise AssertionError(f"the request binds role {bound!r}, which the kind does not declare")
            counts[bound] = counts.get(bound, 0) + 1
        for role in spec.roles:
            if role.required and not counts.get(role.name):
                raise AssertionError(f"the request does not bind the required role {role.name!r}")
            if counts.get(role.name, 0) > 1 and not role.repeated:
                raise AssertionError(f"role {role.name!r} is bound {counts[role.name]} times but does not repeat")

    def check_problem(self) -> None:
        """The problem is one of the declared family, well formed at the start state."""
        spec = self._spec()
        request = self.request
        problem = self.factory().problem(request)
        if isinstance(problem, Refusal):
            raise AssertionError(f"the kind refused a request it should solve: {problem.status}: {problem.message}")
        if not isinstance(problem, MotionProblem):
            raise AssertionError(f"problem() must return a MotionProblem or a Refusal, got {type(problem).__name__}")
        if problem.family != spec.family:
            raise AssertionError(f"the problem is of family {problem.family!r}, the kind declares {spec.family!r}")
        if isinstance(problem, ManipulationProblem):
            self._check_manipulation(request, problem, spec)
            return
        if not isinstance(problem, ControlProblem):
            return
        world = request.world
        distance = float(problem.distance(list(request.state)))
        if not (math.isfinite(distance) and distance >= 0):
            raise AssertionError(f"the goal distance at the start is {distance!r}, not a finite number >= 0")
        for entry in problem.projection:
            if not 0 <= entry < world.state_size:
                raise AssertionError(f"projection entry {entry} is outside the state vector ({world.state_size})")
        movable = {m.name for m in world.movable}
        for name in problem.moving:
            if name not in movable:
                raise AssertionError(f"the problem moves {name!r}, which is not a movable object")
        for attachment in problem.attach:
            if attachment.object not in problem.moving:
                raise AssertionError(f"the problem attaches {attachment.object!r} without moving it")
            if not attachment.max_force > 0:
                raise AssertionError(f"attachment force limit {attachment.max_force!r} N is not positive")
        if problem.attach and "attach" not in spec.needs:
            raise AssertionError("the problem attaches objects but the kind does not need 'attach'")

    @staticmethod
    def _check_manipulation(request: MotionRequest, problem: ManipulationProblem, spec: KindSpec) -> None:
        scene = request.world
        if not isinstance(scene, Scene):
            raise AssertionError("a manipulation problem is posed in a scene in space, not in a planar world")
        if "grasp" not in spec.needs:
            raise AssertionError("the kind poses a manipulation problem but does not need 'grasp'")
        try:
            body = scene.body(problem.object)
        except KeyError:
            raise AssertionError(f"the problem handles {problem.object!r}, which is no body of the scene") from None
        if not body.movable:
            raise AssertionError(f"the problem handles {problem.object!r}, which is static")
        if problem.operation == "pick" and any(g not in body.grasps for g in problem.grasps):
            raise AssertionError(f"the pick's grasp families are not {problem.object!r}'s own")
        held = {g.object for g in request.held}
        if problem.operation == "place" and problem.object not in held:
            raise AssertionError(f"the problem places {problem.object!r}, which the request's hand does not hold")
        if problem.operation != "pick" and problem.area is None:
            try:
                surface = scene.body(str(problem.surface))
            except KeyError:
                raise AssertionError(f"the place's surface {problem.surface!r} is no body of the scene") from None
            if problem.placement not in surface.placements:
                raise AssertionError(f"the place's placement region is not one of {surface.name!r}'s")

    def check_missing_roles(self) -> None:
        """A request without roles is refused or a one-line PhysplanError."""
        stripped = self.request.model_copy(update={"roles": ()})
        try:
            problem = self.factory().problem(stripped)
        except PhysplanError as exc:
            if "\n" in str(exc) or not str(exc):
                raise AssertionError(f"the error is not one line: {exc!r}") from exc
            return
        except Exception as exc:
            raise AssertionError(f"a request without roles raised {type(exc).__name__}: {exc}") from exc
        if not isinstance(problem, Refusal):
            raise AssertionError("a request without its roles was posed as a problem; expected an error or a refusal")

    def check_play_out(self) -> None:
        """The action is solved in physics and its terms are measured."""
        spec = self._spec()
        request = self.request
        outcome = self._play(request)
        if outcome.status is not ActionStatus.SOLVED:
            raise AssertionError(
                f"{request.action} with {self.physics}/{self.motion} ended {outcome.status.value}: {outcome.message}"
            )
        if outcome.action != request.action or outcome.kind != request.kind:
            raise AssertionError(f"the outcome is for {outcome.action} ({outcome.kind}), not {request.action}")
        names = [t.name for t in outcome.terms]
        if names != [t.name for t in spec.terms]:
            raise AssertionError(f"the outcome's terms {names} are not the declared {[t.name for t in spec.terms]}")
        for term in outcome.terms:
            if term.value is None or not math.isfinite(term.value):
                raise AssertionError(f"term {term.name} of a solved action is {term.value!r}, not a finite number")
        problem = self.factory().problem(request)
        if isinstance(problem, ManipulationProblem):
            held = {g.object for g in outcome.held}
            if problem.operation == "pick" and problem.object not in held:
                raise AssertionError(f"after a solved pick the hand does not hold {problem.object!r}")
            if problem.operation != "pick" and problem.object in held:
                raise AssertionError(f"after a solved {problem.operation} the hand still holds {problem.object!r}")

    def check_determinism(self) -> None:
        """The same request, played out twice, gives the same outcome."""
        request = self.request
        first, second = (
            self._play(request).model_copy(update={"planning_time": 0.0, "physics_time": 0.0}) for _ in range(2)
        )
        if first != second:
            raise AssertionError(f"{request.action}: two play-outs with seed {request.seed} gave different outcomes")


def conformance_tests(
    factory: Callable[[], ActionKind],
    *,
    request: MotionRequest | Callable[[], MotionRequest],
    physics: str | None = None,
    motion: str | None = None,
    physics_options: dict[str, Any] | None = None,
    motion_options: dict[str, Any] | None = None,
) -> Callable[[str], None]:
    """A pytest test function running every check of :data:`CHECKS`, one test each.

    Assign it to a ``test_*`` name in a test module::

        test_pull = conformance_tests(PullKind, request=pull_request)
    """
    import pytest

    @pytest.mark.parametrize("check", CHECKS)
    def test_action_kind_conformance(check: str) -> None:
        ActionKindConformance(
            factory,
            request=request,
            physics=physics,
            motion=motion,
            physics_options=physics_options,
            motion_options=motion_options,
        ).run(check)

    return test_action_kind_conformance
