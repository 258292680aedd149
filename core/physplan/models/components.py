"""The kinds of component a plugin registers, and the stage names users give them: written once, here.

``--physics pymunk`` names a *propagator*; ``-o physics.substep=0.01`` the same
component's option. :data:`STAGES` maps every name a user may give (a stage or a
kind) to its kind.
"""

from __future__ import annotations

from typing import Literal, get_args

__all__ = ["KINDS", "RUN_KINDS", "STAGES", "ComponentKind", "component_kind"]

ComponentKind = Literal[
    "knowledge", "planner", "propagator", "motion", "cost", "executor", "action", "scenario", "family"
]
KINDS: tuple[ComponentKind, ...] = get_args(ComponentKind)
"""Every component kind, in pipeline order; then ``action`` (kinds of action), ``scenario`` (scenario files)
and ``family`` (families of generated scenarios)."""

RUN_KINDS: tuple[ComponentKind, ...] = tuple(kind for kind in KINDS if kind not in ("action", "scenario", "family"))
"""The kinds a run selects one component of (and may give options to)."""

STAGES: dict[str, ComponentKind] = {
    "knowledge": "knowledge",
    "planner": "planner",
    "physics": "propagator",
    "propagator": "propagator",
    "motion": "motion",
    "cost": "cost",
    "executor": "executor",
}
"""What a user may name in ``-o STAGE.NAME=VALUE`` (a stage or a kind), and the component kind it means."""


def component_kind(name: str) -> ComponentKind | None:
    """The component kind a stage or kind name means, or None for an unknown name."""
    return STAGES.get(name)
