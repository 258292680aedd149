"""pybullet, imported without its banner.

``import pybullet`` prints "pybullet build time: ..." from C to the process's
standard error. That would make every one-line physplan error two lines, so
the import here sends file descriptor 2 to /dev/null for its duration.
"""

from __future__ import annotations

import os
import sys
from typing import Any

__all__ = ["pybullet"]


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
