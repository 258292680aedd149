"""physplan plugin 'manipulation' (bundled): the kinds of action ``pick`` and ``place``.

A robot with a gripper (``Robot.gripper``) picks an object it touches up — it
lifts it off the floor and holds it in its grip, carried from action to action
(:class:`physplan.Grip`) — and places it in a placement region: it carries it
there, sets it down and lets go, and the object must come to rest inside. Both
pose control problems, so the control motion planners play them out; the
physics decides what the grip holds: an object too heavy for it slips out.
"""

from __future__ import annotations

from physplan import Registry, hookimpl
from physplan.plugin.protocols import ActionKind

__all__ = ["physplan_register_action_kinds"]


def _pick() -> ActionKind:
    from physplan_manipulation.kinds import PickKind

    return PickKind()


def _place() -> ActionKind:
    from physplan_manipulation.kinds import PlaceKind

    return PlaceKind()


@hookimpl
def physplan_register_action_kinds(registry: Registry[ActionKind]) -> None:
    """Register ``pick`` and ``place``."""
    registry.add("pick", _pick, description="the robot drives to an object, takes it into its grip and lifts it")
    registry.add(
        "place", _place, description="the robot carries a held object into a placement region and sets it down"
    )
