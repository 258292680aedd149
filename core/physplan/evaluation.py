"""Playing task plans out in physics and pricing them.

The plans' action sequences form a **prefix tree**: plans that begin with the
same actions share the nodes of that prefix, and each node (one action, from
the end state of its parent) is simulated once. The outcome of a node depends
only on its start state, its action and its position in the plan (the
action's seed is derived from the run's seed and that position), so sharing a
prefix gives exactly what executing each plan alone would.

A node whose action fails is the end of its branch: every action below it is
:attr:`~physplan.ActionStatus.SKIPPED`, so its plans are infeasible.

Nodes are independent tasks of plain data once their parent is done; they go
to a :class:`concurrent.futures.Executor` (see :mod:`physplan.executors`), and
the results do not depend on which worker ran what, nor in which order.
"""

from __future__ import annotations

import hashlib
import heapq
import math
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Executor, Future, wait
from dataclasses import dataclass, field

from physplan.models import (
    ActionOutcome,
    ActionStatus,
    GroundAction,
    MotionKind,
    MotionRequest,
    PlanEvaluation,
    Scenario,
    TaskPlan,
    World,
)
from physplan.protocols import CostModel

__all__ = [
    "PrefixTree",
    "action_seed",
    "evaluate_action",
    "execute_tree",
    "motion_request",
    "price_plan",
]

ProgressCallback = Callable[[int, int, str], None]
"""``progress(done, total, what)``: ``done`` of ``total`` actions are settled; ``what`` names the last one."""


def action_seed(seed: int, position: int) -> int:
    """The seed of the action at 0-based ``position`` in a plan run with ``seed``.

    A pure function of the two, so a shared prefix is reproducible and any
    worker computes the same; hashed so that neighbouring seeds do not give
    shifted copies of each other's action seeds. Always in [1, 2³¹ − 1).
    """
    digest = hashlib.blake2b(f"physplan:{seed}:{position}".encode(), digest_size=8).digest()
    return int.from_bytes(digest, "big") % (2**31 - 2) + 1


@dataclass
class _Node:
    """One distinct prefix: its last action, its parent, and what happened."""

    index: int
    parent: int | None
    position: int
    action: GroundAction
    children: list[int] = field(default_factory=list)
    outcome: ActionOutcome | None = None
    height: int = 1
    """Longest chain of actions from this node down (itself included); run deep branches first."""


class PrefixTree:
    """The distinct action prefixes of a set of plans.

    ``leaves[i]`` is the node of plan ``i``'s last action; ``path(leaf)`` the
    nodes from the root down to it.
    """

    def __init__(self, plans: Sequence[TaskPlan]) -> None:
        self.nodes: list[_Node] = []
        self.roots: list[int] = []
        self.leaves: list[int | None] = []
        by_prefix: dict[tuple[str, ...], int] = {}
        for plan in plans:
            parent: int | None = None
            prefix: tuple[str, ...] = ()
            for position, action in enumerate(plan.actions):
                prefix = (*prefix, str(action))
                index = by_prefix.get(prefix)
                if index is None:
                    index = len(self.nodes)
                    self.nodes.append(_Node(index=index, parent=parent, position=position, action=action))
                    by_prefix[prefix] = index
                    (self.roots if parent is None else self.nodes[parent].children).append(index)
                parent = index
            self.leaves.append(parent)
        for node in reversed(self.nodes):  # children always come after their parent
            if node.children:
                node.height = 1 + max(self.nodes[c].height for c in node.children)

    def __len__(self) -> int:
        return len(self.nodes)

    def path(self, leaf: int | None) -> list[int]:
        """Node indices from the root to ``leaf`` (empty for an empty plan)."""
        out: list[int] = []
        while leaf is not None:
            out.append(leaf)
            leaf = self.nodes[leaf].parent
        return out[::-1]


def motion_request(
    scenario: Scenario, action: GroundAction, state: Sequence[float], *, seed: int, budget: int | None
) -> MotionRequest:
    """The request that plays ``action`` out from ``state``, roles resolved from its schema.

    :raises KeyError: if the domain has no schema for the action.
    """
    assert scenario.world is not None
    schema = scenario.domain.action(action.name)
    binding = action.binding(schema)
    roles = tuple((b.role, binding[b.parameter]) for b in schema.roles)
    extra = {} if budget is None else {"budget": budget}
    return MotionRequest(
        world=scenario.world,
        state=tuple(state),
        action=action,
        kind=schema.motion,
        roles=roles,
        seed=seed,
        **extra,
    )


