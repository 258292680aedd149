"""The reference pages cover everything: every ontology term with its unit, every model, every command."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import click

_spec = importlib.util.spec_from_file_location("physplan_docgen", Path(__file__).with_name("docgen.py"))
assert _spec is not None
assert _spec.loader is not None
docgen = sys.modules.get("physplan_docgen") or importlib.util.module_from_spec(_spec)
if "physplan_docgen" not in sys.modules:
    sys.modules["physplan_docgen"] = docgen
    _spec.loader.exec_module(docgen)

DOCS: Path = docgen.DOCS


def _page(name: str) -> str:
    return (DOCS / name).read_text(encoding="utf-8")


def test_every_ontology_term_is_in_the_ontology_reference() -> None:
    page = _page("reference/ontology.md")
    terms = docgen.ontology_terms()
    assert len(terms["classes"]) >= 10
    assert len(terms["datatype-properties"]) >= 10
    for kind, entries in terms.items():
        for term in entries:
            assert f"| `{term['iri']}` |" in page, f"{kind} {term['iri']} is not in docs/reference/ontology.md"


def test_every_decimal_property_has_its_unit_in_the_ontology_reference() -> None:
    page = _page("reference/ontology.md")
    for term in docgen.ontology_terms()["datatype-properties"]:
        if term["range"] != "xsd:decimal":
            continue
        assert term["unit"], f"{term['iri']} has no pp:unit in ontologies/physplan.ttl"
        row = next(line for line in page.splitlines() if line.startswith(f"| `{term['iri']}` |"))
        assert f"`{term['unit']}` [{term['symbol']}]" in row, row
        assert term["symbol"] != term["unit"], f"add the symbol of {term['unit']} to docgen._QUDT_SYMBOLS"


def test_every_public_model_is_in_the_models_reference() -> None:
    from physplan import models
    from pydantic import BaseModel

    page = _page("reference/models.md")
    for name in models.__all__:
        obj = getattr(models, name)
        if isinstance(obj, type) and issubclass(obj, BaseModel) and name != "FrozenModel":
            assert f"### {name}\n" in page, f"model {name} is not in docs/reference/models.md"


def test_every_model_field_states_what_it_is() -> None:
    from physplan import models
    from pydantic import BaseModel

    undocumented = []
    for name in models.__all__:
        obj = getattr(models, name)
        if isinstance(obj, type) and issubclass(obj, BaseModel):
            for field, info in obj.model_fields.items():
                if not info.description and field != "kind":
                    undocumented.append(f"{name}.{field}")
    assert not undocumented, f"fields without a description (the docs show it, with the unit): {undocumented}"


def test_every_command_is_in_the_cli_reference() -> None:
    from physplan.cli import cli

    page = _page("reference/cli.md")
    for name in cli.list_commands(click.Context(cli)):
        assert f"### physplan {name}\n" in page, f"'physplan {name}' is not in docs/reference/cli.md"
