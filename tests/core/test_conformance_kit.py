"""The propagator conformance kit catches broken propagators (and passes a sound one).

A sound engine (pymunk) is wrapped with one defect at a time; the matching
check must fail. The engine is a real one, so these tests need pymunk.
"""

from __future__ import annotations

import math
import os
import unittest
from collections.abc import Sequence
from typing import Any

import numpy as np
import pytest
from physplan.models import StepLog, World
from physplan.plugin.protocols import Propagator
from physplan.testing.propagators import CHECKS, PropagatorConformance, conformance_tests

pytest.importorskip("pymunk")


def pymunk_factory(**options: Any) -> Any:
    from physplan.plugin.manager import get_plugin_manager

    return get_plugin_manager().component("propagator", "pymunk").create(**options)


class Wrapper:
    """Delegates everything to a real propagator; subclasses break one rule."""

    def __init__(self) -> None:
        self.inner = pymunk_factory()

    def reset(self, world: World) -> None:
        self.inner.reset(world)

    def get_state(self) -> Any:
        return self.inner.get_state()

    def set_state(self, state: Any) -> None:
        self.inner.set_state(state)

    def step(self, control: Sequence[float], duration: float) -> StepLog:
        return self.inner.step(control, duration)

    def sliding_force(self, name: str) -> float:
        return self.inner.sliding_force(name)

    def freeze(self, names: Any) -> None:
        self.inner.freeze(names)

    @property
    def substep(self) -> float:
        return self.inner.substep


class NoClipping(Wrapper):
    def step(self, control: Sequence[float], duration: float) -> StepLog:
        # Drives the robot with 10x the control instead of clipping it.
        self.inner._max_force = math.inf
        return self.inner.step(control, duration)


class NoDrag(Wrapper):
    def reset(self, world: World) -> None:
        self.inner.reset(world)
        self.inner._drag = 0.0


class HistoryDependent(Wrapper):
    def __init__(self) -> None:
        super().__init__()
        self.calls = 0

    def step(self, control: Sequence[float], duration: float) -> StepLog:
        self.calls += 1
        fx, fy = control
        return self.inner.step((fx + 1e-9 * self.calls, fy), duration)


class LossyState(Wrapper):
    def get_state(self) -> Any:
        return self.inner.get_state().astype(np.float32).astype(np.float64)


class NonDeterministic(Wrapper):
    def step(self, control: Sequence[float], duration: float) -> StepLog:
        fx, fy = control
        return self.inner.step((fx + 1e-6 * (os.urandom(1)[0] + 1), fy), duration)


class AcceptsNaN(Wrapper):
    def set_state(self, state: Any) -> None:
        values = [v for v in np.ravel(np.asarray(state, dtype=object)) if isinstance(v, float)]
        if not all(math.isfinite(v) for v in values):
            return
        self.inner.set_state(state)


class FrictionTooWeak(Wrapper):
    def reset(self, world: World) -> None:
        self.inner.reset(world)
        for pivot in self.inner._pivots:
            if pivot is not None:
                pivot.max_force /= 4


class IgnoresGravity(Wrapper):
    """Floor friction at standard gravity whatever the world's g."""

    def reset(self, world: World) -> None:
        self.inner.reset(world.model_copy(update={"gravity": 9.81}))


class Anisotropic(Wrapper):
    """A diagonal push needs √2 times the force of an axis push (friction motors per axis)."""

    def step(self, control: Sequence[float], duration: float) -> StepLog:
        fx, fy = control
        norm = math.hypot(fx, fy)
        scale = max(abs(fx), abs(fy)) / norm if norm > 0 else 1.0
        return self.inner.step((fx * scale, fy * scale), duration)


class WallsArePorous(Wrapper):
    def reset(self, world: World) -> None:
        self.inner.reset(world.model_copy(update={"fixed": ()}))


class FreezeIgnored(Wrapper):
    def freeze(self, names: Any) -> None:
        list(names)


class Drifting(Wrapper):
    """Disagrees with the reference: 10 % heavier robot."""

    def reset(self, world: World) -> None:
        robot = world.robot.model_copy(update={"mass": world.robot.mass * 1.3})
        self.inner.reset(world.model_copy(update={"robot": robot}))


def test_the_reference_engine_passes_everything_but_agreement_with_itself() -> None:
    kit = PropagatorConformance(pymunk_factory, name="pymunk")
    assert kit.run_all() == ["agreement"]
    assert isinstance(pymunk_factory(), Propagator)


def test_a_sound_wrapper_passes_agreement() -> None:
    PropagatorConformance(Wrapper).run("agreement")


@pytest.mark.parametrize(
    ("broken", "check", "message"),
    [
        (NoClipping, "free_motion", "1000 N request"),
        (NoDrag, "free_motion", "robot vx"),
        (HistoryDependent, "history_independence", "not bit-identical"),
        (NonDeterministic, "determinism", "two fresh propagators"),
        (LossyState, "round_trip", "not bit-identical"),
        (AcceptsNaN, "bad_input", "NaN robot x was accepted"),
        (FrictionTooWeak, "push_threshold", r"0.75·μ·m·g moved .* \(expected < 1 mm\)"),
        (IgnoresGravity, "push_threshold", "g = 1.62"),
        (Anisotropic, "isotropy", "not isotropic"),
        (WallsArePorous, "wall", "beyond the wall"),
        (FreezeIgnored, "freeze", "frozen box was displaced"),
        (Drifting, "agreement", "vs reference 'pymunk'"),
    ],
)
def test_each_defect_is_caught(broken: type, check: str, message: str) -> None:
    with pytest.raises(AssertionError, match=message):
        PropagatorConformance(broken).run(check)


def test_agreement_is_skipped_without_the_reference(plugin_sandbox: Any) -> None:
    kit = PropagatorConformance(Wrapper)
    plugin_sandbox(entry_points=False)
    with pytest.raises(unittest.SkipTest, match="not installed"):
        kit.run("agreement")


def test_unknown_check_is_refused() -> None:
    with pytest.raises(ValueError, match="unknown conformance check"):
        PropagatorConformance(Wrapper).run("teleport")
    assert "agreement" in CHECKS


test_conformance_tests_helper = conformance_tests(Wrapper)
"""The one-line form a third party uses: every check, against a sound wrapper of pymunk."""
