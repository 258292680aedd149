"""physplan plugin 'owl' (bundled): scenarios written in the physplan ontology.

Registers the knowledge source ``owl``, which reads Turtle, RDF/XML and
N-Triples files (see ``ontologies/physplan.ttl``), and the scenario family
``corridors`` (:mod:`physplan_owl.families`), which writes them. rdflib and
pyshacl are imported only when a scenario is read, so ``physplan plugins``
stays fast.
"""

from __future__ import annotations

from typing import Any

from physplan import Registry, hookimpl
from physplan.plugin.protocols import KnowledgeSource, ScenarioFamily

from physplan_owl.families import CorridorsOptions

__all__ = ["physplan_register_knowledge_sources", "physplan_register_scenario_families"]

SUFFIXES = (".ttl", ".owl", ".rdf", ".xml", ".nt")


def _factory() -> KnowledgeSource:
    from physplan_owl.source import OwlKnowledgeSource

    return OwlKnowledgeSource()


@hookimpl
def physplan_register_knowledge_sources(registry: Registry[KnowledgeSource]) -> None:
    """Register the ``owl`` knowledge source."""
    registry.add(
        "owl",
        _factory,
        description="physplan ontology scenarios (Turtle, RDF/XML, N-Triples) via rdflib, SHACL validation",
        suffixes=SUFFIXES,
        capabilities={"overrides"},
    )


def _corridors(**parameters: Any) -> ScenarioFamily:
    from physplan_owl.families import Corridors

    return Corridors(CorridorsOptions.model_validate(parameters))


@hookimpl
def physplan_register_scenario_families(registry: Registry[ScenarioFamily]) -> None:
    """Register the ``corridors`` family."""
    registry.add(
        "corridors",
        _corridors,
        description="R rooms in series, K corridors per wall, B boxes per corridor: about K^(R-1) task plans",
        options=CorridorsOptions,
    )
