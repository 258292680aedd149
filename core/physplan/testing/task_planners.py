"""Conformance kit for :class:`~physplan.plugin.protocols.TaskPlanner` implementations.

A task planner (the bundled ``graphplan``, a Unified Planning engine behind
``up:NAME``, or a third party's) proves it keeps the contract of "What all
plans means" (``docs/plugins/task-planner.md``) with these checks. They need a factory
that returns a fresh planner and the capabilities it declares; the problems
are built here, and every plan is judged by physplan's planner-agnostic
reference, :class:`physplan.planning.traces.PlanTraces`.

Use from pytest, one test per check::

    from physplan.testing.task_planners import conformance_tests
    from my_planner import MyPlanner

    test_my_planner = conformance_tests(MyPlanner, capabilities={"typing", "all-plans"}, name="mine")

or ``TaskPlannerConformance.for_component(physplan.component("planner", "mine")).run_all()``.
A failed check raises :class:`AssertionError` saying what was wrong; a check
that cannot run (no reference planner installed, a capability not declared)
raises :class:`unittest.SkipTest`. A planner whose factory raises
:class:`~physplan.NotAvailableError` is skipped with its message.

The problems: :func:`rooms_problem` (two goal alternatives, one route needing
a door unlocked, deletes that allow loops), :func:`parallel_problem` (two
independent actions: one trace class, two orders), :func:`guard_problem` (a
negative precondition) and :func:`unreachable_problem` (no plan at all).

The checks:

``valid_and_justified``
    Every plan applies from the initial state, reaches the goal alternative it
    names, is perfectly justified and is given in Foata normal form (steps
    sorted, each action one step after the latest earlier one it depends on).
``distinct_classes``
    No trace class comes twice; plans are listed by (length, actions).
``determinism``
    Two fresh planners give the same plans, horizon and status.
``limits``
    ``max_plans=1`` gives at most one plan; with ``horizon=T`` no plan needs
    more than T steps; a horizon too short for any plan (0) gives none with
    status ``unsolvable``; ``mode="shortest"`` gives at most one plan.
``unsolvable``
    A problem whose goal cannot be reached gives no plan and status
    ``unsolvable``, not an error.
``bad_input``
    An unknown mode and a problem naming a predicate the domain lacks raise a
    :class:`~physplan.PhysplanError` (at the call or when iterating) with a
    one-line message.
``agreement``
    (``all-plans`` planners) the same classes as the reference planner
    (``graphplan``, looked up by name) on every problem here; skipped when the
    planner is the reference or the reference is not installed.
"""

from __future__ import annotations

import unittest
from collections.abc import Callable, Iterable
from typing import Any

from physplan.errors import ComponentNotFound, NotAvailableError, PhysplanError
from physplan.models import (
    ActionSchema,
    Atom,
    Domain,
    Parameter,
    PlanLimits,
    PlanStatus,
    Predicate,
    Problem,
    TaskPlan,
    TypeDeclaration,
    TypedObject,
)
from physplan.planning.traces import PlanTraces
from physplan.plugin.protocols import TaskPlanner
from physplan.plugin.registry import Component
from physplan.testing._kit import ConformanceKit

__all__ = [
    "CHECKS",
    "REFERENCE_PLANNER",
    "TaskPlannerConformance",
    "conformance_tests",
    "guard_problem",
    "parallel_problem",
    "rooms_problem",
    "unreachable_problem",
]

REFERENCE_PLANNER = "graphplan"
"""Name of the planner other planners are compared with in the ``agreement`` check."""

CHECKS: tuple[str, ...] = (
    "valid_and_justified",
    "distinct_classes",
    "determinism",
    "limits",
    "unsolvable",
    "bad_input",
    "agreement",
)
"""Every check :meth:`TaskPlannerConformance.run` knows."""


def _atom(text: str) -> Atom:
    name, *args = text.strip("()").split()
    return Atom(predicate=name, args=tuple(args))


def _atoms(*texts: str) -> tuple[Atom, ...]:
    return tuple(_atom(t) for t in texts)


