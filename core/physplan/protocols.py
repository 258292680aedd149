"""What each kind of component must do. Plugins implement these structurally."""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import Protocol, runtime_checkable

import numpy as np
import numpy.typing as npt

from physplan.models import (
    ActionOutcome,
    Domain,
    MotionRequest,
    Override,
    PlanEvaluation,
    PlanLimits,
    PlanStatus,
    Problem,
    Ranking,
    Scenario,
    StepLog,
    TaskPlan,
    World,
)

__all__ = ["CostModel", "KnowledgeSource", "MotionPlanner", "PlanStream", "Propagator", "TaskPlanner"]


@runtime_checkable
class KnowledgeSource(Protocol):
    """Reads scenario files into a :class:`~physplan.Scenario`."""

    def can_load(self, path: Path) -> bool:
        """Whether this source reads ``path`` (usually by suffix)."""

    def load(self, path: Path, overrides: Sequence[Override] = ()) -> Scenario:
        """Read ``path``, with ``overrides`` applied to it as written (before any check).

        The scenario records the overrides it applied. A source that cannot
        apply overrides raises for any.

        :raises ScenarioError: naming the file and element (an unknown entity or
            property of an override, or a value out of range, included).
        """

    def validate(self, path: Path, overrides: Sequence[Override] = ()) -> list[str]:
        """Every problem of ``path`` (with ``overrides`` applied), one human line each; empty when clean."""


@runtime_checkable
class PlanStream(Protocol):
    """The lazy result of :meth:`TaskPlanner.plans`.

    ``horizon`` and ``status`` are final once the stream is exhausted.
    """

    horizon: int | None
    status: PlanStatus

    def __iter__(self) -> Iterator[TaskPlan]: ...


@runtime_checkable
class TaskPlanner(Protocol):
    """Enumerates task plans, lazily, in a deterministic order."""

    def plans(self, domain: Domain, problem: Problem, limits: PlanLimits) -> PlanStream:
        """Every plan within ``limits``; an unsolvable problem yields none with status unsolvable."""


@runtime_checkable
class Propagator(Protocol):
    """A physics simulator behind one float state vector (see DESIGN.md).

    The state is robot ``(x, y, vx, vy)`` then each movable object
    ``(x, y, yaw, vx, vy, wz)`` in scenario order, in SI units.
    """

    def reset(self, world: World) -> None:
        """Build the simulation of ``world`` at its start state."""

    def get_state(self) -> npt.NDArray[np.float64]:
        """The current state vector."""

    def set_state(self, state: Sequence[float] | npt.NDArray[np.float64]) -> None:
        """Write a state; a step from it does not depend on what was simulated before."""

    def step(self, control: Sequence[float], duration: float) -> StepLog:
        """Apply force ``control`` = (fx, fy) [N] to the robot for ``duration`` [s]."""

    def required_push_force(self, name: str) -> float:
        """Force [N] needed to slide movable object ``name`` (μ·m·g)."""

    def freeze(self, names: Iterable[str]) -> None:
        """Hold the named movable objects still (they cost nothing to simulate); others move."""


@runtime_checkable
class MotionPlanner(Protocol):
    """Plays out one ground action in physics."""

    def solve(self, request: MotionRequest, propagator: Propagator) -> ActionOutcome:
        """Plan the action from ``request.state``; never raises for a failed search (that is a status)."""


@runtime_checkable
class CostModel(Protocol):
    """Prices actions and ranks plans."""

    def action_cost(self, outcome: ActionOutcome) -> float:
        """Cost of one executed action; ``math.inf`` when it failed."""

    def rank(self, evaluations: Sequence[PlanEvaluation], mu: float) -> Ranking:
        """Order the plans (best first) and say why each other one lost."""
