"""Shared fixtures: the bundled scenarios and each real propagator."""

from __future__ import annotations

import physplan
import pytest
from physplan.models import Scenario

PROPAGATORS = ("pymunk", "pybullet")


@pytest.fixture(scope="session")
def two_rooms() -> Scenario:
    """The paper's Fig. 1 world."""
    return physplan.load_scenario("two-rooms")


@pytest.fixture(scope="session")
def too_heavy() -> Scenario:
    """two-rooms with box_c beyond the robot's force."""
    return physplan.load_scenario("too-heavy")


@pytest.fixture(params=PROPAGATORS)
def physics(request: pytest.FixtureRequest) -> str:
    """Name of each bundled propagator."""
    name: str = request.param
    if name not in physplan.components("propagator"):
        pytest.skip(f"propagator {name!r} is not installed")
    return name