_ROOMS = Domain(
    name="rooms",
    types=(TypeDeclaration(name="place"), TypeDeclaration(name="mover")),
    predicates=(
        Predicate(name="at", types=("mover", "place")),
        Predicate(name="link", types=("place", "place")),
        Predicate(name="open", types=("place", "place")),
        Predicate(name="lock", types=("place", "place")),
    ),
    actions=(
        ActionSchema(
            name="go",
            parameters=(
                Parameter(name="?m", type="mover"),
                Parameter(name="?a", type="place"),
                Parameter(name="?b", type="place"),
            ),
            preconditions=_atoms("(at ?m ?a)", "(link ?a ?b)", "(open ?a ?b)"),
            add=_atoms("(at ?m ?b)"),
            delete=_atoms("(at ?m ?a)"),
        ),
        ActionSchema(
            name="unlock",
            parameters=(
                Parameter(name="?m", type="mover"),
                Parameter(name="?a", type="place"),
                Parameter(name="?b", type="place"),
            ),
            preconditions=_atoms("(at ?m ?a)", "(lock ?a ?b)"),
            add=_atoms("(open ?a ?b)"),
        ),
    ),
    requirements=(":strips", ":typing"),
)


def rooms_problem() -> tuple[Domain, Problem]:
    """A mover in ``hall`` reaches ``yard`` (one move) or ``vault`` (move, unlock, move).

    Moves delete where the mover was, so padded and looping plans exist; the
    two goal alternatives have different plan lengths.
    """
    places = ("hall", "office", "vault", "yard")
    links = [("hall", "office"), ("office", "hall"), ("office", "vault"), ("hall", "yard"), ("yard", "hall")]
    init = [_atom("(at bot hall)")]
    init += [_atom(f"(link {a} {b})") for a, b in links]
    init += [_atom(f"(open {a} {b})") for a, b in links if (a, b) != ("office", "vault")]
    init.append(_atom("(lock office vault)"))
    problem = Problem(
        name="rooms-1",
        domain="rooms",
        objects=(TypedObject(name="bot", type="mover"), *(TypedObject(name=p, type="place") for p in places)),
        init=tuple(init),
        goal=(_atoms("(at bot vault)"), _atoms("(at bot yard)")),
    )
    return _ROOMS, problem


def parallel_problem() -> tuple[Domain, Problem]:
    """Two independent switches to turn on: one trace class, two orders, one Foata step."""
    domain = Domain(
        name="switches",
        predicates=(Predicate(name="on", types=("object",)),),
        actions=(ActionSchema(name="flip", parameters=(Parameter(name="?s"),), add=_atoms("(on ?s)")),),
    )
    problem = Problem(
        name="two-switches",
        domain="switches",
        objects=(TypedObject(name="s1"), TypedObject(name="s2")),
        goal=(_atoms("(on s1)", "(on s2)"),),
    )
    return domain, problem


def guard_problem() -> tuple[Domain, Problem]:
    """A negative precondition: ``enter`` needs the alarm off, so ``disarm`` must come first."""
    domain = Domain(
        name="guard",
        predicates=(Predicate(name="alarm"), Predicate(name="inside")),
        actions=(
            ActionSchema(name="disarm", preconditions=_atoms("(alarm)"), delete=_atoms("(alarm)")),
            ActionSchema(name="enter", negative_preconditions=_atoms("(alarm)"), add=_atoms("(inside)")),
        ),
        requirements=(":strips", ":negative-preconditions"),
    )
    problem = Problem(name="guard-1", domain="guard", init=_atoms("(alarm)"), goal=(_atoms("(inside)"),))
    return domain, problem


def unreachable_problem() -> tuple[Domain, Problem]:
    """The rooms with every door to the goal rooms locked for good: no plan."""
    domain, problem = rooms_problem()
    init = tuple(a for a in problem.init if a.predicate not in ("open", "lock") or a.args[0] == "office")
    init = tuple(a for a in init if a != _atom("(lock office vault)") and a != _atom("(open office hall)"))
    return domain, problem.model_copy(update={"init": (*init, _atom("(open hall office)"))})