def evaluate_action(physics: str, motion: str, request: MotionRequest) -> ActionOutcome:
    """Play one action out with fresh components built by name (runs in a worker).

    A fresh simulator per action keeps the outcome independent of whatever the
    process simulated before; the motion planner seeds itself from
    ``request.seed``. A push outcome gets its ``object_index`` filled in.
    """
    if request.kind is MotionKind.NONE:
        # A task-level action without motion changes nothing physical.
        return ActionOutcome(
            action=request.action, kind=request.kind, status=ActionStatus.SOLVED, end_state=request.state
        )
    from physplan.plugins import get_plugin_manager

    manager = get_plugin_manager()
    propagator = manager.component("propagator", physics).create()
    planner = manager.component("motion", motion).create()
    try:
        propagator.reset(request.world)
        outcome: ActionOutcome = planner.solve(request, propagator)
    finally:
        close = getattr(propagator, "close", None)
        if callable(close):
            close()
    return _with_object_index(outcome, request.world)


def _with_object_index(outcome: ActionOutcome, world: World) -> ActionOutcome:
    if outcome.kind is not MotionKind.PUSH or outcome.object_index is not None or outcome.object is None:
        return outcome
    try:
        index = world.movable_index(outcome.object)
    except KeyError:
        return outcome
    return outcome.model_copy(update={"object_index": index})


def _skipped(action: GroundAction, kind: MotionKind, state: tuple[float, ...], failed: GroundAction) -> ActionOutcome:
    return ActionOutcome(
        action=action,
        kind=kind,
        status=ActionStatus.SKIPPED,
        end_state=state,
        message=f"not attempted: {failed} failed before it",
    )


def execute_tree(
    scenario: Scenario,
    tree: PrefixTree,
    *,
    physics: str,
    motion: str,
    seed: int,
    budget: int | None,
    executor: Executor,
    slots: int = 1,
    progress: ProgressCallback | None = None,
) -> None:
    """Simulate every node of ``tree`` once, filling in each node's outcome.

    At most ``slots`` actions are in the executor at a time (its number of
    workers); when a slot frees, the ready node (parent solved) with the
    longest chain of actions below it goes next, so the critical path of the
    tree starts first and no worker idles while another holds a long branch
    back. Which worker runs what does not change any outcome.
    """
    assert scenario.world is not None
    total = len(tree)
    done = 0
    pending: dict[Future[ActionOutcome], int] = {}
    ready: list[tuple[int, int]] = []  # heap of (-height, node index)
    starts: dict[int, tuple[float, ...]] = {}

    def settle(what: str) -> None:
        nonlocal done
        done += 1
        if progress is not None:
            progress(done, total, what)

    def skip_below(index: int, failed: GroundAction, state: tuple[float, ...]) -> None:
        for child in tree.nodes[index].children:
            node = tree.nodes[child]
            kind = scenario.domain.action(node.action.name).motion
            node.outcome = _skipped(node.action, kind, state, failed)
            settle(str(node.action))
            skip_below(child, failed, state)

    def make_ready(indices: Sequence[int], state: tuple[float, ...]) -> None:
        for index in indices:
            starts[index] = state
            heapq.heappush(ready, (-tree.nodes[index].height, index))

    def fill_slots() -> None:
        while ready and len(pending) < max(1, slots):
            _, index = heapq.heappop(ready)
            node = tree.nodes[index]
            request = motion_request(
                scenario, node.action, starts.pop(index), seed=action_seed(seed, node.position), budget=budget
            )
            pending[executor.submit(evaluate_action, physics, motion, request)] = index

    make_ready(tree.roots, scenario.world.initial_state())
    fill_slots()
    while pending:
        finished, _ = wait(list(pending), return_when=FIRST_COMPLETED)
        for future in sorted(finished, key=lambda f: pending[f]):
            index = pending.pop(future)
            node = tree.nodes[index]
            node.outcome = future.result()
            settle(str(node.action))
            if node.outcome.status is ActionStatus.SOLVED:
                make_ready(node.children, node.outcome.end_state)
            else:
                skip_below(index, node.action, node.outcome.end_state)
        fill_slots()


def price_plan(plan_id: int, plan: TaskPlan, outcomes: Sequence[ActionOutcome], cost: CostModel) -> PlanEvaluation:
    """Price a played-out plan: each action's cost, and the push and move totals C_p, C_m.

    An unsolved (failed or skipped) action costs infinity whatever the cost
    model says; a total is ``None`` (infinite) when one of its actions is, so
    the plan is feasible exactly when every action was solved. ``alpha`` is
    left for the ranking.
    """
    costs: list[float | None] = []
    push, move = 0.0, 0.0
    for outcome in outcomes:
        value = math.inf if outcome.status is not ActionStatus.SOLVED else float(cost.action_cost(outcome))
        costs.append(None if math.isinf(value) else value)
        if outcome.kind is MotionKind.PUSH:
            push += value
        elif outcome.kind is MotionKind.MOVE:
            move += value
    return PlanEvaluation(
        plan_id=plan_id,
        plan=plan,
        outcomes=tuple(outcomes),
        costs=tuple(costs),
        push_cost=push if math.isfinite(push) else None,
        move_cost=move if math.isfinite(move) else None,
    )
