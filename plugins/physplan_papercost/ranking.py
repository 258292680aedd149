"""The task-feasibility parameter α and the ranking of plans (paper eq. 4).

For the feasible plans j (every action solved)::

    α_j = μ · C_p^j / N_p  +  (1 − μ) · C_m^j / N_m

where, with the paper's normaliser (``max``), N_p = max_k C_p^k and N_m =
max_k C_m^k over the feasible plans, and a zero maximum contributes 0 (no plan
pushes, or no plan moves). With the normaliser ``floor``, N_p and N_m are the
maxima over *all* plans of their floors (what each plan costs at least, known
before any physics): then no plan's played-out cost changes another plan's α,
and a search can bound α exactly (docs/performance.md). The lowest α wins;
ties go to the plan with fewer actions, then to the one whose actions read
first. Infeasible plans have no α and come last, in plan-id order.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

from physplan.errors import PlanningError
from physplan.models import ActionStatus, PlanEvaluation, Ranking

Normaliser = Literal["max", "floor"]
NORMALISERS: tuple[Normaliser, ...] = ("max", "floor")
"""How α's components are normalised: by the maxima over the feasible plans' costs (the paper's) or over
every plan's floor."""

MOVE = "move"
"""The move cost component (c_m, N·m·s)."""
PUSH = "push"
"""The push cost component (c_p, J/s)."""

__all__ = ["MOVE", "NORMALISERS", "PUSH", "floor_normalisers", "rank", "task_feasibility"]

# α values closer than this are ties: sums of the same costs in another order
# may differ in the last bits, and that must not decide a ranking.
_TIE = 1e-12


def _check_mu(mu: float) -> None:
    if not 0.0 <= mu <= 1.0:
        raise PlanningError(f"mu must be between 0 and 1 (the weight of the push cost in α), got {mu}")


def _push(ev: PlanEvaluation) -> float | None:
    return ev.total(PUSH)


def _move(ev: PlanEvaluation) -> float | None:
    return ev.total(MOVE)


def floor_normalisers(evaluations: Sequence[PlanEvaluation]) -> tuple[float, float]:
    """(N_p, N_m): the largest push and move floors over every plan (0 where no plan has one).

    :raises PlanningError: for a plan without a floor (a run computes every plan's).
    """
    pushes, moves = [0.0], [0.0]
    for ev in evaluations:
        if ev.floor is None:
            raise PlanningError(
                f"plan {ev.plan_id} has no floor: α normalised by the floors needs every plan's "
                "(physplan.run computes them)"
            )
        pushes.append(ev.floor.get(PUSH) or 0.0)
        moves.append(ev.floor.get(MOVE) or 0.0)
    if evaluations and max(pushes) == 0 and max(moves) == 0:
        raise PlanningError(
            "α normalised by the floors needs plans with a positive floor, and every plan's is 0: the motion "
            "planner gives no cost floors (the tracker 'track' does); use the paper's normaliser 'max'"
        )
    return max(pushes), max(moves)


def task_feasibility(
    evaluations: Sequence[PlanEvaluation], mu: float, normaliser: Normaliser = "max"
) -> dict[int, float | None]:
    """α of every plan (``None`` for an infeasible one), keyed by plan id.

    :param mu: weight of the push cost, in [0, 1].
    :param normaliser: ``max`` (the paper's: the feasible plans' largest costs) or ``floor``.
    :raises PlanningError: if ``mu`` is outside [0, 1], or for ``floor`` a plan has no floor.
    """
    _check_mu(mu)
    feasible = [ev for ev in evaluations if ev.feasible]
    if normaliser == "floor":
        max_push, max_move = floor_normalisers(evaluations)
    else:
        max_push = max((_push(ev) or 0.0 for ev in feasible), default=0.0)
        max_move = max((_move(ev) or 0.0 for ev in feasible), default=0.0)
    alphas: dict[int, float | None] = {}
    for ev in evaluations:
        if not ev.feasible:
            alphas[ev.plan_id] = None
            continue
        push = (_push(ev) or 0.0) / max_push if max_push > 0 else 0.0
        move = (_move(ev) or 0.0) / max_move if max_move > 0 else 0.0
        alphas[ev.plan_id] = mu * push + (1.0 - mu) * move
    return alphas


def _num(value: float | None) -> str:
    return "inf" if value is None else f"{value:.5g}"


def _failure(ev: PlanEvaluation) -> str:
    """Why an infeasible plan failed: its first unsolved action."""
    total = len(ev.outcomes)
    for position, outcome in enumerate(ev.outcomes, start=1):
        if outcome.status is ActionStatus.SOLVED:
            continue
        why = f"infeasible: action {position} of {total} {outcome.action} ended {outcome.status.value}"
        if outcome.message:
            why += f" ({outcome.message})"
        skipped = total - position
        if skipped:
            plural = skipped > 1
            why += f"; the {skipped} action{'s' if plural else ''} after it {'were' if plural else 'was'} skipped"
        return why
    return "infeasible: an action has an infinite cost"


def _lost(ev: PlanEvaluation, alpha: float, best: PlanEvaluation, best_alpha: float) -> str:
    """Why a feasible plan lost against the chosen one."""
    if abs(alpha - best_alpha) > _TIE:
        return (
            f"α {alpha:.5f} > {best_alpha:.5f} of plan {best.plan_id}: "
            f"push cost {_num(_push(ev))} vs {_num(_push(best))} J/s, "
            f"move cost {_num(_move(ev))} vs {_num(_move(best))} N·m·s"
        )
    mine, theirs = len(ev.plan.actions), len(best.plan.actions)
    if mine != theirs:
        return f"α {alpha:.5f} ties with plan {best.plan_id}, which has fewer actions ({theirs} < {mine})"
    return f"α {alpha:.5f} and {mine} actions tie with plan {best.plan_id}, whose actions come first"


def rank(evaluations: Sequence[PlanEvaluation], mu: float, normaliser: Normaliser = "max") -> Ranking:
    """Order the plans by α (best first) and explain why each other plan lost or failed.

    :param evaluations: priced plans (their ``alpha`` field is ignored and recomputed).
    :param mu: weight of the push cost, in [0, 1].
    :param normaliser: ``max`` (the paper's) or ``floor``.
    :raises PlanningError: if ``mu`` is outside [0, 1] or plan ids repeat.
    """
    ids = [ev.plan_id for ev in evaluations]
    if len(set(ids)) != len(ids):
        raise PlanningError(f"plan ids must be unique, got {ids}")
    alphas = task_feasibility(evaluations, mu, normaliser)

    def key(ev: PlanEvaluation) -> tuple[float, int, tuple[str, ...]]:
        alpha = alphas[ev.plan_id]
        assert alpha is not None
        # Round α onto the tie grid so that float noise cannot beat the tie-breaks.
        return (round(alpha / _TIE) * _TIE, len(ev.plan.actions), tuple(str(a) for a in ev.plan.actions))

    feasible = sorted((ev for ev in evaluations if ev.feasible), key=key)
    infeasible = sorted((ev for ev in evaluations if not ev.feasible), key=lambda ev: ev.plan_id)
    best = feasible[0] if feasible else None
    reasons: list[tuple[int, str]] = []
    for ev in feasible[1:]:
        assert best is not None
        alpha, best_alpha = alphas[ev.plan_id], alphas[best.plan_id]
        assert alpha is not None
        assert best_alpha is not None
        reasons.append((ev.plan_id, _lost(ev, alpha, best, best_alpha)))
    for ev in infeasible:
        reasons.append((ev.plan_id, _failure(ev)))
    return Ranking(
        scores=tuple((ev.plan_id, alphas[ev.plan_id]) for ev in sorted(evaluations, key=lambda e: e.plan_id)),
        order=tuple(ev.plan_id for ev in (*feasible, *infeasible)),
        best=best.plan_id if best is not None else None,
        reasons=tuple(sorted(reasons)),
    )
