"""Physical values the engines cannot integrate: refused with the reason and the limit, never a hang.

The values that used to hang Chipmunk (drag 2000 N·s/m, a maximum force of
10¹⁶ N and more) or give NaN (drag 10³⁰⁸ on pybullet) are refused by
``validate``, ``run`` and ``sim`` alike, naming the file, the body and the
property; a hypothesis sweep of extreme values through ``--set`` checks that a
budget-bounded run always ends in a documented exit status without a traceback.
"""

from __future__ import annotations

from typing import Any

import physplan
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from physplan.models.limits import integration_problems

TWO_ROOMS = str(physplan.bundled_scenarios()["two-rooms"])


@pytest.mark.parametrize(
    ("override", "message"),
    [
        (
            "robot.drag=2000",
            "robot: drag 2000 N·s/m reverses the robot's velocity within one 0.01667 s physics sub-step",
        ),
        ("robot.drag=1e6", "at most 600 N·s/m for 10 kg"),
        ("robot.drag=1e308", "drag·Δt/m = 1.67e+305, must stay below 1"),
        ("robot.maxForce=1e16", "robot: maximum force 1e+16 N is more than 1e+06 N"),
        ("robot.maxForce=1e200", "robot: maximum force 1e+200 N is more than 1e+06 N"),
        ("robot.maxForce=1e308", "robot: maximum force 1e+308 N is more than 1e+06 N"),
        ("robot.mass=1e-6", "robot: mass 1e-06 kg is outside what the engines integrate (0.001 to 100000 kg)"),
        ("box_c.mass=1e308", "box_c: mass 1e+308 kg is outside what the engines integrate"),
        ("box_c.sizeX=1e-9", "box_c: size 1e-09 m is outside what the engines integrate"),
    ],
)
@pytest.mark.parametrize(
    "command",
    [
        ("validate", "two-rooms"),
        ("run", "two-rooms", "--budget", "500", "--quiet"),
        ("run", "two-rooms", "--budget", "500", "--quiet", "--physics", "pybullet"),
        ("sim", "two-rooms", "--force=10,0", "--seconds", "1"),
    ],
    ids=["validate", "run-pymunk", "run-pybullet", "sim"],
)
def test_values_the_engines_cannot_integrate_are_refused(
    physplan_cli: Any, command: tuple[str, ...], override: str, message: str
) -> None:
    result = physplan_cli(*command, "--set", override)
    assert result.exit_code == 2, (result.stdout, result.stderr)
    output = result.stdout + result.stderr
    assert "Traceback" not in output
    assert any(
        message in line and line.startswith((TWO_ROOMS, "physplan: error: " + TWO_ROOMS))
        for line in output.splitlines()
    ), output
    if command[0] != "validate":
        assert len(result.stderr.strip().splitlines()) == 1, result.stderr


def test_the_engines_check_their_own_sub_step(physplan_cli: Any) -> None:
    """Drag 30 N·s/m is fine at 1/60 s but reverses a 10 kg robot's velocity in a 0.5 s sub-step."""
    world = physplan.load_scenario("two-rooms", overrides={"robot.drag": 30}).world
    assert world is not None
    assert integration_problems(world) == []
    assert [p.prop for p in integration_problems(world, substep=0.5)] == ["pp:drag"]
    for engine in ("pymunk", "pybullet"):
        propagator = physplan.component("propagator", engine).create(substep=0.5)
        with pytest.raises(physplan.PhysicsError, match="robot: drag 30 N·s/m reverses the robot's velocity"):
            propagator.reset(world)
    result = physplan_cli(
        "run", "two-rooms", "-q", "--budget", "300", "--set", "robot.drag=30", "-o", "physics.substep=0.5"
    )
    assert result.exit_code == 2
    assert "at most 20 N·s/m for 10 kg" in result.stderr


_EXTREMES = st.sampled_from([1e-12, 1e-4, 0.5, 3.0, 60.0, 700.0, 1e4, 1e7, 1e16, 1e200, 1e308])
_PROPERTIES = st.sampled_from(
    ["robot.drag", "robot.maxForce", "robot.mass", "box_c.mass", "box_c.friction", "box_a.mass", "box_b.friction"]
)


@settings(max_examples=25, derandomize=True, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    changes=st.dictionaries(_PROPERTIES, _EXTREMES, min_size=1, max_size=3),
    engine=st.sampled_from(["pymunk", "pybullet"]),
)
def test_extreme_values_end_in_a_documented_status(physplan_cli: Any, changes: dict[str, float], engine: str) -> None:
    """Whatever the values, a budget-bounded run ends: 0 (a plan), 1 (none feasible) or 2 (refused), one line."""
    sets = [arg for key, value in changes.items() for arg in ("--set", f"{key}={value!r}")]
    result = physplan_cli("run", "two-rooms", "--physics", engine, "--budget", "200", "--max-plans", "1", "-q", *sets)
    assert result.exit_code in (0, 1, 2), (result.stdout, result.stderr)
    assert "Traceback" not in result.stdout + result.stderr
    if result.exit_code == 2:
        assert len(result.stderr.strip().splitlines()) == 1, result.stderr
        assert result.stderr.startswith("physplan: error: ")
