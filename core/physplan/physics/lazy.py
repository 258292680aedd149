"""The plans' prefix tree played on demand, with shared outcomes and nogoods (both search modes use it).

:class:`LazyTree` plays the nodes of a :class:`~physplan.physics.playout.PrefixTree`
either all of them (:meth:`LazyTree.play_all`, the exhaustive mode: the same
scheduling as :func:`~physplan.physics.playout.execute_tree`) or the ones a
search asks for (:meth:`LazyTree.play`).

**Shared outcomes.** An action's outcome is a pure function of its motion
request: the world, the start state and the objects held, the kind, the roles
the physics reads, the seed and the budget (the propagator is reset and set to
the state before every action, and the motion planner is built afresh). Two
nodes whose requests agree on all of those play out alike, whatever task path
reached them and whatever their *task-level* roles (``Role.task_level``: a
push's ``opens`` and ``path``) say. Such a node is played once; the others
reuse its outcome (:attr:`LazyTree.shared` counts them). The seed is part of
the key: it is ``action_seed(seed, position)``, so reuse happens between nodes
at the same position in their plans, and a seeded motion planner (KPIECE1,
or the tracker's fallback) gives exactly what replaying each node would.

**Nogoods.** A failure is an outcome like any other: a node that reaches the
same request as a failed one reuses the failure (a nogood *from a state*).
A refusal the kind declares static (``Refusal.static``: too heavy, decided
from the world alone) fails the action from every state: :meth:`LazyTree.static_nogoods`
finds them before anything is played, by posing each distinct action's
problem once, so that a search can prune every plan containing one.
"""

from __future__ import annotations

import heapq
import time
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, wait
from dataclasses import dataclass, field
from functools import partial
from typing import Any

from physplan.actions.requests import motion_request, resolve_roles, scenario_world
from physplan.errors import ComponentError
from physplan.models import ActionOutcome, ActionStatus, Grip, GroundAction, MotionRequest, Refusal, Scenario
from physplan.physics.playout import (
    ActionTask,
    PrefixTree,
    Progress,
    ProgressEvent,
    _alarm,
    _next_deadline,
    _result,
    _skipped,
    action_seed,
    evaluate_action,
    with_terms,
)
from physplan.plugin.protocols import ActionKind, Executor

__all__ = ["LazyTree", "physical_roles"]

Key = tuple[Any, ...]


def physical_roles(kind: ActionKind, roles: Sequence[tuple[str, str]]) -> tuple[tuple[str, str], ...]:
    """The (role, object) pairs of an action that its physics reads: all but the kind's task-level roles."""
    spec = kind.spec
    kept = []
    for name, value in roles:
        role = spec.role(name)
        if role is None or not role.task_level:
            kept.append((name, value))
    return tuple(kept)


@dataclass
class _Pending:
    """A node whose request is being played, and the nodes waiting for the same outcome."""

    index: int
    key: Key
    began: float
    followers: list[int] = field(default_factory=list)


