"""Whether a verdict and a report hold together: one check for a cost model's ranking and for a report read back.

A cost model's :class:`~physplan.Ranking` is checked where the model returns
it (:func:`physplan.costs.pricing.checked_ranking`), and a report file is
checked when it is read (:meth:`physplan.Report.from_dict`), with the same
rules (:func:`ranking_problems`): the order lists every plan once, the chosen
plan is the first of it, feasible, and, when the model ranks by a score
(lower is better), scores no higher than any other feasible plan; scores and
reasons name only plans that exist, and no infeasible plan has a score.

A report read back is checked further (:func:`report_problems`): plan ids are
unique, each plan's score is the ranking's score of it, its world is one the
physics engines integrate (:func:`physplan.models.limits.integration_problems`,
the same limits every run's world passed) and every state it records keeps
each body within one workspace's width of the workspace. A report that breaks
one of these was not written by a run, and drawing it would fail later, deep
inside matplotlib.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from physplan.models.costs import PlanEvaluation, Ranking
from physplan.models.scene import Scene
from physplan.models.world import World

__all__ = ["ranking_problems", "report_problems"]


def ranking_problems(ranking: Ranking, evaluations: Sequence[PlanEvaluation], *, scored: bool) -> list[str]:
    """What is wrong with ``ranking`` as the verdict over ``evaluations``, one phrase each (empty: nothing).

    Each phrase reads after the name of who ranked: ``"chose plan 2, which is infeasible"``.

    :param scored: the cost model ranks by a score (lower is better).
    """
    problems: list[str] = []
    ids = [ev.plan_id for ev in evaluations]
    feasible = {ev.plan_id for ev in evaluations if ev.feasible}
    if sorted(ranking.order) != sorted(ids):
        problems.append(f"ordered plans {list(ranking.order)}; the plans evaluated are {ids}")
    if ranking.best is None:
        if feasible:
            problems.append(f"chose no plan although plans {sorted(feasible)} are feasible")
    elif ranking.best not in ids:
        problems.append(f"chose plan {ranking.best}, which was not evaluated (plans {ids})")
    elif ranking.best not in feasible:
        problems.append(f"chose plan {ranking.best}, which is infeasible")
    elif ranking.order and ranking.order[0] != ranking.best:
        problems.append(f"chose plan {ranking.best} but ordered plan {ranking.order[0]} first")
    for plan_id, score in ranking.scores:
        if plan_id not in ids:
            problems.append(f"scored plan {plan_id}, which was not evaluated (plans {ids})")
        elif score is not None and plan_id not in feasible:
            problems.append(f"scored plan {plan_id}, which is infeasible")
    for plan_id, _ in ranking.reasons:
        if plan_id not in ids:
            problems.append(f"explained plan {plan_id}, which was not evaluated (plans {ids})")
    if scored and ranking.best in feasible:
        scores = {plan_id: score for plan_id, score in ranking.scores if plan_id in feasible and score is not None}
        chosen = scores.get(ranking.best)
        lower = [(score, plan_id) for plan_id, score in scores.items() if chosen is not None and score < chosen]
        if lower:
            score, plan_id = min(lower)
            problems.append(
                f"chose plan {ranking.best} (score {chosen:.6g}) although plan {plan_id} scores lower ({score:.6g})"
            )
    return problems


def report_problems(
    ranking: Ranking, evaluations: Sequence[PlanEvaluation], world: World | Scene | None, *, scored: bool
) -> list[str]:
    """What is wrong with a report's plans, verdict and world, each as ``element: what`` (empty: nothing).

    A planar world is checked against the engines' limits here; a scene in space was checked as it was read.
    """
    problems: list[str] = []
    seen: set[int] = set()
    for index, ev in enumerate(evaluations):
        if ev.plan_id in seen:
            problems.append(f"plans[{index}].id: plan id {ev.plan_id} appears twice")
        seen.add(ev.plan_id)
    if problems:
        return problems
    problems += [f"ranking: {problem}" for problem in ranking_problems(ranking, evaluations, scored=scored)]
    by_id = dict(ranking.scores)
    for index, ev in enumerate(evaluations):
        if ranking.scores and by_id.get(ev.plan_id) != ev.score:
            problems.append(f"plans[{index}].score: {ev.score} but scores[{ev.plan_id}] is {by_id.get(ev.plan_id)}")
    if isinstance(world, World):
        problems += [f"world: {problem}" for problem in _world_problems(world, evaluations)]
    return problems


def _world_problems(world: World, evaluations: Iterable[PlanEvaluation]) -> list[str]:
    # The physics limits live with the engines; they depend on the models only, so importing them here is safe.
    from physplan.models.limits import integration_problems

    problems = [str(problem) for problem in integration_problems(world)]
    if problems:
        return problems
    b = world.bounds
    margin = max(b.x_max - b.x_min, b.y_max - b.y_min)
    x_low, x_high, y_low, y_high = b.x_min - margin, b.x_max + margin, b.y_min - margin, b.y_max + margin
    positions = [(world.robot.name, 0)] + [(body.name, world.object_offset(i)) for i, body in enumerate(world.movable)]
    for ev in evaluations:
        for step, outcome in enumerate(ev.outcomes):
            for state in (outcome.end_state, *outcome.trajectory.states):
                if not state:
                    continue  # not kept: a report keeps end states of the chosen plan only, unless --details
                if len(state) != world.state_size:
                    return [
                        f"plan {ev.plan_id}, action {step + 1}: a state of {len(state)} values for {world.state_size}"
                    ]
                for name, offset in positions:
                    x, y = state[offset], state[offset + 1]
                    if not (x_low <= x <= x_high and y_low <= y <= y_high):
                        return [
                            f"plan {ev.plan_id}, action {step + 1}: {name} at ({x:.6g}, {y:.6g}) m, "
                            f"far outside the workspace"
                        ]
    return problems
