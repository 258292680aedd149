"""The paper's result (Table I): on two-rooms, physics prefers plan A over plan B.

Plans are listed by (length, actions), so plan 1 is the paper's plan B (three
actions, one push of the heavy box_c) and plan 2 is plan A (five actions, two
pushes of the light boxes). Each run is a pure function of the seed.
"""

from __future__ import annotations

import physplan
import pytest

PLAN_A = (
    "(move robot m_a p1)",
    "(push robot box_a m_a m_b1 p2 p1)",
    "(move robot m_b1 p2)",
    "(push robot box_b m_b1 corridor1 p4 p2)",
    "(move robot goal p4)",
)


@pytest.fixture(scope="module")
def two_rooms() -> physplan.Scenario:
    return physplan.load_scenario("two-rooms")


@pytest.mark.slow
@pytest.mark.parametrize("physics", ["pymunk", "pybullet"])
@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5])
def test_plan_a_wins_for_seeds_1_to_5(two_rooms: physplan.Scenario, physics: str, seed: int) -> None:
    report = physplan.run(two_rooms, physics=physics, seed=seed, mu=0.5)
    best = report.best
    assert best is not None
    assert tuple(str(a) for a in best.plan.actions) == PLAN_A
    assert all(ev.feasible for ev in report.evaluations)
    alpha_a, alpha_b = report.ranking.score(2), report.ranking.score(1)
    assert alpha_a is not None
    assert alpha_b is not None
    assert alpha_a < alpha_b
    assert 0.0 < alpha_a < alpha_b <= 1.0
