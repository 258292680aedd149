"""SHACL validation of a scenario graph with the bundled shapes (``ontologies/shapes.ttl``).

pyshacl runs with inference off on the merged graph (scenario + imports + TBox),
so ``sh:targetClass`` reaches subclass instances through the TBox's
``rdfs:subClassOf`` triples. About 0.1–0.3 s for a bundled scenario; only
``physplan validate`` pays it, ``load`` does not.
"""

from __future__ import annotations

from rdflib import RDF, Graph, Literal, Namespace, URIRef
from rdflib.term import Node

from physplan_owl.issues import Issue
from physplan_owl.vocabulary import LoadedGraph, bundled_graph, local_name, qname

__all__ = ["shacl_issues"]

SH = Namespace("http://www.w3.org/ns/shacl#")

_PROBLEM = {
    "MinCountConstraintComponent": "is missing",
    "MaxCountConstraintComponent": "has too many values",
}


def _describe(component: Node, value: Node | None) -> str:
    name = local_name(component)
    if name in _PROBLEM:
        return _PROBLEM[name]
    if value is None:
        return "is invalid"
    shown = str(value) if isinstance(value, Literal) else qname(value)
    if name == "ClassConstraintComponent":
        return f"has {shown}, of the wrong class"
    return f"has invalid value {shown!r}" if isinstance(value, Literal) else f"has invalid value {shown}"


def shacl_issues(loaded: LoadedGraph) -> list[Issue]:
    """Every SHACL violation of the scenario's own individuals, as issues, sorted by element."""
    import pyshacl

    shapes: Graph = bundled_graph("shapes.ttl")
    _, report, _ = pyshacl.validate(
        loaded.merged,
        shacl_graph=shapes,
        inference="none",
        abort_on_first=False,
        allow_warnings=True,
        advanced=False,
    )
    user_subjects = set(loaded.user.subjects())
    issues: set[Issue] = set()
    for result in report.subjects(RDF.type, SH.ValidationResult):
        focus = report.value(result, SH.focusNode)
        path = report.value(result, SH.resultPath)
        component = report.value(result, SH.sourceConstraintComponent)
        value = report.value(result, SH.value)
        message = report.value(result, SH.resultMessage)
        if focus not in user_subjects:
            continue  # problems of the bundled ontologies are not the user's
        element = local_name(focus) if isinstance(focus, URIRef) else "(blank node)"
        prop = qname(path) if path is not None else None
        problem = _describe(component, value) if component is not None else "is invalid"
        expected = f"; expected {message}" if message is not None else ""
        issues.add(Issue(element, f"{prop or 'value'} {problem}{expected}", prop))
    return sorted(issues, key=lambda i: (i.element, i.prop or "", i.message))
