"""The paper's cost model (Akbari et al., ETFA 2015, Section IV-B): its components, priced from cost terms.

The model charges two components, as the paper does, each summing the cost
terms of a *physical quantity* that the action kinds measure in their physics
logs (:class:`physplan.CostTerm`):

- ``push`` [J/s], C_p: the power delivered to objects, quantity ``object_power``
  (the ``push`` kind's ``contact_power`` = Σ_k |F_k|·d_k/Δt_k, eq. 1 with F the
  force on the object; any other kind that measures it too, such as a pull);
- ``move`` [N·m·s], C_m: the robot's driving effort, quantity ``drive_effort``
  (the ``move`` kind's Σ_i |f_i|·Δt_i·ρ_i, eq. 2).

``paper-control`` prices ``push`` from the quantity ``control_power`` instead
(eq. 1 read with the robot's sampled control force), for comparison: measured,
it does not follow the pushed object's mass.

The model never names a kind: a kind is priced when it measures a quantity
the model sums, and the core checks that before a run. An action that was not
solved costs ``math.inf`` in each component it is charged in.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

from physplan.errors import PlanningError
from physplan.models import (
    ActionOutcome,
    CostBreakdown,
    CostComponent,
    CostSchema,
    LinearScore,
    PlanEvaluation,
    Ranking,
    Score,
)

from physplan_papercost.ranking import _TIE, MOVE, NORMALISERS, PUSH, Normaliser, rank

__all__ = ["PUSH_FORCES", "QUANTITIES", "PaperCost", "component_costs"]

PushForce = Literal["contact", "control"]
PUSH_FORCES: tuple[PushForce, ...] = ("contact", "control")
"""The readings of the force in eq. 1: on the pushed object (default), or the robot's control."""

QUANTITIES: dict[PushForce, dict[str, str]] = {
    "contact": {"object_power": PUSH, "drive_effort": MOVE},
    "control": {"control_power": PUSH, "drive_effort": MOVE},
}
"""Per reading of eq. 1: cost-term quantity → the component it is summed into."""


def component_costs(outcome: ActionOutcome, quantities: dict[str, str]) -> dict[str, float]:
    """Component → cost of one played-out action: the sum of its terms of each priced quantity.

    A component none of the action's terms feeds is left out (a move has no
    push cost); a term that was not measured (the action failed) makes its
    component infinite.
    """
    costs: dict[str, float] = {}
    for term in outcome.terms:
        component = quantities.get(term.quantity)
        if component is None:
            continue
        value = math.inf if term.value is None else term.value
        costs[component] = costs.get(component, 0.0) + value
    return costs


def _components(push_force: PushForce) -> tuple[CostComponent, ...]:
    pushes = tuple(q for q, c in QUANTITIES[push_force].items() if c == PUSH)
    return (
        CostComponent(
            name=MOVE,
            unit="N·m·s",
            description="c_m = Σ|f|·Δt·ρ: the robot's driving effort (eq. 2)",
            quantities=("drive_effort",),
        ),
        CostComponent(
            name=PUSH,
            unit="J/s",
            description="c_p = Σ|F|·d/Δt: the power spent on objects (eq. 1)"
            + (" with F the robot's control force" if push_force == "control" else ""),
            quantities=pushes,
        ),
    )


_ALPHA = Score(
    name="alpha",
    symbol="α",
    label="task-feasibility α",
    description="μ·C_p/max C_p + (1−μ)·C_m/max C_m over the feasible plans (eq. 4); lowest wins",
)
_ALPHA_FLOOR = Score(
    name="alpha",
    symbol="α",
    label="task-feasibility α (floor-normalised)",
    description="μ·C_p/max floor C_p + (1−μ)·C_m/max floor C_m, the maxima over every plan's floor; lowest wins",
)


class PaperCost:
    """The cost models registered as ``paper`` and ``paper-control``: C_p and C_m from the kinds' cost terms,
    α (eq. 4) to rank.

    :param mu: weight μ of the push cost in α, in [0, 1].
    :param push_force: the force of eq. 1: ``"contact"`` (``paper``: the force
        on the pushed object) or ``"control"`` (``paper-control``: the robot's
        control force).
    :param normaliser: ``"max"`` (the paper's α: normalised by the feasible
        plans' largest costs; no search can skip a plan and stay exact) or
        ``"floor"`` (normalised by the largest of every plan's floor: a
        :class:`~physplan.plugin.protocols.BoundedRanking`, which the
        best-first search prunes by).
    :raises PlanningError: for another push force or normaliser.
    """

    def __init__(self, mu: float = 0.5, push_force: PushForce = "contact", normaliser: Normaliser = "max") -> None:
        if push_force not in PUSH_FORCES:
            raise PlanningError(
                f"push_force must be one of {', '.join(PUSH_FORCES)} (the force of the paper's eq. 1), "
                f"got {push_force!r}"
            )
        if normaliser not in NORMALISERS:
            raise PlanningError(f"normaliser must be one of {', '.join(NORMALISERS)}, got {normaliser!r}")
        self.mu = float(mu)
        self.push_force: PushForce = push_force
        self.normaliser: Normaliser = normaliser
        self.quantities = QUANTITIES[push_force]
        parameters: tuple[tuple[str, str], ...] = (("μ", str(mu)),)
        if normaliser != "max":
            parameters += (("normaliser", normaliser),)
        score = _ALPHA if normaliser == "max" else _ALPHA_FLOOR
        self.schema = CostSchema(components=_components(push_force), score=score, parameters=parameters)

    def action_cost(self, outcome: ActionOutcome) -> dict[str, float]:
        """Component → cost from the action's measured terms (:func:`component_costs`); ``{}`` for none."""
        return component_costs(outcome, self.quantities)

    def rank(self, evaluations: Sequence[PlanEvaluation]) -> Ranking:
        """Rank by the task-feasibility parameter α; see :func:`physplan_papercost.ranking.rank`."""
        return rank(evaluations, self.mu, self.normaliser)

    def linear_score(self, floors: Sequence[CostBreakdown]) -> LinearScore | None:
        """α as a weighted sum of C_p and C_m when normalised by the plans' floors; None for the paper's α,
        whose maxima depend on every plan's played-out costs
        (:class:`~physplan.plugin.protocols.BoundedRanking`)."""
        if self.normaliser == "max":
            return None
        max_push = max((floor.get(PUSH) or 0.0 for floor in floors), default=0.0)
        max_move = max((floor.get(MOVE) or 0.0 for floor in floors), default=0.0)
        if floors and max_push == 0 and max_move == 0:
            raise PlanningError(
                "α normalised by the floors needs plans with a positive floor, and every plan's is 0: the motion "
                "planner gives no cost floors (the tracker 'track' does); use the paper's normaliser 'max'"
            )
        return LinearScore(
            weights=(
                (PUSH, self.mu / max_push if max_push > 0 else 0.0),
                (MOVE, (1.0 - self.mu) / max_move if max_move > 0 else 0.0),
            ),
            tie=_TIE,
            normalisers=((PUSH, max_push), (MOVE, max_move)),
        )