class TaskPlannerConformance(ConformanceKit):
    """The conformance checks for one task planner implementation.

    :param factory: returns a fresh planner; called with no arguments, several times.
    :param capabilities: what the planner declares (``all-plans``, ``negative-preconditions``,
        ``disjunctive-goals``...); checks and problems follow them.
    :param name: the name it is registered under, if any (no agreement check with itself).
    :param reference: the planner the ``agreement`` check compares with.
    """

    CHECKS = CHECKS

    def __init__(
        self,
        factory: Callable[[], TaskPlanner],
        *,
        capabilities: Iterable[str] = ("typing", "all-plans", "negative-preconditions", "disjunctive-goals"),
        name: str | None = None,
        reference: str = REFERENCE_PLANNER,
    ) -> None:
        self.factory = factory
        self.capabilities = frozenset(capabilities)
        self.name = name
        self.reference = reference
        self._cache: dict[tuple[Domain, Problem, PlanLimits], tuple[list[TaskPlan], Any]] = {}

    @classmethod
    def for_component(
        cls, component: Component[TaskPlanner], *, reference: str = REFERENCE_PLANNER
    ) -> TaskPlannerConformance:
        """The kit for a registered planner, with its declared capabilities."""
        return cls(component.create, capabilities=component.capabilities, name=component.name, reference=reference)

    # -- running --------------------------------------------------------------

    @property
    def mode(self) -> str:
        """``all`` for planners that declare ``all-plans``, else ``shortest``."""
        return "all" if "all-plans" in self.capabilities else "shortest"

    def problems(self) -> list[tuple[str, Domain, Problem]]:
        """The kit's solvable problems this planner's capabilities cover."""
        found = [("parallel", *parallel_problem())]
        if "disjunctive-goals" in self.capabilities:
            found.insert(0, ("rooms", *rooms_problem()))
        if "negative-preconditions" in self.capabilities:
            found.append(("guard", *guard_problem()))
        return found

    def _planner(self) -> Any:
        try:
            return self.factory()
        except NotAvailableError as exc:
            raise unittest.SkipTest(str(exc)) from None

    def _plans(
        self, domain: Domain, problem: Problem, *, fresh: bool = False, **limits: Any
    ) -> tuple[list[TaskPlan], Any]:
        """The plans and the exhausted stream; the same request is answered once per kit unless ``fresh``
        (planners behind a process, like UP's engines, take a while per call)."""
        limits.setdefault("mode", self.mode)
        request = PlanLimits(**limits)
        key = (domain, problem, request)
        if not fresh and key in self._cache:
            return self._cache[key]
        stream = self._planner().plans(domain, problem, request)
        plans = list(stream)
        for plan in plans:
            if not isinstance(plan, TaskPlan):
                raise AssertionError(f"plans() must yield TaskPlan objects, got {type(plan).__name__}")
        self._cache[key] = (plans, stream)
        return plans, stream

    # -- the checks -------------------------------------------------------------

    def check_valid_and_justified(self) -> None:
        """Every plan is valid, reaches the goal it names, is perfectly justified and in Foata form."""
        for label, domain, problem in self.problems():
            traces = PlanTraces(domain, problem)
            plans, _ = self._plans(domain, problem)
            if not plans:
                raise AssertionError(f"{label}: no plan for a solvable problem")
            for plan in plans:
                why = traces.first_failure(plan.actions)
                if why is not None:
                    raise AssertionError(f"{label}: plan {plan} is not a plan: {why}")
                reached = traces.goal_reached(plan.actions)
                if plan.goal != reached:
                    raise AssertionError(f"{label}: plan {plan} says goal alternative {plan.goal}, reaches {reached}")
                shorter = traces.shorter_plan(plan.actions)
                if shorter is not None:
                    raise AssertionError(
                        f"{label}: plan {plan} is not perfectly justified: {' '.join(map(str, shorter))} is a plan too"
                    )
                if traces.foata(plan.actions) != plan.steps:
                    raise AssertionError(
                        f"{label}: plan {plan} is not in Foata normal form: steps {_steps(plan.steps)}, "
                        f"expected {_steps(traces.foata(plan.actions))}"
                    )

    def check_distinct_classes(self) -> None:
        """No trace class twice; plans by (length, actions)."""
        for label, domain, problem in self.problems():
            traces = PlanTraces(domain, problem)
            plans, _ = self._plans(domain, problem)
            seen: dict[tuple[tuple[str, ...], ...], str] = {}
            for plan in plans:
                key = tuple(tuple(str(a) for a in step) for step in traces.foata(plan.actions))
                if key in seen:
                    raise AssertionError(f"{label}: plans {seen[key]} and {plan} are the same trace class")
                seen[key] = str(plan)
            keys = [p.sort_key() for p in plans]
            if keys != sorted(keys):
                raise AssertionError(f"{label}: plans are not listed by (length, actions): {[str(p) for p in plans]}")

    def check_determinism(self) -> None:
        """Two fresh planners give the same plans, horizon and status."""
        for label, domain, problem in self.problems():
            first, a = self._plans(domain, problem)
            second, b = self._plans(domain, problem, fresh=True)
            if first != second:
                raise AssertionError(
                    f"{label}: two runs gave different plans: {[str(p) for p in first]} vs {[str(p) for p in second]}"
                )
            if (a.horizon, a.status) != (b.horizon, b.status):
                raise AssertionError(
                    f"{label}: two runs gave horizon/status {a.horizon}/{a.status} vs {b.horizon}/{b.status}"
                )

    def check_limits(self) -> None:
        """max_plans, horizon and mode are honoured."""
        for label, domain, problem in self.problems():
            plans, _ = self._plans(domain, problem, max_plans=1)
            if len(plans) > 1:
                raise AssertionError(f"{label}: max_plans=1 gave {len(plans)} plans")
            everything, _ = self._plans(domain, problem)
            horizon = min(p.height for p in everything)
            bounded, _ = self._plans(domain, problem, horizon=horizon)
            for plan in bounded:
                if plan.height > horizon:
                    raise AssertionError(f"{label}: horizon={horizon} gave plan {plan} of {plan.height} steps")
            none, stream = self._plans(domain, problem, horizon=0)
            if none or stream.status is not PlanStatus.UNSOLVABLE:
                raise AssertionError(f"{label}: horizon=0 gave {[str(p) for p in none]} with status {stream.status}")
            shortest, _ = self._plans(domain, problem, mode="shortest")
            if len(shortest) > 1:
                raise AssertionError(f"{label}: mode='shortest' gave {len(shortest)} plans")

    def check_unsolvable(self) -> None:
        """No plan and status unsolvable, without an error."""
        domain, problem = unreachable_problem()
        if "disjunctive-goals" not in self.capabilities:
            problem = problem.model_copy(update={"goal": problem.goal[:1]})
        try:
            plans, stream = self._plans(domain, problem)
        except (AssertionError, unittest.SkipTest):
            raise
        except Exception as exc:
            raise AssertionError(f"an unreachable goal raised {type(exc).__name__}: {exc}") from exc
        if plans:
            raise AssertionError(f"an unreachable goal gave plans: {[str(p) for p in plans]}")
        if stream.status is not PlanStatus.UNSOLVABLE:
            raise AssertionError(f"an unreachable goal gave status {stream.status!r}, expected unsolvable")

    def check_bad_input(self) -> None:
        """An unknown mode or predicate is a one-line PhysplanError."""
        domain, problem = parallel_problem()
        broken = problem.model_copy(update={"goal": (_atoms("(shining s1)"),)})
        for label, call in (
            ("an unknown mode", lambda: list(self._planner().plans(domain, problem, PlanLimits(mode="teleport")))),
            ("a goal with an unknown predicate", lambda: self._plans(domain, broken)),
        ):
            try:
                call()
            except PhysplanError as exc:
                if "\n" in str(exc) or not str(exc):
                    raise AssertionError(f"the error for {label} is not one line: {exc!r}") from exc
            except Exception as exc:
                raise AssertionError(f"{label} raised {type(exc).__name__} instead of a PhysplanError: {exc}") from exc
            else:
                raise AssertionError(f"{label} was accepted; expected a PhysplanError")

    def check_agreement(self) -> None:
        """The same classes as the reference planner on every problem here."""
        if "all-plans" not in self.capabilities:
            raise unittest.SkipTest("the planner does not declare all-plans")
        if self.name is not None and self.name == self.reference:
            raise unittest.SkipTest(f"{self.name!r} is the reference planner")
        from physplan.plugin.manager import get_plugin_manager

        try:
            reference = get_plugin_manager().component("planner", self.reference)
        except ComponentNotFound as exc:
            raise unittest.SkipTest(f"reference planner {self.reference!r} is not installed: {exc}") from None
        for label, domain, problem in self.problems():
            ours, _ = self._plans(domain, problem)
            theirs = list(reference.create().plans(domain, problem, PlanLimits()))
            if ours != theirs:
                mine, other = [str(p) for p in ours], [str(p) for p in theirs]
                raise AssertionError(f"{label}: classes {mine} differ from {self.reference!r}'s {other}")


def _steps(steps: tuple[tuple[Any, ...], ...]) -> str:
    return " | ".join(" ".join(str(a) for a in step) for step in steps)


def conformance_tests(
    factory: Callable[[], TaskPlanner],
    *,
    capabilities: Iterable[str] = ("typing", "all-plans", "negative-preconditions", "disjunctive-goals"),
    name: str | None = None,
    reference: str = REFERENCE_PLANNER,
) -> Callable[[str], None]:
    """A pytest test function running every check of :data:`CHECKS`, one test each.

    Assign it to a ``test_*`` name in a test module::

        test_my_planner = conformance_tests(MyPlanner, capabilities={"typing", "all-plans"})
    """
    import pytest

    declared = frozenset(capabilities)

    @pytest.mark.parametrize("check", CHECKS)
    def test_task_planner_conformance(check: str) -> None:
        TaskPlannerConformance(factory, capabilities=declared, name=name, reference=reference).run(check)

    return test_task_planner_conformance
