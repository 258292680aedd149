"""How a run searched its plans: the mode, what it played and reused, what it pruned and why, and whether
its answer is proven (:class:`SearchSummary`, the report's ``search``).

Two modes evaluate the same prefix tree of plans
(:attr:`~physplan.RunOptions.search`):

- ``exhaustive`` (the paper's): every plan is played out action by action
  until it ends or an action fails;
- ``best-first``: plans are played lazily, the one whose cost floor scores
  lowest first; a plan is left unplayed when a *nogood* makes it infeasible
  (an action the kind refuses from every state) or when its *bound* (what it
  has cost so far plus the floors of what remains) already loses to the best
  complete plan under the cost model's ranking (docs/performance.md).

In both modes an action whose physics cannot differ from one already played
(same start state, kind, physical roles and seed) reuses that outcome.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from physplan.models._base import Finite, FrozenModel

__all__ = ["SEARCH_MODES", "SearchMode", "SearchPoint", "SearchSummary"]

SearchMode = Literal["exhaustive", "best-first"]
SEARCH_MODES: tuple[SearchMode, ...] = ("exhaustive", "best-first")
"""The search modes: ``exhaustive`` (every plan played out; the paper's) and ``best-first``."""


class SearchPoint(FrozenModel):
    """One step of the anytime record: a new best plan, found after so much work."""

    propagations: int = Field(ge=0, description="propagations spent when it was found")
    actions: int = Field(ge=0, description="actions played out when it was found")
    plan: int = Field(ge=1, description="id of the best complete feasible plan then")
    score: Finite | None = Field(None, description="its score under the search's ranking (None without one)")
    bound: Finite | None = Field(
        None, description="the lowest bound of the plans still open then (None: none open, or no bounds)"
    )


class SearchSummary(FrozenModel):
    """What the search did, in counts that are a pure function of the inputs and the seed (unless stopped).

    Every plan of the run is exactly one of: ``evaluated`` (played to its last
    action, feasible), ``infeasible`` (an action failed or was refused; a plan
    that reached a failure already met from the same state reuses it), pruned
    by a ``nogood`` (an action refused whatever the state: infeasible without
    playing it), pruned by its ``bound`` (it cannot beat the chosen plan), or
    ``not_reached`` (the run stopped before deciding it).
    """

    mode: SearchMode = Field("exhaustive", description="the search mode of the run")
    complete: bool = Field(True, description="every plan was decided (the run was not stopped)")
    proven: bool = Field(
        True,
        description="the chosen plan is the best under the cost model's ranking: the run was complete and "
        "every bound it pruned with held on every action it measured",
    )
    stopped: str = Field("", description="why the run stopped before deciding every plan; '' if it did not")
    note: str = Field("", description="what the verdict is worth, for people (not proven, bounds not used ...)")
    ranking: str = Field(
        "",
        description="how the search was exact: 'bounded' (the cost model's score can be bounded, plans are "
        "pruned by it) or 'all plans' (the score needs every plan: only nogoods prune)",
    )
    plans: int = Field(0, ge=0, description="task plans of the run")
    evaluated: int = Field(0, ge=0, description="plans played out to their end, feasible")
    infeasible: int = Field(0, ge=0, description="plans played until an action failed")
    nogood: int = Field(0, ge=0, description="plans pruned by a nogood (infeasible without playing them)")
    bound: int = Field(0, ge=0, description="plans pruned by their bound (they cannot beat the chosen plan)")
    not_reached: int = Field(0, ge=0, description="plans left undecided because the run stopped")
    actions: int = Field(0, ge=0, description="distinct actions of the plans' prefix tree")
    played: int = Field(0, ge=0, description="actions simulated (a motion planner called, or a kind's refusal)")
    shared: int = Field(0, ge=0, description="actions that reused the outcome of a physically identical one")
    propagations: int = Field(0, ge=0, description="propagations the simulated actions spent")
    floor_violations: tuple[str, ...] = Field(
        (), description="actions whose measured cost fell below the floor the search assumed (then not proven)"
    )
    floor_margins: tuple[tuple[str, Finite], ...] = Field(
        (),
        description="(cost term, the smallest measured value over its floor among the actions played): how much "
        "room the floors left (below 1 is a violation)",
    )
    horizon: str = Field("", description="which plans the task-planning horizon covers, and any it cut")
    record: tuple[SearchPoint, ...] = Field((), description="each new best plan as the search went (anytime)")
    normalisers: tuple[tuple[str, Finite], ...] = Field(
        (), description="(component, value) the bounded ranking normalised by, when it has fixed ones"
    )
