"""The options of one run: :class:`RunOptions`, the one description of what ``physplan.run`` does.

``physplan.run``, ``physplan run``, ``physplan execute``, ``physplan study``
and the executors all take this model, so every option is written (with its
unit, default and bounds) exactly once, here.
"""

from __future__ import annotations

from typing import Any

from pydantic import Field, field_validator

from physplan.models._base import Finite, FrozenModel
from physplan.models.components import RUN_KINDS
from physplan.models.scenario import Override
from physplan.models.search import SearchMode

__all__ = ["OptionValue", "RunOptions"]

OptionValue = str | int | float | bool
"""A component option's value as the command line and study files give it."""


class RunOptions(FrozenModel):
    """Which components play a scenario out, with which seed, budgets and limits.

    Everything here is plain data, so a run can be described, hashed, sent to
    a worker process and repeated. ``None`` means "the default": the
    configured component (``PHYSPLAN_DEFAULT_PROPAGATOR`` ...) or the
    component's own default.
    """

    planner: str | None = Field(None, description="task planner (default: graphplan)")
    physics: str | None = Field(None, description="propagator (default: pymunk)")
    motion: str | None = Field(
        None, description="motion planner (default: track, the repeatable one; kpiece1 is the paper's)"
    )
    cost: str | None = Field(None, description="cost model (default: paper)")
    executor: str | None = Field(None, description="where actions run (default: local)")
    mu: Finite | None = Field(
        None, ge=0, le=1, description="weight μ of the push cost in α, in [0, 1]: the paper cost model's option mu"
    )
    seed: int = Field(1, ge=1, description="the one seed (≥ 1) every action's seed is derived from")
    budget: int | None = Field(None, ge=1, description="propagations per action (default: the motion request's)")
    workers: int = Field(1, ge=1, description="worker processes evaluating actions; results do not depend on it")
    horizon: int | None = Field(None, ge=0, description="task-planning horizon T in levels (default: planner's rule)")
    extra_levels: int = Field(0, ge=0, description="levels added to the default horizon")
    max_plans: int | None = Field(None, ge=1, description="evaluate at most this many plans (the first in order)")
    search: SearchMode = Field(
        "exhaustive",
        description="how plans are evaluated: 'exhaustive' plays every plan out (the paper's); 'best-first' "
        "plays the most promising first and prunes plans that cannot win (docs/performance.md)",
    )
    search_width: int = Field(
        2,
        ge=1,
        le=64,
        description="best-first: actions played at a time, the next ones of the best open plans "
        "(part of the result, so the same with any number of workers)",
    )
    search_budget: int | None = Field(
        None,
        ge=1,
        description="stop the search after this many propagations in all, with the best plan so far "
        "(reproducible, unlike --time-limit); the report says it is not proven",
    )
    time_limit: Finite | None = Field(
        None,
        gt=0,
        description="stop the search after this wall-clock time [s], with the best plan so far; "
        "the report says it is not proven",
    )
    action_timeout: Finite | None = Field(
        None,
        gt=0,
        description="wall-clock guard per action [s] on top of the propagation budget; "
        "a component that exceeds it is an error (default: none in-process, 600 s with workers)",
    )
    overrides: tuple[Override, ...] = Field(
        (), description="what-if changes applied when the scenario is read (--set ENTITY.PROPERTY=VALUE)"
    )
    component_options: tuple[tuple[str, str, OptionValue], ...] = Field(
        (), description="(kind, option, value) given to the components' factories, e.g. ('propagator', 'substep', 0.01)"
    )
    pddl: tuple[str, ...] = Field(
        (),
        max_length=2,
        description="the PDDL domain and problem of a scene file that has its task apart (a TAMP benchmark scene)",
    )
    meshes: str | None = Field(
        None, description="the folder of a scene file's meshes (default: where its source looks)"
    )

    @field_validator("pddl")
    @classmethod
    def _pair(cls, value: tuple[str, ...]) -> tuple[str, ...]:
        if len(value) == 1:
            raise ValueError(f"--pddl takes a domain and a problem file, got one: {value[0]}")
        return value

    @field_validator("component_options")
    @classmethod
    def _known_kinds(cls, value: tuple[tuple[str, str, OptionValue], ...]) -> tuple[tuple[str, str, OptionValue], ...]:
        for kind, name, _ in value:
            if kind not in RUN_KINDS:
                raise ValueError(
                    f"component option {kind}.{name}: unknown kind {kind!r}; kinds: {', '.join(RUN_KINDS)}"
                )
        return value

    def options_for(self, kind: str) -> dict[str, Any]:
        """The options given to the factory of the ``kind`` component (``mu`` goes to the cost model)."""
        given: dict[str, Any] = {name: value for k, name, value in self.component_options if k == kind}
        if kind == "cost" and self.mu is not None:
            given.setdefault("mu", self.mu)
        return given
