"""The paper's result (Table I), and that it is the physics that decides it.

Plans are listed by (length, actions), so plan 1 is the paper's plan B (three
actions, one push of the heavy box_c) and plan 2 is plan A (five actions, two
pushes of the light boxes). Each run is a pure function of the seed (fixed
seeds, the default propagation budget), so these counts are the same on every
run: they are the figures ``benchmarks/two_rooms_seeds.py`` prints.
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
ENGINES = ["pymunk", "pybullet"]
LIGHT_C = {"box_c.mass": 1.0, "box_c.friction": 0.3}


def _choices(scenario: physplan.Scenario, physics: str, seeds: range) -> tuple[list[str], int]:
    """The chosen plan ('A' or 'B') per seed, and in how many runs plan A has both totals lower."""
    chosen, table_one = [], 0
    for seed in seeds:
        report = physplan.run(scenario, physics=physics, seed=seed, mu=0.5)
        plans = {len(ev.plan.actions): ev for ev in report.evaluations}
        a, b = plans[5], plans[3]
        assert tuple(str(x) for x in a.plan.actions) == PLAN_A
        best = report.best
        assert best is not None
        chosen.append("A" if best.plan_id == a.plan_id else "B")
        totals = [ev.total(part) for ev in (a, b) for part in ("push", "move")]
        if None not in totals:
            a_push, a_move, b_push, b_move = totals
            table_one += a_push < b_push and a_move < b_move
    return chosen, table_one


@pytest.mark.slow
@pytest.mark.parametrize("physics", ENGINES)
def test_two_rooms_plan_a_wins_with_table_one_shape(physics: str) -> None:
    """Seeds 1-10: plan A chosen in at least 9, with both its totals lower than plan B's (Table I) in at least 9."""
    chosen, table_one = _choices(physplan.load_scenario("two-rooms"), physics, range(1, 11))
    assert chosen.count("A") >= 9, chosen
    assert table_one >= 9


@pytest.mark.slow
@pytest.mark.parametrize("physics", ENGINES)
def test_balanced_rooms_choice_follows_box_c(physics: str) -> None:
    """Two routes of about equal length: a light box_c makes the shorter plan B win, the heavy one plan A.

    The two worlds differ only in box_c's mass and friction (what-if overrides of the same file).
    """
    heavy, _ = _choices(physplan.load_scenario("balanced-rooms"), physics, range(1, 6))
    light, _ = _choices(physplan.load_scenario("balanced-rooms", overrides=LIGHT_C), physics, range(1, 6))
    assert heavy.count("A") >= 4, heavy
    assert light.count("B") >= 4, light
