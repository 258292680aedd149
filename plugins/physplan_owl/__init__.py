"""physplan plugin 'owl' (bundled): scenarios written in the physplan ontology.

Registers the knowledge source ``owl``, which reads Turtle, RDF/XML and
N-Triples files (see ``ontologies/physplan.ttl``). rdflib and pyshacl are
imported only when a scenario is read, so ``physplan plugins`` stays fast.
"""

from __future__ import annotations

from physplan import Registry, hookimpl
from physplan.plugin.protocols import KnowledgeSource

__all__ = ["physplan_register_knowledge_sources"]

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
