"""Default component names, overridable per user through the environment.

The core imports no plugin: these are just names the user may change, e.g.
``PHYSPLAN_DEFAULT_PROPAGATOR=pybullet``.
"""

from __future__ import annotations

import os

from physplan.plugin.registry import ComponentKind

__all__ = ["DEFAULTS", "default_component"]

DEFAULTS: dict[ComponentKind, str] = {
    "planner": "graphplan",
    "propagator": "pymunk",
    "motion": "track",
    "cost": "paper",
    "executor": "local",
}


def default_component(kind: ComponentKind) -> str:
    """The name used for ``kind`` when the user names none."""
    override = os.environ.get(f"PHYSPLAN_DEFAULT_{kind.upper()}")
    return override or DEFAULTS.get(kind, "")
