"""physplan plugin 'pddl' (bundled): PDDL domain + problem files as task-level scenarios.

Registers the knowledge source ``pddl``. Besides ``load(problem)`` it offers
``load_pair(domain, problem)`` (capability ``"domain-problem"``) for the two-file form.
"""

from __future__ import annotations

from physplan import Registry, hookimpl
from physplan.plugin.protocols import KnowledgeSource

__all__ = ["physplan_register_knowledge_sources"]


def _factory() -> KnowledgeSource:
    from physplan_pddl.source import PddlKnowledgeSource

    return PddlKnowledgeSource()


@hookimpl
def physplan_register_knowledge_sources(registry: Registry[KnowledgeSource]) -> None:
    """Register the ``pddl`` knowledge source."""
    registry.add(
        "pddl",
        _factory,
        description="PDDL domain + problem (STRIPS, typing, negative preconditions, or-goals); task level only",
        capabilities={"domain-problem"},
        suffixes={".pddl"},
    )
