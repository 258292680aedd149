"""two-rooms (the paper's Fig. 1) loads into exactly the names of the paper's domain."""

from __future__ import annotations

import itertools
from pathlib import Path

import physplan
import pytest
from physplan.models import RegionKind
from physplan.plugin.protocols import KnowledgeSource

PAPER_INIT = """
(has-access robot p1) (has-access robot p3) (in box_a m_b1) (in box_b corridor1) (in box_c corridor2)
(manip-region box_a m_a) (manip-region box_b m_b1) (manip-region box_c m_c)
(opens m_b1 p2) (opens corridor1 p4) (opens corridor2 p5)
(starts-at p1 start) (starts-at p2 m_a) (starts-at p3 start) (starts-at p4 m_b1) (starts-at p5 m_c)
(leads-to p1 m_a) (leads-to p2 m_b1) (leads-to p3 m_c) (leads-to p4 goal) (leads-to p5 goal)
"""


def _facts(text: str) -> list[str]:
    return ["(" + part.strip() + ")" for part in text.replace("\n", " ").strip()[1:-1].split(") (")]


@pytest.fixture(scope="module")
def scenario() -> physplan.Scenario:
    return physplan.load_scenario("two-rooms")


def test_initial_facts_are_the_papers(scenario: physplan.Scenario) -> None:
    assert [str(a) for a in scenario.problem.init] == _facts(PAPER_INIT)


def test_goal_alternatives(scenario: physplan.Scenario) -> None:
    assert [[str(a) for a in alt] for alt in scenario.problem.goal] == [["(at robot goal p4)"], ["(at robot goal p5)"]]


def test_objects_and_types(scenario: physplan.Scenario) -> None:
    objects = [(o.name, o.type) for o in scenario.problem.objects]
    assert objects == [("robot", "robot"), ("box_a", "box"), ("box_b", "box"), ("box_c", "box")] + [
        (r, "region") for r in ("start", "goal", "m_a", "m_b1", "m_c", "corridor1", "corridor2")
    ] + [(f"p{i}", "path") for i in range(1, 6)]
    assert scenario.problem.domain == scenario.domain.name
    assert {t.name for t in scenario.domain.types} == {"robot", "box", "region", "path"}


def test_predicates_have_the_papers_signatures(scenario: physplan.Scenario) -> None:
    signatures = {p.name: p.types for p in scenario.domain.predicates}
    assert signatures == {
        "has-access": ("robot", "path"),
        "at": ("robot", "region", "path"),
        "in": ("box", "region"),
        "manip-region": ("box", "region"),
        "opens": ("region", "path"),
        "starts-at": ("path", "region"),
        "leads-to": ("path", "region"),
    }


def test_move_schema(scenario: physplan.Scenario) -> None:
    move = scenario.domain.action("move")
    assert [(p.name, p.type) for p in move.parameters] == [("?r", "robot"), ("?g", "region"), ("?p", "path")]
    assert [str(a) for a in move.preconditions] == ["(has-access ?r ?p)", "(leads-to ?p ?g)"]
    assert [str(a) for a in move.add] == ["(at ?r ?g ?p)"]
    assert move.delete == ()
    assert move.kind == "move"
    assert {b.role: b.parameter for b in move.roles} == {"robot": "?r", "target": "?g", "path": "?p"}


def test_push_schema(scenario: physplan.Scenario) -> None:
    push = scenario.domain.action("push")
    assert [(p.name, p.type) for p in push.parameters] == [
        ("?r", "robot"),
        ("?o", "box"),
        ("?m", "region"),
        ("?c", "region"),
        ("?pa", "path"),
        ("?pt", "path"),
    ]
    assert [str(a) for a in push.preconditions] == [
        "(in ?o ?c)",
        "(at ?r ?m ?pt)",
        "(manip-region ?o ?m)",
        "(opens ?c ?pa)",
        "(starts-at ?pa ?m)",
    ]
    assert [str(a) for a in push.add] == ["(has-access ?r ?pa)"]
    assert [str(a) for a in push.delete] == ["(in ?o ?c)"]
    assert push.kind == "push"
    assert {b.role: b.parameter for b in push.roles} == {
        "robot": "?r",
        "object": "?o",
        "from": "?m",
        "critical": "?c",
        "opens": "?pa",
        "path": "?pt",
    }


def test_world_geometry(scenario: physplan.Scenario) -> None:
    world = scenario.world
    assert world is not None
    assert world.robot.shape.kind == "disc"
    assert world.robot.shape.radius == pytest.approx(0.2)
    assert [b.name for b in world.movable] == ["box_a", "box_b", "box_c"]
    assert len(world.fixed) == 3  # the wall, in three segments around the two gaps
    for region in world.regions:
        assert min(region.shape.size_x, region.shape.size_y) >= 0.5, region.name  # KPIECE cells are 0.25 m
    assert world.region("m_b1").has(RegionKind.CRITICAL)
    assert world.region("m_b1").owner == "box_b"
    assert world.region("corridor1").has(RegionKind.CORRIDOR)
    assert world.region("corridor1").has(RegionKind.CRITICAL)
    assert world.path("p4").via == ("corridor1",)
    assert world.path("p5").via == ("corridor2",)
    # The manipulatable regions sit on the side from which pushing clears the critical region.
    assert world.region("m_b1").pose.x < world.movable[1].pose.x  # west of box_b: push east
    assert world.region("m_a").pose.y > world.movable[0].pose.y  # north of box_a: push south
    assert world.region("m_c").pose.x < world.movable[2].pose.x  # west of box_c: push east


def test_every_box_is_pushable(scenario: physplan.Scenario) -> None:
    """Masses and friction are tuned elsewhere (end-to-end runs); here only what must hold for any tuning."""
    world = scenario.world
    assert world is not None
    for box in world.movable:
        assert box.sliding_force == pytest.approx(box.friction * box.mass * 9.81)
        assert box.sliding_force < world.robot.max_force, box.name


def test_plan_b_route_is_longer(scenario: physplan.Scenario) -> None:
    world = scenario.world
    assert world is not None

    def centre(name: str) -> tuple[float, float]:
        region = world.region(name)
        return region.pose.x, region.pose.y

    def length(*names: str) -> float:
        points = [centre(n) for n in names]
        return sum(((x1 - x0) ** 2 + (y1 - y0) ** 2) ** 0.5 for (x0, y0), (x1, y1) in itertools.pairwise(points))

    route_a = length("start", "m_a", "m_b1", "corridor1", "goal")
    route_b = length("start", "m_c", "corridor2", "goal")
    assert route_b > route_a + 2.0


def test_scenario_metadata(scenario: physplan.Scenario) -> None:
    assert scenario.id == "two-rooms"
    assert scenario.knowledge == "owl"
    assert "Fig. 1" in scenario.description


def test_registered_with_its_suffixes() -> None:
    component = physplan.component("knowledge", "owl")
    assert component.suffixes == frozenset({".ttl", ".owl", ".rdf", ".xml", ".nt"})
    source = component.create()
    assert isinstance(source, KnowledgeSource)
    assert source.can_load(Path("x.TTL"))
    assert source.can_load(Path("x.owl"))
    assert not source.can_load(Path("x.pddl"))
