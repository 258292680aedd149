"""The grasp conformance kit (physplan.testing.grasping) on the bundled engines in the plane: pymunk and pybullet.

(pybullet's checks in space run in tests/plugins/physplan_pybullet/test_spatial.py.)
"""

from __future__ import annotations

import unittest

import pytest
from physplan.plugin.manager import get_plugin_manager
from physplan.testing.grasping import CHECKS, GraspConformance, conformance_tests

pytest.importorskip("pymunk")


def _pymunk() -> object:
    return get_plugin_manager().component("propagator", "pymunk").create()


def _pybullet() -> object:
    pytest.importorskip("pybullet")
    return get_plugin_manager().component("propagator", "pybullet").create()


test_pymunk_grasps_in_the_plane = conformance_tests(_pymunk, spatial=False)


@pytest.mark.parametrize("check", [check for check in CHECKS if check.startswith("planar")])
def test_pybullet_grasps_in_the_plane(check: str) -> None:
    """pybullet's planar checks (its checks in space need the arm's cache: test_spatial.py runs them)."""
    GraspConformance(_pybullet).run(check)


def test_a_kind_of_world_not_simulated_is_skipped() -> None:
    kit = GraspConformance(_pymunk, spatial=False)
    for check in CHECKS:
        if check.startswith("spatial"):
            with pytest.raises(unittest.SkipTest):
                kit.run(check)


def test_a_propagator_without_grasp_fails_the_kit() -> None:
    class NoHands:
        def __init__(self) -> None:
            self.inner = _pymunk()

        def __getattr__(self, name: str) -> object:
            if name in ("grasp", "release"):
                raise AttributeError(name)
            return getattr(self.inner, name)

    with pytest.raises(AssertionError, match="grasp"):
        GraspConformance(NoHands, spatial=False).run("planar_carry")