class LazyTree:
    """A prefix tree whose nodes are played when asked, each physically distinct request once.

    :param scenario: the scenario the plans belong to.
    :param tree: the plans' prefix tree; its nodes' ``outcome`` are filled in as they are played.
    :param physics: propagator name; ``motion``: motion planner name (with their options).
    :param seed: the run's seed (each node's is ``action_seed(seed, position)``).
    :param budget: propagations per action (None: the request's default).
    :param executor: where actions run; ``slots``: how many at a time.
    :param guard: wall-clock limit [s] per action on top of its budget.
    :param progress: called with a :class:`~physplan.physics.playout.ProgressEvent` as nodes settle.
    """

    def __init__(
        self,
        scenario: Scenario,
        tree: PrefixTree,
        *,
        physics: str,
        motion: str,
        seed: int,
        budget: int | None = None,
        executor: Executor,
        slots: int = 1,
        physics_options: Mapping[str, Any] | None = None,
        motion_options: Mapping[str, Any] | None = None,
        guard: float | None = None,
        progress: Progress | None = None,
    ) -> None:
        self.scenario = scenario
        self.tree = tree
        self.world = scenario_world(scenario)
        self.physics = physics
        self.motion = motion
        self.seed = seed
        self.budget = budget
        self.executor = executor
        self.slots = max(1, slots)
        self.physics_options = dict(physics_options or {})
        self.motion_options = dict(motion_options or {})
        self.guard = guard
        self.progress = progress
        self.played = 0
        """Nodes simulated (their request sent to the motion planner, or refused by their kind)."""
        self.shared = 0
        """Nodes that reused the outcome of a physically identical node."""
        self.propagations = 0
        """Propagations the simulated nodes spent."""
        self.physics_time = 0.0
        """Wall time [s] the simulated nodes spent inside their propagators (summed over workers)."""
        self.settled = 0
        self._kinds: dict[str, ActionKind] = {}
        self._roles: dict[str, tuple[str | None, tuple[tuple[str, str], ...]]] = {}
        self._outcomes: dict[Key, ActionOutcome] = {}
        self._pending: dict[Future[ActionOutcome], _Pending] = {}
        self._waiting: dict[Key, _Pending] = {}
        self.on_settle: Callable[[int], None] | None = None
        """Called with a node's index when its outcome is known (a search listens)."""

    # -- what a node is --------------------------------------------------------------------

    def kind(self, name: str) -> ActionKind:
        """The action kind ``name``, built once per tree."""
        if name not in self._kinds:
            from physplan.plugin.manager import get_plugin_manager

            self._kinds[name] = get_plugin_manager().component("action", name).create()
        return self._kinds[name]

    def roles(self, action: GroundAction) -> tuple[str | None, tuple[tuple[str, str], ...]]:
        """(kind, roles) of ``action``, resolved once."""
        text = str(action)
        if text not in self._roles:
            self._roles[text] = resolve_roles(self.scenario, action)
        return self._roles[text]

    def identity(self, index: int) -> tuple[str | None, tuple[tuple[str, str], ...]]:
        """What node ``index``'s physics depends on besides its start: its kind and physical roles."""
        kind, roles = self.roles(self.tree.nodes[index].action)
        return kind, (roles if kind is None else physical_roles(self.kind(kind), roles))

    def start(self, index: int) -> tuple[tuple[float, ...], tuple[Grip, ...]] | None:
        """The start state and held objects of node ``index``; None while its parent is unplayed or failed."""
        node = self.tree.nodes[index]
        if node.parent is None:
            return self.world.initial_state(), ()
        parent = self.tree.nodes[node.parent].outcome
        if parent is None or parent.status is not ActionStatus.SOLVED:
            return None
        return parent.end_state, parent.held

    def request(self, index: int) -> MotionRequest:
        """The motion request of node ``index`` (its parent must be solved)."""
        start = self.start(index)
        if start is None:
            raise ComponentError(f"node {index} cannot be played: its parent is not solved")
        node = self.tree.nodes[index]
        state, held = start
        return motion_request(
            self.scenario, node.action, state, seed=action_seed(self.seed, node.position), budget=self.budget, held=held
        )

    def key(self, request: MotionRequest, index: int) -> Key:
        """What the outcome of ``request`` depends on: two nodes with the same key play out alike."""
        kind, physical = self.identity(index)
        return (
            kind,
            physical,
            request.state,
            request.held,
            request.seed,
            request.budget,
            request.step_size,
            request.min_control_steps,
            request.max_control_steps,
            request.time_limit,
        )

    # -- nogoods ------------------------------------------------------------------------------

    def static_nogoods(self) -> dict[int, str]:
        """Node index → why its action is refused from every state (a static refusal of its kind).

        Each distinct (kind, physical roles) is posed once, from the initial
        state; only refusals the kind declares static count.
        """
        from physplan.physics.playout import _guarded

        found: dict[tuple[Any, ...], str | None] = {}
        out: dict[int, str] = {}
        initial = self.world.initial_state()
        for node in self.tree.nodes:
            kind_name, physical = self.identity(node.index)
            if kind_name is None:
                continue
            key = (kind_name, physical)
            if key not in found:
                request = motion_request(self.scenario, node.action, initial, budget=self.budget)
                problem = _guarded(
                    f"action kind {kind_name!r}",
                    f"posing the problem of {node.action}",
                    partial(self.kind(kind_name).problem, request),
                )
                found[key] = (
                    f"{node.action} is refused from every state ({problem.status.value}: {problem.message})"
                    if isinstance(problem, Refusal) and problem.static
                    else None
                )
            why = found[key]
            if why is not None:
                out[node.index] = why
        return out

    # -- playing ------------------------------------------------------------------------------

    def _settle(self, index: int, outcome: ActionOutcome) -> None:
        node = self.tree.nodes[index]
        node.outcome = outcome
        self.settled += 1
        if self.progress is not None:
            self.progress(
                ProgressEvent(
                    "motion planning",
                    self.settled,
                    len(self.tree),
                    self._running(),
                    finished=outcome,
                    position=node.position,
                )
            )
        if self.on_settle is not None:
            self.on_settle(index)
        if outcome.status is not ActionStatus.SOLVED:
            self._skip_below(index, outcome)

    def _skip_below(self, index: int, failed: ActionOutcome) -> None:
        stack = list(reversed(self.tree.nodes[index].children))
        while stack:
            node = self.tree.nodes[stack.pop()]
            if node.outcome is not None:
                continue
            kind, _ = self.roles(node.action)
            skipped = _skipped(node.action, kind, failed.end_state, failed)
            self._settle(node.index, skipped if kind is None else with_terms(self.kind(kind), skipped))

    def _running(self) -> tuple[str, ...]:
        return tuple(
            str(self.tree.nodes[p.index].action) for p in sorted(self._pending.values(), key=lambda p: p.index)
        )

    def _shared(self, index: int, outcome: ActionOutcome) -> ActionOutcome:
        """``outcome`` as node ``index``'s: the same physics under the node's own ground action."""
        action = self.tree.nodes[index].action
        return outcome if outcome.action == action else outcome.model_copy(update={"action": action})

    def _launch(self, index: int) -> bool:
        """Play node ``index``, or reuse or wait for an identical request; True when a task was submitted."""
        request = self.request(index)
        key = self.key(request, index)
        known = self._outcomes.get(key)
        if known is not None:
            self.shared += 1
            self._settle(index, self._shared(index, known))
            return False
        waiting = self._waiting.get(key)
        if waiting is not None:
            waiting.followers.append(index)
            return False
        task = ActionTask(request, self.physics, self.motion, self.physics_options, self.motion_options)
        if self.progress is not None:  # before submit: an in-process executor runs the call inside it
            running = (*self._running(), str(self.tree.nodes[index].action))
            self.progress(ProgressEvent("motion planning", self.settled, len(self.tree), running))
        with _alarm(self.guard, f"{self.tree.nodes[index].action}"):
            future = self.executor.submit(evaluate_action, task)
        pending = _Pending(index, key, time.monotonic())
        self._pending[future] = pending
        self._waiting[key] = pending
        return True

    def _collect(self, *, first: bool) -> list[int]:
        """Wait for pending tasks (the first to finish, or all) and settle them; the indices settled."""
        done: list[int] = []
        while self._pending:
            timeout = _next_deadline({f: (p.index, p.began) for f, p in self._pending.items()}, self.guard)
            finished, _ = wait(list(self._pending), timeout=timeout, return_when=FIRST_COMPLETED)
            if not finished:
                oldest = min(self._pending.values(), key=lambda p: p.began)
                action = self.tree.nodes[oldest.index].action
                raise ComponentError(
                    f"{action}: motion planner {self.motion!r} with propagator {self.physics!r} did not finish "
                    f"within {self.guard:g} s (the per-action guard; --action-timeout); "
                    f"{time.monotonic() - oldest.began:.0f} s so far"
                )
            for future in sorted(finished, key=lambda f: self._pending[f].index):
                pending = self._pending.pop(future)
                outcome = _result(future, self.tree.nodes[pending.index].action)
                self.played += 1
                self.propagations += outcome.propagations
                self.physics_time += outcome.physics_time
                self._waiting.pop(pending.key, None)
                self._outcomes[pending.key] = outcome
                self._settle(pending.index, outcome)
                done.append(pending.index)
                for follower in pending.followers:
                    self.shared += 1
                    self._settle(follower, self._shared(follower, outcome))
                    done.append(follower)
            if first:
                break
        return done

    def play(self, indices: Sequence[int]) -> None:
        """Play the nodes ``indices`` (each ready: its parent solved, itself unplayed), up to ``slots`` at a
        time, and return when all are settled."""
        queue = [i for i in dict.fromkeys(indices) if self.tree.nodes[i].outcome is None]
        try:
            while queue or self._pending:
                while queue and len(self._pending) < self.slots:
                    index = queue.pop(0)
                    if self.tree.nodes[index].outcome is None:
                        self._launch(index)
                if self._pending:
                    self._collect(first=True)
        finally:
            self._abandon()

    def play_all(self, should_stop: Callable[[], bool] | None = None) -> None:
        """Play every node (the exhaustive mode): when a slot frees, the ready node with the longest chain
        of actions below it goes next, as :func:`~physplan.physics.playout.execute_tree` schedules them.

        :param should_stop: asked before each node is launched; when it says so, no more are (those
            running finish) and the nodes not launched stay unplayed.
        """
        ready: list[tuple[int, int]] = [(-self.tree.nodes[i].height, i) for i in self.tree.roots]
        heapq.heapify(ready)

        def expand(indices: Sequence[int]) -> None:
            for index in indices:
                node = self.tree.nodes[index]
                if node.outcome is not None and node.outcome.status is ActionStatus.SOLVED:
                    for child in node.children:
                        if self.tree.nodes[child].outcome is None:
                            heapq.heappush(ready, (-self.tree.nodes[child].height, child))

        try:
            while ready or self._pending:
                while ready and len(self._pending) < self.slots:
                    if should_stop is not None and should_stop():
                        ready.clear()
                        break
                    _, index = heapq.heappop(ready)
                    if self.tree.nodes[index].outcome is not None:
                        continue
                    if not self._launch(index) and self.tree.nodes[index].outcome is not None:
                        expand([index])
                if self._pending:
                    expand(self._collect(first=True))
        finally:
            self._abandon()

    def _abandon(self) -> None:
        """Forget tasks still pending (an error or an interruption left them): their nodes stay unplayed."""
        for future in self._pending:
            future.cancel()
        self._pending.clear()
        self._waiting.clear()
