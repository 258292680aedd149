"""SHACL validation of a scenario graph with the bundled shapes (``ontologies/shapes.ttl``).

pyshacl runs with inference off on the merged graph (scenario + imports + TBox),
so ``sh:targetClass`` reaches subclass instances through the TBox's
``rdfs:subClassOf`` triples. About 0.1–0.3 s for a bundled scenario; only
``physplan validate`` pays it, ``load`` does not. The values of ``pp:motionKind``
and ``pp:role`` are not in the file: they come from the installed action kinds
(:func:`shapes_graph`).
"""

from __future__ import annotations

from rdflib import RDF, BNode, Graph, Literal, Namespace, URIRef
from rdflib.collection import Collection
from rdflib.term import Node

from physplan_owl.issues import Issue
from physplan_owl.kinds import NO_MOTION, installed_kinds, role_names
from physplan_owl.vocabulary import LoadedGraph, bundled_graph, local_name, qname

__all__ = ["shacl_issues", "shapes_graph"]

SH = Namespace("http://www.w3.org/ns/shacl#")
PPS = Namespace("https://w3id.org/physplan/shapes#")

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


_SHAPES: dict[tuple[tuple[str, ...], tuple[str, ...]], Graph] = {}


def shapes_graph() -> Graph:
    """The bundled shapes with the values the registry allows: ``pp:motionKind`` one of the installed kinds
    (or ``"none"``), ``pp:role`` one of their roles (cached per set of installed kinds)."""
    kinds = installed_kinds()
    names = (*kinds, NO_MOTION)
    roles = tuple(role_names(kinds))
    key = (names, roles)
    if key not in _SHAPES:
        graph = Graph()
        for triple in bundled_graph("shapes.ttl"):
            graph.add(triple)
        for shape, values, message in (
            (
                PPS.MotionKindProperty,
                names,
                f"at most one of {', '.join(repr(n) for n in names)}: the installed action kind that plays "
                "the action out in physics ('none': task level only)",
            ),
            (PPS.RoleProperty, roles, f"at most one role of an installed action kind: {', '.join(roles)}"),
        ):
            graph.add((shape, SH["in"], Collection(graph, BNode(), [Literal(v) for v in values]).uri))
            graph.add((shape, SH.message, Literal(message)))
        _SHAPES[key] = graph
    return _SHAPES[key]


def shacl_issues(loaded: LoadedGraph) -> list[Issue]:
    """Every SHACL violation of the scenario's own individuals, as issues, sorted by element."""
    import pyshacl

    shapes = shapes_graph()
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
