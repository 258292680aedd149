"""physplan plugin 'manipulation' (bundled): the kinds of action ``pick``, ``place`` and ``transfer``.

A robot with a gripper (``Robot.gripper``) picks an object it touches up — it
lifts it off the floor and holds it in its grip, carried from action to action
(:class:`physplan.Grip`) — and places it in a placement region: it carries it
there, sets it down and lets go, and the object must come to rest inside. Both
pose control problems, so the control motion planners play them out; the
physics decides what the grip holds: an object too heavy for it slips out.

In a scene in space an arm plays them (family ``manipulation``, see
:mod:`physplan_manipulation.spatial`), and ``transfer`` is a pick then a place
in one action (the TAMP benchmark's Hanoi ``move``).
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


def _transfer() -> ActionKind:
    from physplan_manipulation.kinds import TransferKind

    return TransferKind()


@hookimpl
def physplan_register_action_kinds(registry: Registry[ActionKind]) -> None:
    """Register ``pick``, ``place`` and ``transfer``."""
    registry.add("pick", _pick, description="the robot drives to an object, takes it into its grip and lifts it")
    registry.add(
        "place", _place, description="the robot carries a held object into a placement region and sets it down"
    )
    registry.add(
        "transfer", _transfer, description="an arm picks an object and sets it down on a surface, in one action"
    )
