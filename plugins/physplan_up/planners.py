"""Unified Planning engines as physplan task planners (``up:NAME``).

A UP engine sees physplan's task level through the PDDL export, read by UP's
own PDDL reader. Its plans are mapped back to physplan's ground actions and
passed through physplan's reference semantics (:mod:`physplan.planning.traces`): each
plan is cut down to a perfectly justified subsequence, put in Foata normal
form, and classes already seen are dropped; the plans are listed by
(length, actions), as the bundled GraphPlan lists them.

- ``mode="shortest"``: the engine's one plan (OneshotPlanner), justified.
  ``horizon`` is its length; a given ``limits.horizon`` drops it when it is
  longer (exact for optimal engines; a satisficing one may have missed a
  shorter plan).
- ``mode="all"`` (top-k engines only, e.g. SymK): every loopless plan of at
  most L actions (a perfectly justified plan never revisits a state, so
  nothing is lost), justified and deduplicated. L is ``limits.horizon`` when
  given; by default the length of the longest of the goal alternatives'
  shortest plans (each alternative solved on its own: the sequential form of
  the paper's rule that every alternative must appear), plus
  ``limits.extra_levels``. For a sequential planner a level is one action.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from typing import Any

from physplan.errors import CapabilityError, NotAvailableError, PlanningError
from physplan.models import Domain, GroundAction, PlanLimits, PlanStatus, Problem, TaskPlan
from physplan.planning.traces import PlanTraces
from unified_planning.engines import LogLevel, LogMessage, PlanGenerationResult
from unified_planning.engines import PlanGenerationResultStatus as Status
from unified_planning.environment import Environment, get_environment

from physplan_up.convert import plan_from_up, to_up

__all__ = ["UpPlanStream", "UpTaskPlanner", "environment", "quiet_credits"]

_TOP_QUALITY = {
    "symk": "symq_bd(simple=true,plan_selection=top_k(num_plans=infinity,dump_plans=true),quality=1.0)",
}
"""Engine → parameter value that makes it return every loopless plan of optimal length."""

_FAILED = {Status.INTERNAL_ERROR, Status.UNSUPPORTED_PROBLEM, Status.MEMOUT, Status.TIMEOUT}


def _report_failures(planner: Any) -> None:
    """Make an anytime engine's failure a result instead of a hang.

    UP's PDDL anytime planners run the engine in a thread that hands each
    result to the caller through a queue; when that thread raises (the engine's
    process could not be started or read), nothing reaches the queue and
    ``get_solutions`` waits forever. Wrapped here, the failure is the last
    result, ``INTERNAL_ERROR`` with its message, which :meth:`_solve` reports
    in one line.
    """
    solve = getattr(planner, "_solve", None)
    if solve is None or not callable(solve):
        return

    def reported(*args: Any, **kwargs: Any) -> Any:
        try:
            return solve(*args, **kwargs)
        except Exception as exc:
            message = LogMessage(LogLevel.ERROR, f"{type(exc).__name__}: {exc}")
            return PlanGenerationResult(Status.INTERNAL_ERROR, None, str(planner.name), log_messages=[message])

    with contextlib.suppress(AttributeError, TypeError):
        planner._solve = reported


def _private_files(planner: Any) -> None:
    """Keep a Fast Downward-based engine's intermediate file beside its plan file, in UP's private folder.

    Fast Downward's driver (fast-downward, SymK) writes its translated task to
    ``output.sas`` in the working directory unless ``--sas-file`` names
    another: two runs at once in one folder (a study's workers, a parallel test
    run) then read each other's task. UP gives every run its own temporary
    folder for the domain, problem and plan; the task goes there too.
    """
    for name in ("_get_cmd", "_get_anytime_cmd"):
        build = getattr(planner, name, None)
        if build is None or not callable(build):
            continue

        def private(domain: str, problem: str, plan: str, *, _build: Any = build) -> Any:
            cmd = list(_build(domain, problem, plan))
            if "--plan-file" in cmd and "--sas-file" not in cmd:
                at = cmd.index("--plan-file") + 2
                cmd[at:at] = ["--sas-file", os.path.join(os.path.dirname(plan), "output.sas")]
            return cmd

        with contextlib.suppress(AttributeError, TypeError):
            setattr(planner, name, private)


def environment() -> Environment:
    """The UP environment physplan plans in: UP's global one.

    Not a private one: UP 1.3 grounds some actions (in its validator and
    simulator) in the global environment whatever the problem's, and then
    refuses to mix the two.
    """
    return get_environment()


@contextlib.contextmanager
def quiet_credits() -> Iterator[None]:
    """Engines print their credits on stdout when created; physplan's output (``--json``) must stay clean."""
    env = environment()
    stream = env.credits_stream
    env.credits_stream = None
    try:
        yield
    finally:
        env.credits_stream = stream


class UpTaskPlanner:
    """A :class:`~physplan.plugin.protocols.TaskPlanner` over the UP engine ``engine``.

    :param engine: the engine's name in UP's factory (``symk``, ``fast-downward``...).
    :param top_k: the engine enumerates every plan up to a length bound (needed for ``mode="all"``).
    """

    def __init__(self, engine: str, *, top_k: bool = False) -> None:
        self.engine = engine
        self.top_k = top_k

    def plans(self, domain: Domain, problem: Problem, limits: PlanLimits) -> UpPlanStream:
        """The engine's plans as physplan trace classes, lazily (nothing runs until iteration).

        :raises PlanningError: for an unknown mode.
        """
        if limits.mode not in ("all", "shortest"):
            raise PlanningError(f"up:{self.engine}: unknown mode {limits.mode!r}; modes: all, shortest")
        return UpPlanStream(self, domain, problem, limits)


