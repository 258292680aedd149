"""The overlap test and the paper's lightweight reasoning, on small hand-made worlds."""

from __future__ import annotations

import math

import physplan
import pytest
from physplan.models import Box, Disc, Pose2D
from physplan_owl.geometry import outline, penetration
from physplan_owl.reasoning import goal_alternatives, initial_facts, objects_in_region


def _box(x: float, y: float, sx: float = 1.0, sy: float = 1.0, yaw: float = 0.0) -> tuple[tuple[float, float], ...]:
    return outline(Box(size_x=sx, size_y=sy), Pose2D(x=x, y=y, yaw=yaw))


def test_penetration_signs() -> None:
    assert penetration(_box(0, 0), _box(0.5, 0)) == pytest.approx(0.5)
    assert penetration(_box(0, 0), _box(1.0, 0)) == pytest.approx(0.0)
    assert penetration(_box(0, 0), _box(1.3, 0)) == pytest.approx(-0.3)


def test_rotated_box_and_disc() -> None:
    # A unit square turned 45° reaches 0.707 m from its centre along x.
    assert penetration(_box(0, 0, yaw=math.pi / 4), _box(1.2, 0)) == pytest.approx(math.sqrt(0.5) + 0.5 - 1.2)
    disc = outline(Disc(radius=0.2), Pose2D(x=0.0, y=0.0))
    assert penetration(disc, _box(0.75, 0, sx=1.0)) < 0  # 0.05 m clear
    assert penetration(disc, _box(0.65, 0, sx=1.0)) > 0


def test_facts_follow_the_declared_predicates() -> None:
    world = physplan.load_scenario("two-rooms").world
    assert world is not None
    only = initial_facts(world, {"has-access", "in"})
    assert [str(a) for a in only] == [
        "(has-access robot p1)",
        "(has-access robot p3)",
        "(in box_a m_b1)",
        "(in box_b corridor1)",
        "(in box_c corridor2)",
    ]
    assert objects_in_region(world, "m_b1") == ["box_a"]
    assert objects_in_region(world, "m_a") == []


def test_moving_a_box_out_changes_in_facts() -> None:
    world = physplan.load_scenario("two-rooms").world
    assert world is not None
    box_b = world.movable[1]
    moved = world.model_copy(
        update={
            "movable": (world.movable[0], box_b.model_copy(update={"pose": Pose2D(x=6.3, y=6.0)}), world.movable[2])
        }
    )
    assert objects_in_region(moved, "corridor1") == []
    assert [str(a[0]) for a in goal_alternatives(moved)] == ["(at robot goal p4)", "(at robot goal p5)"]
