"""Default component names, overridable per user through the environment.

The core imports no plugin: these are just names the user may change, e.g.
``PHYSPLAN_DEFAULT_PROPAGATOR=pybullet``.
"""

from __future__ import annotations

import os

from physplan.plugin.registry import ComponentKind

__all__ = ["DEFAULTS", "DEFAULTS_IN_SPACE", "default_component", "default_in_space"]

DEFAULTS: dict[ComponentKind, str] = {
    "planner": "graphplan",
    "propagator": "pymunk",
    "motion": "track",
    "cost": "paper",
    "executor": "local",
}


DEFAULTS_IN_SPACE: dict[ComponentKind, str] = {
    "propagator": "pybullet",
    "motion": "rrtconnect",
}
"""What a scene in space is played with when the defaults above cannot (they simulate the plane), before any
other installed component that can; ``PHYSPLAN_DEFAULT_PROPAGATOR_IN_SPACE`` ... override them."""


def default_in_space(kind: ComponentKind) -> str:
    """The name preferred for ``kind`` in a scene in space when the default cannot play it ('' for none)."""
    override = os.environ.get(f"PHYSPLAN_DEFAULT_{kind.upper()}_IN_SPACE")
    return override or DEFAULTS_IN_SPACE.get(kind, "")


def default_component(kind: ComponentKind) -> str:
    """The name used for ``kind`` when the user names none."""
    override = os.environ.get(f"PHYSPLAN_DEFAULT_{kind.upper()}")
    return override or DEFAULTS.get(kind, "")
