"""Task plans: what a task planner returns."""

from __future__ import annotations

from enum import StrEnum

from pydantic import Field

from physplan.models._base import FrozenModel
from physplan.models.tasks import GroundAction

__all__ = ["PlanLimits", "PlanSet", "PlanStatus", "TaskPlan"]


class TaskPlan(FrozenModel):
    """One trace class of plans, in Foata normal form.

    ``steps`` are GraphPlan levels: the actions of one step are independent of
    each other and sorted. ``actions`` concatenates them (the linearisation
    that is executed).
    """

    steps: tuple[tuple[GroundAction, ...], ...] = Field(description="Foata steps, each sorted")
    goal: int = Field(0, ge=0, description="index of the goal alternative the plan reaches")

    @property
    def actions(self) -> tuple[GroundAction, ...]:
        """The canonical linearisation: the steps concatenated."""
        return tuple(action for step in self.steps for action in step)

    @property
    def height(self) -> int:
        """Number of steps (GraphPlan levels the plan needs)."""
        return len(self.steps)

    def sort_key(self) -> tuple[int, tuple[str, ...]]:
        """Plans are listed by (length, actions)."""
        return (len(self.actions), tuple(str(a) for a in self.actions))

    def __str__(self) -> str:
        return " ".join(str(a) for a in self.actions)


class PlanLimits(FrozenModel):
    """How far a task planner searches."""

    horizon: int | None = Field(None, ge=0, description="number of levels; None: the planner's default rule")
    extra_levels: int = Field(0, ge=0, description="levels added to the default horizon")
    max_plans: int | None = Field(None, ge=1, description="stop after this many plans")
    mode: str = Field("all", description="'all' plans or the 'shortest' one only")
    probe: int = Field(
        2,
        ge=0,
        description="levels the default horizon looks beyond itself for longer plans: it grows while they "
        "bring new plans, so none is dropped silently (0: the paper's rule alone)",
    )
    max_ground_actions: int | None = Field(
        None,
        ge=1,
        description="a planner that grounds refuses (physplan.errors.WorkLimitError) a task of more ground "
        "actions; None: no limit (physplan.plan_all sets the documented one, physplan.work_limits)",
    )
    max_grounding_steps: int | None = Field(
        None,
        ge=1,
        description="a planner that grounds refuses a task whose grounding tries more bindings; None: no limit",
    )


class PlanStatus(StrEnum):
    """Whether the task planner found any plan."""

    SOLVED = "solved"
    UNSOLVABLE = "unsolvable"


class PlanSet(FrozenModel):
    """Every plan a task planner returned, with the horizon it searched to."""

    status: PlanStatus = Field(description="solved when at least one plan was found")
    horizon: int | None = Field(description="levels searched (T); None if never decided")
    plans: tuple[TaskPlan, ...] = Field((), description="plans, ordered by (length, actions)")
    planner: str = Field("", description="name of the task planner used")
    note: str = Field("", description="which plans the horizon covers, and how many it or max_plans cut, for people")
