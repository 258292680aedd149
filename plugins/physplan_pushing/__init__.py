"""physplan plugin 'pushing' (bundled): the paper's kinds of action, ``move`` and ``push``.

Registered through the same hook as any third-party kind
(``physplan_register_action_kinds``): the core names neither. Both pose
control problems; their cost terms are the paper's: ``drive_effort``
(Σ|f|·Δt·ρ, a move's) and ``contact_power`` / ``control_power`` (Σ|F|·d/Δt with
the force on the object or the control force, a push's).
"""

from __future__ import annotations

from physplan import Registry, hookimpl
from physplan.plugin.protocols import ActionKind

__all__ = ["physplan_register_action_kinds"]


def _move() -> ActionKind:
    from physplan_pushing.kinds import MoveKind

    return MoveKind()


def _push() -> ActionKind:
    from physplan_pushing.kinds import PushKind

    return PushKind()


@hookimpl
def physplan_register_action_kinds(registry: Registry[ActionKind]) -> None:
    """Register ``move`` and ``push``."""
    registry.add("move", _move, description="the robot into a target region through a path (the paper's Move)")
    registry.add(
        "push",
        _push,
        description="an object slid out of the critical regions it blocks, from its manipulatable region "
        "(the paper's Push)",
    )
