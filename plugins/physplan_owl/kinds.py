"""The action kinds a scenario may name (``pp:motionKind``), as installed: read from physplan's registry.

The ontology does not fix the kinds: any installed plugin may add one, and
the reader and the SHACL shapes accept exactly the installed kinds and their
roles. ``"none"`` is the ontology's own value for an action without motion.
"""

from __future__ import annotations

import physplan
from physplan.models import KindSpec

__all__ = ["NO_MOTION", "installed_kinds", "role_names"]

NO_MOTION = "none"
"""``pp:motionKind "none"``: a task-level action, played out without simulation."""


def installed_kinds() -> dict[str, KindSpec]:
    """Kind name → its declaration, for every installed action kind (sorted by name)."""
    found: dict[str, KindSpec] = {}
    for name in sorted(physplan.components("action")):
        spec = physplan.component("action", name).create().spec
        if isinstance(spec, KindSpec):
            found[name] = spec
    return found


def role_names(kinds: dict[str, KindSpec]) -> list[str]:
    """Every role any of ``kinds`` has, in first-seen order."""
    names: list[str] = []
    for spec in kinds.values():
        for role in spec.roles:
            if role.name not in names:
                names.append(role.name)
    return names
