"""physplan capabilities of a UP engine class, read from the problem kinds it declares."""

from __future__ import annotations

from typing import Any

from unified_planning.engines import OptimalityGuarantee
from unified_planning.model import ProblemKind

__all__ = ["capabilities_of", "classical_kind"]


def classical_kind(*conditions: str) -> ProblemKind:
    """An action-based, flatly typed problem kind with the given conditions kinds."""
    kind = ProblemKind(version=2)
    kind.set_problem_class("ACTION_BASED")
    kind.set_typing("FLAT_TYPING")
    for condition in conditions:
        kind.set_conditions_kind(condition)
    return kind


def capabilities_of(engine: Any) -> frozenset[str]:
    """What a physplan task planner over the UP engine class ``engine`` supports.

    Empty when the engine plans no typed STRIPS problem at all. ``all-plans``
    is not derivable from UP's declarations (UP has no top-k operation mode):
    the caller adds it for engines known to enumerate plans.
    """
    if not (engine.is_oneshot_planner() or engine.is_anytime_planner()) or not engine.supports(classical_kind()):
        return frozenset()
    found = {"typing"}
    if engine.supports(classical_kind("NEGATIVE_CONDITIONS")):
        found.add("negative-preconditions")
    if engine.supports(classical_kind("DISJUNCTIVE_CONDITIONS")):
        found.add("disjunctive-goals")
    if engine.is_oneshot_planner() and engine.satisfies(OptimalityGuarantee.SOLVED_OPTIMALLY):
        found.add("shortest")
    return frozenset(found)
