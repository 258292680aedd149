"""What-if overrides: the syntax, and how they travel through load_scenario, run and the report."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace
from typing import Any

import physplan
import pytest
from physplan.errors import ScenarioError
from physplan.knowledge.overrides import parse_override, parse_overrides
from physplan.models import Override


def test_the_forms_overrides_take() -> None:
    assert parse_override("box_c.mass=1.0") == Override(entity="box_c", prop="mass", value=1.0)
    assert parse_override(" robot.pp:maxForce = 60 ") == Override(entity="robot", prop="maxForce", value=60.0)
    assert parse_overrides({"box_c.friction": "0.3", "box_c.mass": 2}) == (
        Override(entity="box_c", prop="friction", value=0.3),
        Override(entity="box_c", prop="mass", value=2.0),
    )
    mixed = parse_overrides(["box_c.mass=1e-1", Override(entity="robot", prop="drag", value=4.0)])
    assert [str(o) for o in mixed] == ["box_c.mass=0.1", "robot.drag=4.0"]
    assert parse_overrides("floor.gravity=1.62") == (Override(entity="floor", prop="gravity", value=1.62),)
    assert parse_overrides(None) == parse_overrides([]) == parse_overrides({}) == ()


@pytest.mark.parametrize(
    ("given", "message"),
    [
        (["box_c.mass"], r"world\.ttl: --set box_c\.mass: expected ENTITY\.PROPERTY=VALUE.*no '='"),
        (["box_c=1"], r"world\.ttl: --set box_c=1: expected ENTITY\.PROPERTY=VALUE"),
        (["1box.mass=1"], r"expected ENTITY\.PROPERTY=VALUE"),
        (["box_c.mass=heavy"], r"world\.ttl: box_c: pp:mass: the value of --set box_c\.mass=heavy must be a number"),
        (["box_c.mass=nan"], r"box_c: pp:mass: .* must be a finite number, got 'nan'"),
        (["box_c.mass=inf"], r"must be a finite number"),
        ({"box_c.mass": None}, r"box_c: pp:mass: the value of --set box_c\.mass=None must be a number"),
        ({"box_c.mass": True}, r"must be a number"),
        (["box_c.mass=1", "box_c.pp:mass=2"], r"box_c: pp:mass: set twice"),
    ],
)
def test_malformed_overrides_are_one_line_naming_the_file(given: Any, message: str) -> None:
    with pytest.raises(ScenarioError, match=message) as caught:
        parse_overrides(given, source="world.ttl")
    assert "\n" not in str(caught.value)


def test_the_scenario_and_the_report_record_the_overrides() -> None:
    scenario = physplan.load_scenario("two-rooms", overrides={"box_c.mass": 1.5})
    assert scenario.overrides == (Override(entity="box_c", prop="mass", value=1.5),)
    assert physplan.load_scenario("two-rooms").overrides == ()
    report = physplan.run("two-rooms", overrides=["box_c.mass=1.5"], budget=300, max_plans=1)
    assert report.options.overrides == scenario.overrides
    written = [{"entity": "box_c", "prop": "mass", "value": 1.5}]
    assert report.to_dict()["options"]["overrides"] == written
    # A scenario loaded with overrides keeps them in its report.
    assert physplan.run(scenario, budget=300, max_plans=1).to_dict()["options"]["overrides"] == written


def test_overrides_with_an_already_loaded_scenario_are_refused() -> None:
    scenario = physplan.load_scenario("two-rooms")
    with pytest.raises(ScenarioError, match="overrides are applied when a scenario is read"):
        physplan.run(scenario, overrides={"box_c.mass": 1.0})


class _OldSource:
    """A third-party knowledge source that does not declare the capability overrides: load(path) only."""

    def can_load(self, path: Path) -> bool:
        return Path(path).suffix == ".old"

    def load(self, path: Path) -> physplan.Scenario:
        return physplan.load_scenario("two-rooms")

    def validate(self, path: Path) -> list[str]:
        return []


def test_a_source_that_cannot_apply_overrides_refuses_them(plugin_sandbox: Any, tmp_path: Path) -> None:
    world = tmp_path / "world.old"
    world.write_text("anything", encoding="utf-8")
    sandbox = plugin_sandbox(entry_points=True)

    @physplan.hookimpl
    def physplan_register_knowledge_sources(registry: Any) -> None:
        registry.add("old", _OldSource, suffixes={".old"})

    sandbox.register(SimpleNamespace(physplan_register_knowledge_sources=physplan_register_knowledge_sources), "old")
    assert physplan.load_scenario(world).id == "two-rooms"  # without overrides it still works
    with pytest.raises(
        ScenarioError,
        match=r"world\.old: the knowledge source that reads it \(knowledge 'old' \(plugin 'old'\)\) cannot apply overrides \(--set box_c\.mass=1\.0\)",
    ):
        physplan.load_scenario(world, overrides={"box_c.mass": 1.0})
