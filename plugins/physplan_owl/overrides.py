"""What-if overrides applied to a scenario graph: the literal replaced before any check.

``--set box_c.mass=1.0`` names an individual of the scenario file by its local
name and a numeric property of the physplan ontology by its local name. The
override replaces the individual's value of that property (or adds one) in the
scenario's triples, before the reader, the geometry checks and SHACL see them,
so the new value is checked exactly like one written in the file: a mass of
-1 kg is refused as "pp:mass must be positive", a moved box that overlaps a
wall as an overlap.

A property can be overridden when it is a physical quantity of the ontology (a
datatype property with a ``pp:unit``: pp:mass, pp:friction, pp:maxForce,
pp:drag, pp:x, pp:sizeX, pp:gravity, ...) and it applies to the individual: the
individual states it already, or belongs to the property's ``rdfs:domain``.
"""

from __future__ import annotations

import difflib
from collections.abc import Sequence
from decimal import Decimal
from pathlib import Path

from physplan.errors import ScenarioError
from physplan.models import Override
from rdflib import OWL, RDF, RDFS, XSD, Literal, URIRef
from rdflib.term import Node

from physplan_owl.issues import Issue
from physplan_owl.vocabulary import PP, LoadedGraph, local_name

__all__ = ["annotate", "apply_overrides", "overridable_properties"]


def overridable_properties(loaded: LoadedGraph) -> dict[str, URIRef]:
    """Local name → IRI of every property an override may set (numeric, with a unit)."""
    graph = loaded.merged
    found: dict[str, URIRef] = {}
    for prop in graph.subjects(RDF.type, OWL.DatatypeProperty):
        if isinstance(prop, URIRef) and str(prop).startswith(str(PP)) and (prop, PP.unit, None) in graph:
            found[local_name(prop)] = prop
    return dict(sorted(found.items()))


def _classes(loaded: LoadedGraph, node: Node) -> set[Node]:
    graph = loaded.merged
    seen: set[Node] = set(graph.objects(node, RDF.type))
    todo = list(seen)
    while todo:
        for parent in graph.objects(todo.pop(), RDFS.subClassOf):
            if parent not in seen:
                seen.add(parent)
                todo.append(parent)
    return seen


def _entity(loaded: LoadedGraph, override: Override, source: str) -> URIRef:
    subjects = {s for s in loaded.user.subjects() if isinstance(s, URIRef)}
    matches = sorted((s for s in subjects if local_name(s) == override.entity), key=str)
    if len(matches) == 1:
        return matches[0]
    if matches:
        iris = ", ".join(f"<{m}>" for m in matches)
        raise ScenarioError(
            f"pp:{override.prop}: --set {override}: {len(matches)} individuals are called {override.entity!r} ({iris})",
            source=source,
            element=override.entity,
        )
    names = sorted({local_name(s) for s in subjects if (s, RDF.type, None) in loaded.user})
    close = difflib.get_close_matches(override.entity, names, n=3)
    hint = f"; did you mean {', '.join(close)}?" if close else f"; individuals: {', '.join(names)}"
    raise ScenarioError(
        f"pp:{override.prop}: --set {override}: the scenario has no individual called {override.entity!r}{hint}",
        source=source,
        element=override.entity,
    )


def _property(loaded: LoadedGraph, override: Override, entity: URIRef, source: str) -> URIRef:
    known = overridable_properties(loaded)
    where = f"pp:{override.prop}"
    if override.prop not in known:
        lowered = {name.lower(): name for name in known}
        close = [lowered[c] for c in difflib.get_close_matches(override.prop.lower(), list(lowered), n=3, cutoff=0.75)]
        hint = f"did you mean {', '.join('pp:' + c for c in close)}? " if close else ""
        listing = ", ".join("pp:" + name for name in known)
        raise ScenarioError(
            f"{where}: --set {override}: not a numeric property of the physplan ontology; {hint}overridable: {listing}",
            source=source,
            element=override.entity,
        )
    prop = known[override.prop]
    if (entity, prop, None) in loaded.merged:
        return prop
    domains = set(loaded.merged.objects(prop, RDFS.domain))
    if domains and domains & _classes(loaded, entity):
        return prop
    stated = sorted("pp:" + local_name(p) for p in set(loaded.user.predicates(entity, None)) if local_name(p) in known)
    raise ScenarioError(
        f"{where}: --set {override}: {override.entity} has no pp:{override.prop} to override"
        + (f" (it states {', '.join(stated)})" if stated else ""),
        source=source,
        element=override.entity,
    )


def apply_overrides(loaded: LoadedGraph, overrides: Sequence[Override], path: Path) -> dict[tuple[str, str], str]:
    """Replace each overridden literal in ``loaded`` (its scenario triples and the merged graph), in place.

    :returns: (individual, ``pp:property``) → the override as written, to name it in later messages.
    :raises ScenarioError: naming the file, the individual and the property, for an
        individual the scenario does not have, a property that is not a numeric
        property of the ontology, or one that does not apply to the individual.
    """
    source = str(path)
    applied: dict[tuple[str, str], str] = {}
    for override in overrides:
        entity = _entity(loaded, override, source)
        prop = _property(loaded, override, entity, source)
        # xsd:decimal, as the ontology's ranges (a double would not be in range for OWL tools).
        value = Literal(Decimal(repr(override.value)), datatype=XSD.decimal)
        for graph in (loaded.user, loaded.merged):
            graph.remove((entity, prop, None))
            graph.add((entity, prop, value))
        applied[(override.entity, f"pp:{override.prop}")] = str(override)
    return applied


def annotate(issues: Sequence[Issue], applied: dict[tuple[str, str], str]) -> list[Issue]:
    """``issues`` with the override that set a value named in the message about it."""
    out = []
    for issue in issues:
        written = applied.get((issue.element, issue.prop or ""))
        out.append(
            issue if written is None else Issue(issue.element, f"{issue.message} (set by --set {written})", issue.prop)
        )
    return out
