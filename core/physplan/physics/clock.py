"""The physics clock: how much of an action's play-out was spent simulating.

The core measures it for every propagator and every motion planner, with no
work on their side: :func:`timed_propagator` wraps the methods of the
propagator protocols (``reset``, ``get_state``, ``set_state``, ``step``,
``freeze``, ``attach``, ``detach``, ``grasp``, ``release``) of the propagator
instance the core builds for an action, and :func:`measure` around the
action's play-out collects the wall time spent inside them. A component that
simulates outside those methods (a planner that drives the engine's own
stepping, as the arm's pick and place do) wraps that work in
:func:`simulating`, which adds to the same clock.

Nested measurements count once: time inside a wrapped call that itself calls
wrapped code (a propagator's ``step`` calling its engine's stepping) is the
outermost call's. The clock is per thread; a worker process has its own.

The figures are wall times, not part of any reproducible output: the report
keeps their sum under ``timings["physics"]``, and an action's outcome its own
share (:attr:`~physplan.ActionOutcome.physics_time`).
"""

from __future__ import annotations

import contextlib
import functools
import threading
import time
from collections.abc import Callable, Iterator
from typing import Any, TypeVar

__all__ = ["PROPAGATOR_METHODS", "Measurement", "measure", "simulating", "timed", "timed_propagator"]

F = TypeVar("F", bound=Callable[..., Any])

PROPAGATOR_METHODS = ("reset", "get_state", "set_state", "step", "freeze", "attach", "detach", "grasp", "release")
"""The propagator protocols' methods whose calls count as physics time (Propagator, Attaching, Grasping)."""


class _State(threading.local):
    def __init__(self) -> None:
        self.depth = 0
        self.seconds = 0.0


_state = _State()


class Measurement:
    """The physics time of one :func:`measure` scope [s] (``seconds``, final once the scope is left)."""

    def __init__(self) -> None:
        self.seconds = 0.0


@contextlib.contextmanager
def simulating() -> Iterator[None]:
    """Count the wall time inside this block as physics (once, however deeply nested)."""
    state = _state
    state.depth += 1
    began = time.perf_counter() if state.depth == 1 else 0.0
    try:
        yield
    finally:
        state.depth -= 1
        if state.depth == 0:
            state.seconds += time.perf_counter() - began


def timed(function: F) -> F:
    """``function``, its calls counted as physics time (see :func:`simulating`)."""

    @functools.wraps(function)
    def call(*args: Any, **kwargs: Any) -> Any:
        state = _state
        if state.depth:
            return function(*args, **kwargs)
        state.depth = 1
        began = time.perf_counter()
        try:
            return function(*args, **kwargs)
        finally:
            state.depth = 0
            state.seconds += time.perf_counter() - began

    return call  # type: ignore[return-value]


def timed_propagator(propagator: Any) -> Any:
    """``propagator`` itself, its protocol methods (:data:`PROPAGATOR_METHODS`) counted as physics time.

    The methods are wrapped on the instance (its class, and so ``isinstance``,
    stay as they are); an instance that takes no attributes (``__slots__``)
    is left alone, its time then counted as the motion planner's.
    """
    for name in PROPAGATOR_METHODS:
        method = getattr(propagator, name, None)
        if method is None or not callable(method):
            continue
        with contextlib.suppress(AttributeError, TypeError):
            setattr(propagator, name, timed(method))
    return propagator


@contextlib.contextmanager
def measure() -> Iterator[Measurement]:
    """The physics time spent in this block, by this thread (an enclosing measurement keeps counting it too)."""
    state = _state
    before = state.seconds
    result = Measurement()
    try:
        yield result
    finally:
        result.seconds = state.seconds - before
