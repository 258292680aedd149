"""pybullet, imported without its banner.

``import pybullet`` prints "pybullet build time: ..." from C to the process's
standard error. That would make every one-line physplan error two lines, so
the import here sends file descriptor 2 to /dev/null for its duration.

:func:`stepping_timed` counts Bullet's own stepping as physics time, for
code that steps the engine directly.
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterator
from typing import Any

from physplan.physics.clock import timed

__all__ = ["pybullet", "stepping_timed"]


def _quiet_import() -> Any:
    if "pybullet" in sys.modules:
        return sys.modules["pybullet"]
    sys.stderr.flush()
    try:
        saved = os.dup(2)
    except OSError:  # no standard error at all
        import pybullet as bare

        return bare
    try:
        with open(os.devnull, "wb") as sink:
            os.dup2(sink.fileno(), 2)
            import pybullet as module
    finally:
        os.dup2(saved, 2)
        os.close(saved)
    return module


pybullet: Any = _quiet_import()


@contextlib.contextmanager
def stepping_timed() -> Iterator[None]:
    """Within the block, every ``pybullet.stepSimulation`` counts as physics time (:mod:`physplan.physics.clock`).

    For code that steps Bullet itself rather than through the propagator's
    methods (the arm's pick and place drive the motors and step the engine
    directly): the module's function is wrapped for the block and restored
    after it, whatever happens inside.
    """
    original = pybullet.stepSimulation
    pybullet.stepSimulation = timed(original)
    try:
        yield
    finally:
        pybullet.stepSimulation = original
