"""Protégé compatibility: the ontologies round-trip through RDF/XML; every RDF syntax loads the same Scenario."""

from __future__ import annotations

import importlib.resources
from pathlib import Path

import physplan
import pytest
from physplan.knowledge.load import bundled_scenarios
from physplan_owl.source import OwlKnowledgeSource
from rdflib import RDF, Graph
from rdflib.compare import isomorphic

ONTOLOGIES = ["physplan.ttl", "paper-domain.ttl"]


def _bundled(name: str) -> Graph:
    graph = Graph()
    graph.parse(data=importlib.resources.files("physplan_owl.ontologies").joinpath(name).read_bytes(), format="turtle")
    return graph


@pytest.mark.parametrize("name", ONTOLOGIES)
@pytest.mark.parametrize("fmt", ["xml", "pretty-xml"])
def test_ontology_round_trips_through_rdf_xml(name: str, fmt: str) -> None:
    graph = _bundled(name)
    text = graph.serialize(format=fmt)
    back = Graph().parse(data=text, format="xml")
    assert len(back) == len(graph)
    assert isomorphic(back, graph)


@pytest.mark.parametrize("name", [*ONTOLOGIES, "scenarios"])
def test_no_rdf_lists(name: str) -> None:
    """rdf:List breaks OWL DL tools; atoms and parameters are numbered properties instead."""
    graphs = (
        [_bundled(name)]
        if name != "scenarios"
        else [Graph().parse(path, format="turtle") for path in bundled_scenarios().values() if path.suffix == ".ttl"]
    )
    for graph in graphs:
        assert not list(graph.triples((None, RDF.first, None)))


def _copy(tmp_path: Path, name: str, fmt: str, suffix: str) -> Path:
    graph = Graph().parse(bundled_scenarios()[name], format="turtle")
    target = tmp_path / f"{name}{suffix}"
    target.write_text(graph.serialize(format=fmt), encoding="utf-8")
    return target


@pytest.mark.parametrize(
    ("fmt", "suffix"), [("xml", ".rdf"), ("pretty-xml", ".owl"), ("nt", ".nt"), ("xml", ".xml"), ("turtle", ".owl")]
)
def test_other_syntaxes_load_the_same_scenario(tmp_path: Path, fmt: str, suffix: str) -> None:
    original = physplan.load_scenario("two-rooms")
    copy = physplan.load_scenario(_copy(tmp_path, "two-rooms", fmt, suffix))
    assert copy.id == original.id
    assert copy.world == original.world
    assert copy.domain == original.domain
    assert copy.problem == original.problem
    assert copy.description == original.description


def test_rdf_xml_copy_validates_clean(tmp_path: Path) -> None:
    assert OwlKnowledgeSource().validate(_copy(tmp_path, "three-routes", "xml", ".rdf")) == []


def test_local_import_of_a_domain_file(tmp_path: Path) -> None:
    """A scenario may import a domain file next to it (relative IRI): no network, no bundled name."""
    domain = importlib.resources.files("physplan_owl.ontologies").joinpath("paper-domain.ttl").read_text()
    (tmp_path / "my-domain.ttl").write_text(domain)
    text = (
        bundled_scenarios()["two-rooms"]
        .read_text()
        .replace("owl:imports <https://w3id.org/physplan/paper-domain>", "owl:imports <my-domain.ttl>")
    )
    path = tmp_path / "local.ttl"
    path.write_text(text)
    scenario = physplan.load_scenario(path)
    assert scenario.domain == physplan.load_scenario("two-rooms").domain


@pytest.mark.parametrize("name", ["physplan.ttl", "paper-domain.ttl", "two-rooms", "too-heavy", "three-routes"])
def test_only_declared_terms_are_used(name: str) -> None:
    """The misspelling check passes on physplan's own files (every class and property is declared)."""
    from physplan_owl.reader import GraphReader
    from physplan_owl.vocabulary import load_with_imports

    if name.endswith(".ttl"):
        user = _bundled(name)
        merged = _bundled("physplan.ttl") + user
    else:
        loaded = load_with_imports(bundled_scenarios()[name])
        user, merged = loaded.user, loaded.merged
    reader = GraphReader(merged, user)
    reader.check_terms()
    assert reader.issues == []