class UpPlanStream:
    """The lazy result of :meth:`UpTaskPlanner.plans`; ``horizon`` is the plan-length bound used."""

    def __init__(self, planner: UpTaskPlanner, domain: Domain, problem: Problem, limits: PlanLimits) -> None:
        self.planner = planner
        self.domain = domain
        self.problem = problem
        self.limits = limits
        self.horizon: int | None = None
        self.status: PlanStatus = PlanStatus.UNSOLVABLE

    @property
    def label(self) -> str:
        return f"up:{self.planner.engine}"

    def _engine_class(self, up_problem: Any) -> Any:
        factory = environment().factory
        if self.planner.engine not in factory.engines:
            raise NotAvailableError(
                f"{self.label}: UP has no engine {self.planner.engine!r}; installed: {', '.join(factory.engines)}"
            )
        engine = factory.engine(self.planner.engine)
        if not engine.supports(up_problem.kind):
            features = ", ".join(sorted(up_problem.kind.features))
            raise CapabilityError(f"{self.label}: the UP engine does not support this problem's kind ({features})")
        return engine

    def _solve(self, domain: Domain, problem: Problem, **params: Any) -> Iterator[tuple[GroundAction, ...]]:
        """Every plan the engine returns for ``problem`` (oneshot without params, anytime with them)."""
        up_problem, names = to_up(domain, problem, environment())
        engine = self._engine_class(up_problem)
        factory = environment().factory
        if params or not engine.is_oneshot_planner():
            with quiet_credits(), factory.AnytimePlanner(name=self.planner.engine, params=params) as planner:
                _report_failures(planner)
                _private_files(planner)
                results = list(planner.get_solutions(up_problem))
        else:
            with quiet_credits(), factory.OneshotPlanner(name=self.planner.engine) as planner:
                _private_files(planner)
                results = [planner.solve(up_problem)]
        for result in results:
            if result.status in _FAILED:
                why = "; ".join(m.message.strip() for m in result.log_messages or () if m.message.strip())
                raise PlanningError(
                    f"{self.label}: the engine ended with {result.status.name}" + (f": {why}" if why else "")
                )
            if result.plan is not None:
                yield plan_from_up(result.plan, names)

    def _top_k(self, domain: Domain, problem: Problem, bound: int) -> Iterator[tuple[GroundAction, ...]]:
        # SymK's bound is exclusive; loopless ("simple") plans lose no perfectly justified one
        return self._solve(domain, problem, number_of_plans=None, loopless=True, plan_cost_bound=bound + 1)

    def _all_optimal(self) -> list[tuple[GroundAction, ...]] | None:
        """Every loopless optimal plan in one run, for engines that can (SymK's top-quality search); else None."""
        config = _TOP_QUALITY.get(self.planner.engine)
        return (
            None if config is None else list(self._solve(self.domain, self.problem, symk_anytime_search_config=config))
        )

    def _default_bound(self) -> int | None:
        lengths = []
        for alternative in self.problem.goal:
            single = self.problem.model_copy(update={"goal": (alternative,)})
            first = next(self._solve(self.domain, single, number_of_plans=1, loopless=True), None)
            if first is not None:
                lengths.append(len(first))
        return max(lengths) + self.limits.extra_levels if lengths else None

    def _classes(self) -> list[TaskPlan]:
        traces = PlanTraces(self.domain, self.problem)
        if self.limits.mode == "shortest":
            raw = list(self._solve(self.domain, self.problem))
            plans = traces.classes(raw, justify=True)
            if self.limits.horizon is not None:  # the engine cannot be bounded: its plan is kept or not
                plans = [p for p in plans if len(p.actions) <= self.limits.horizon]
                self.horizon = self.limits.horizon
            else:
                self.horizon = max((len(p.actions) for p in plans), default=None)
            return plans
        if not self.planner.top_k:
            raise CapabilityError(f"{self.label}: the engine returns one plan; it cannot enumerate all plans")
        if self.limits.horizon is None and self.limits.extra_levels == 0 and len(self.problem.goal) == 1:
            # one alternative: its shortest plans are exactly the plans within the default bound
            optimal = self._all_optimal()
            if optimal is not None:
                self.horizon = min((len(p) for p in optimal), default=None)
                return traces.classes(optimal, justify=True)
        bound = self.limits.horizon if self.limits.horizon is not None else self._default_bound()
        self.horizon = bound
        if bound is None:
            return []
        if bound == 0:  # only the empty plan fits: no engine run needed
            return [TaskPlan(steps=(), goal=traces.satisfied(traces.init))] if traces.is_plan(()) else []
        return traces.classes(self._top_k(self.domain, self.problem, bound), justify=True)

    def __iter__(self) -> Iterator[TaskPlan]:
        for count, plan in enumerate(self._classes(), start=1):
            self.status = PlanStatus.SOLVED
            yield plan
            if self.limits.max_plans is not None and count >= self.limits.max_plans:
                return
