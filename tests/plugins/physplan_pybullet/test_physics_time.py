"""The arm's own stepping of Bullet counts as physics time, and the engine is left as it was."""

from __future__ import annotations

import pytest
from physplan.physics.clock import measure
from physplan_pybullet.engine import pybullet, stepping_timed


def test_stepping_is_timed_within_the_block_and_restored_after_it() -> None:
    original = pybullet.stepSimulation
    client = pybullet.connect(pybullet.DIRECT)
    try:
        with measure() as outside:
            for _ in range(50):
                pybullet.stepSimulation(physicsClientId=client)
        with measure() as inside, stepping_timed():
            assert pybullet.stepSimulation is not original
            for _ in range(50):
                pybullet.stepSimulation(physicsClientId=client)
        assert outside.seconds == 0.0
        assert inside.seconds > 0.0
        assert pybullet.stepSimulation is original
        with pytest.raises(RuntimeError), stepping_timed():
            raise RuntimeError("a planner's bug")
        assert pybullet.stepSimulation is original
    finally:
        pybullet.disconnect(client)
