"""Every bundled scenario validates clean and exercises the framework as documented."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import physplan
import pytest
from physplan.errors import ComponentNotFound
from physplan.knowledge.load import bundled_scenarios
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
    forces = {b.name: b.sliding_force for b in world.movable}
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


def _route_lengths(name: str) -> tuple[float, float]:
    """Region centre to centre: plan A (start, m_a, m_b1, corridor1, goal), plan B (start, m_c, corridor2, goal) [m]."""
    world = physplan.load_scenario(name).world
    assert world is not None

    def length(*regions: str) -> float:
        points = [(world.region(r).pose.x, world.region(r).pose.y) for r in regions]
        return sum(math.dist(p, q) for p, q in itertools.pairwise(points))

    return length("start", "m_a", "m_b1", "corridor1", "goal"), length("start", "m_c", "corridor2", "goal")


def test_two_rooms_has_figure_one_proportions() -> None:
    """No detour: the corridors mirror each other and plan B's route is at most 1.5 times plan A's."""
    world = physplan.load_scenario("two-rooms").world
    assert world is not None
    corridor1, corridor2 = world.region("corridor1"), world.region("corridor2")
    assert corridor1.shape == corridor2.shape
    assert corridor1.pose.x == corridor2.pose.x
    height = world.bounds.y_max - world.bounds.y_min
    assert world.bounds.y_max - corridor1.pose.y == pytest.approx(corridor2.pose.y - world.bounds.y_min)
    assert height <= world.bounds.x_max - world.bounds.x_min
    plan_a, plan_b = _route_lengths("two-rooms")
    assert plan_a < plan_b <= 1.5 * plan_a
    forces = {b.name: world.sliding_force(b) for b in world.movable}
    assert forces["box_a"] == forces["box_b"] < forces["box_c"] / 5 < forces["box_c"] < world.robot.max_force


def test_balanced_rooms_is_two_rooms_with_equal_routes() -> None:
    """The same bodies, walls, regions and physics; only start and goal moved to mid-height."""
    two, balanced = physplan.load_scenario("two-rooms").world, physplan.load_scenario("balanced-rooms").world
    assert two is not None
    assert balanced is not None
    assert balanced.fixed == two.fixed
    assert balanced.movable == two.movable
    assert balanced.robot.model_copy(update={"pose": two.robot.pose}) == two.robot
    moved = {r.name for r in balanced.regions if r not in two.regions}
    assert moved == {"start", "goal"}
    plan_a, plan_b = _route_lengths("balanced-rooms")
    assert 0.75 * plan_a <= plan_b <= plan_a  # about equal, plan B (one push) the shorter
    assert physplan.load_scenario("balanced-rooms").problem.init == physplan.load_scenario("two-rooms").problem.init
