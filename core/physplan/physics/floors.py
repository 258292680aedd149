"""Cost floors chained along the plans: what the actions not played yet cost at least.

The motion planner bounds one action from what is known of its start
(:class:`~physplan.plugin.protocols.CostFloors`); :class:`FloorChains` chains
those bounds down the prefix tree from any *frontier* (the last node played,
whose end state is known exactly): the first node below it starts from that
exact state, each later one from the end estimate of the node before. A
planner without floors gives floor 0 to every term and knows nothing of the
end state, which is always admissible for cost terms that are never negative.

:meth:`FloorChains.violations` checks a played node against the floor it had
from its exact start: a measured term below its floor, or an end state the
floor's end estimate does not allow, is reported (the search's verdict is then
not proven).
"""

from __future__ import annotations

import math

from physplan.errors import ComponentError
from physplan.models import ActionOutcome, ActionStatus, Floor, StartEstimate
from physplan.physics.lazy import LazyTree
from physplan.physics.playout import _guarded, action_seed
from physplan.plugin.protocols import CostFloors, MotionPlanner

__all__ = ["FloorChains"]

_TOLERANCE = 1e-9
"""Relative slack [-] of a violation check (sums of the same terms in another order differ in the last bits)."""


class FloorChains:
    """The floors of a :class:`~physplan.physics.lazy.LazyTree`'s nodes, chained from frontiers, memoised.

    :param lazy: the tree being played.
    :param planner: the run's motion planner (built in this process); its floors are used when it has them.
    :param label: how messages name it.
    """

    def __init__(self, lazy: LazyTree, planner: MotionPlanner, label: str = "the motion planner") -> None:
        self.lazy = lazy
        self.planner: CostFloors | None = planner if isinstance(planner, CostFloors) else None
        self.label = label
        self._memo: dict[tuple[int | None, int], Floor] = {}

    @property
    def bounded(self) -> bool:
        """Whether the motion planner gives floors (else every floor is 0)."""
        return self.planner is not None

    def _exact(self, frontier: int | None) -> StartEstimate:
        if frontier is None:
            return StartEstimate(state=self.lazy.world.initial_state())
        outcome = self.lazy.tree.nodes[frontier].outcome
        if outcome is None or outcome.status is not ActionStatus.SOLVED:
            raise ComponentError(f"a floor was asked below node {frontier}, which is not solved")
        return StartEstimate(state=outcome.end_state)

    def floor(self, frontier: int | None, index: int) -> Floor:
        """The floor of node ``index`` when ``frontier`` (an ancestor, or None for the root) is the last
        node whose end is known exactly."""
        key = (frontier, index)
        found = self._memo.get(key)
        if found is not None:
            return found
        node = self.lazy.tree.nodes[index]
        start = self._exact(frontier) if node.parent == frontier else self.floor(frontier, _parent(node.parent)).end
        result = self._compute(index, start)
        self._memo[key] = result
        return result

    def exact(self, index: int) -> Floor:
        """The floor of node ``index`` from its exact start (its parent's end state)."""
        return self.floor(self.lazy.tree.nodes[index].parent, index)

    def _compute(self, index: int, start: StartEstimate) -> Floor:
        node = self.lazy.tree.nodes[index]
        kind, _ = self.lazy.roles(node.action)
        if kind is None:
            return Floor({}, start)  # a task-level action moves nothing
        if self.planner is None:
            return Floor({}, StartEstimate(state=start.state, exact=False, robot=(), moved=None))
        from physplan.actions.requests import motion_request

        request = motion_request(
            self.lazy.scenario,
            node.action,
            start.state,
            seed=action_seed(self.lazy.seed, node.position),
            budget=self.lazy.budget,
        )
        planner = self.planner
        found = _guarded(self.label, f"bounding {node.action}", lambda: planner.floor(request, start))
        if not isinstance(found, Floor):
            raise ComponentError(f"{self.label} bounded {node.action} with a {type(found).__name__}, not a Floor")
        for name, value in found.terms.items():
            if not (math.isfinite(value) and value >= 0):
                raise ComponentError(f"{self.label} gave {node.action} the floor {name} = {value!r}; floors are >= 0")
        return found

    def margins(self, index: int, outcome: ActionOutcome) -> dict[str, float]:
        """Term → measured value over its floor from the exact start, for the terms with a positive floor."""
        if outcome.status is not ActionStatus.SOLVED or self.planner is None:
            return {}
        floor = self.exact(index)
        found: dict[str, float] = {}
        for term in outcome.terms:
            bound = floor.terms.get(term.name)
            if bound and term.value is not None:
                found[term.name] = term.value / bound
        return found

    def violations(self, index: int, outcome: ActionOutcome) -> list[str]:
        """What ``outcome`` (node ``index`` played) measured below its floor, or where it ended outside it."""
        if outcome.status is not ActionStatus.SOLVED or self.planner is None:
            return []
        floor = self.exact(index)
        found: list[str] = []
        for term in outcome.terms:
            bound = floor.terms.get(term.name)
            if bound is None or term.value is None:
                continue
            if term.value < bound * (1 - _TOLERANCE) - _TOLERANCE:
                found.append(f"{outcome.action}: {term.name} {term.value:.6g} below its floor {bound:.6g} {term.unit}")
        end = outcome.end_state
        if len(end) >= 2 and not floor.end.contains_robot(end[0], end[1], tolerance=1e-6):
            found.append(
                f"{outcome.action}: the robot ended at ({end[0]:.3f}, {end[1]:.3f}) m, outside its floor's end"
            )
        return found


def _parent(index: int | None) -> int:
    if index is None:
        raise ComponentError("a floor chain ran above its frontier")
    return index
