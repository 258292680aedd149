"""The Propagator protocol's input checks, shared by every engine.

A propagator calls :func:`checked_state` in ``set_state`` and
:func:`checked_step` at the top of ``step``; both raise
:class:`~physplan.PhysicsError` with a message naming the offending body or
value, so bad input never reaches the engine.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from physplan.errors import PhysicsError
from physplan.models import World

__all__ = ["checked_state", "checked_step"]


def checked_state(world: World, state: Sequence[float] | npt.NDArray[np.float64]) -> list[float]:
    """``state`` as a list of floats, checked against ``world``'s state layout.

    :raises PhysicsError: for entries that are not numbers, a vector that is not
        one-dimensional, a wrong length, or a non-finite entry (naming its body).
    """
    values: list[float]
    if isinstance(state, np.ndarray) and state.ndim == 1:
        values = state.tolist()
    elif isinstance(state, list | tuple):
        try:
            values = [float(v) for v in state]
        except (TypeError, ValueError):
            raise PhysicsError(f"state vector entries must be numbers, got {list(state)!r}"[:200]) from None
    else:
        try:
            array = np.asarray(state, dtype=np.float64)
        except (TypeError, ValueError):
            raise PhysicsError(f"state vector must be numbers, got {state!r}"[:200]) from None
        if array.ndim != 1:
            raise PhysicsError(f"state vector must be one-dimensional, got shape {array.shape}")
        values = array.tolist()
    if len(values) != world.state_size:
        raise PhysicsError(
            f"state vector must have {world.state_size} entries (4 + 6 per movable object), got {len(values)}"
        )
    # One sum finds any NaN or infinity (or an overflow, checked entry by entry).
    if not math.isfinite(sum(values)):
        for bad, value in enumerate(values):
            if not math.isfinite(value):
                who = (
                    f"robot {world.robot.name!r}"
                    if bad < 4
                    else f"movable object {world.movable[(bad - 4) // 6].name!r}"
                )
                raise PhysicsError(f"state vector entry {bad} ({who}) is not finite: {value!r}")
    return values


def checked_step(
    control: Sequence[float], duration: float, max_force: float, substep: float
) -> tuple[float, float, int, float]:
    """Check a step's input and prepare it: ``(fx, fy, sub-steps, sub-step length)``.

    The force is clipped to ``max_force`` [N] keeping its direction; ``duration``
    [s] is cut into the fewest equal sub-steps no longer than ``substep`` [s].

    :raises PhysicsError: for a control that is not two finite numbers or a
        duration that is not a positive finite number.
    """
    try:
        fx, fy = control
        fx = float(fx)
        fy = float(fy)
        duration = float(duration)
    except (TypeError, ValueError):
        raise PhysicsError(
            f"control must be two numbers (fx, fy) [N] and duration a number, got {control!r}, {duration!r}"
        ) from None
    if not (math.isfinite(fx) and math.isfinite(fy)):
        raise PhysicsError(f"control force must be finite, got ({fx!r}, {fy!r}) N")
    if not (duration > 0.0 and math.isfinite(duration)):
        raise PhysicsError(f"duration must be a positive finite number of seconds, got {duration!r}")
    norm = math.hypot(fx, fy)
    if norm > max_force:
        scale = max_force / norm
        fx *= scale
        fy *= scale
    n = max(1, math.ceil(duration / substep - 1e-9))
    return fx, fy, n, duration / n
