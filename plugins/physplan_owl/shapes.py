"""SHACL validation of a scenario graph with the bundled shapes (``ontologies/shapes.ttl``)."""

from __future__ import annotations

from physplan_owl.issues import Issue
from physplan_owl.vocabulary import LoadedGraph

__all__ = ["shacl_issues"]


def shacl_issues(loaded: LoadedGraph) -> list[Issue]:
    """Every SHACL violation, as issues (placeholder until the shapes exist)."""
    return []
