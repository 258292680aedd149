"""Every bundled scenario validates clean and exercises the framework as documented."""

from __future__ import annotations

from pathlib import Path

import physplan
import pytest
from physplan.catalog import bundled_scenarios
from physplan.errors import ComponentNotFound
from physplan.models import RegionKind
from physplan_owl.geometry import outline, penetration
from physplan_owl.source import OwlKnowledgeSource

OWL_SCENARIOS = sorted(name for name, path in bundled_scenarios().items() if OwlKnowledgeSource().can_load(path))


def test_the_bundled_scenarios_are_there() -> None:
    assert {"two-rooms", "too-heavy", "three-routes"} <= set(OWL_SCENARIOS)


@pytest.mark.parametrize("name", OWL_SCENARIOS)
def test_validates_clean(name: str) -> None:
    assert OwlKnowledgeSource().validate(bundled_scenarios()[name]) == []


@pytest.mark.parametrize("name", OWL_SCENARIOS)
def test_cli_validate_exits_zero(name: str, physplan_cli) -> None:
    result = physplan_cli("validate", name)
    assert result.exit_code == 0, result.output
    assert result.stdout.strip().endswith(": ok")


@pytest.mark.parametrize("name", OWL_SCENARIOS)
def test_start_clearances(name: str) -> None:
    """A few cm between bodies and walls at the start; every box inside its critical region."""
    world = physplan.load_scenario(name).world
    assert world is not None
    bodies = [(world.robot.name, outline(world.robot.shape, world.robot.pose))]
    bodies += [(b.name, outline(b.shape, b.pose)) for b in world.movable]
    walls = [outline(w.shape, w.pose) for w in world.fixed]
    for i, (_, a) in enumerate(bodies):
        for _, b in bodies[i + 1 :]:
            assert penetration(a, b) < -0.02
        for wall in walls:
            assert penetration(a, wall) < -0.02
    problem = physplan.load_scenario(name).problem
    boxed = {fact.args[0] for fact in problem.init if fact.predicate == "in"}
    assert boxed == {b.name for b in world.movable}
    critical = {r.name for r in world.regions if r.has(RegionKind.CRITICAL)}
    assert all(fact.args[1] in critical for fact in problem.init if fact.predicate == "in")


def test_too_heavy_box_c_exceeds_the_robot() -> None:
    world = physplan.load_scenario("too-heavy").world
    assert world is not None
    forces = {b.name: b.required_push_force for b in world.movable}
    assert forces["box_c"] > world.robot.max_force
    assert forces["box_a"] < world.robot.max_force
    assert forces["box_b"] < world.robot.max_force
    # Same task level as two-rooms: only the physics differs.
    assert physplan.load_scenario("too-heavy").problem.init == physplan.load_scenario("two-rooms").problem.init


def test_three_routes_has_three_corridors_and_goal_alternatives() -> None:
    scenario = physplan.load_scenario("three-routes")
    assert scenario.world is not None
    corridors = [r for r in scenario.world.regions if r.has(RegionKind.CORRIDOR)]
    assert len(corridors) == 3
    assert [str(alt[0]) for alt in scenario.problem.goal] == [
        "(at robot goal p5)",
        "(at robot goal p7)",
        "(at robot goal p9)",
    ]


def _plans(name: str) -> list[str]:
    try:
        result = physplan.plan_all(physplan.load_scenario(name))
    except ComponentNotFound:
        pytest.skip("no task planner installed")
    return [" ".join(str(a) for a in plan.actions) for plan in result.plans]


def test_two_rooms_gives_plans_a_and_b() -> None:
    plans = _plans("two-rooms")
    assert plans == [
        "(move robot m_c p3) (push robot box_c m_c corridor2 p5 p3) (move robot goal p5)",
        "(move robot m_a p1) (push robot box_a m_a m_b1 p2 p1) (move robot m_b1 p2) "
        "(push robot box_b m_b1 corridor1 p4 p2) (move robot goal p4)",
    ]


def test_three_routes_gives_four_plans() -> None:
    assert len(_plans("three-routes")) >= 4


def test_load_reads_every_suffix_case(tmp_path: Path) -> None:
    target = tmp_path / "two-rooms.TTL"
    target.write_bytes(bundled_scenarios()["two-rooms"].read_bytes())
    assert physplan.load_scenario(target).problem == physplan.load_scenario("two-rooms").problem
