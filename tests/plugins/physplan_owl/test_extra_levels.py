"""A scenario may ask for planning levels beyond the default horizon (pp:extraLevels on its header)."""

from __future__ import annotations

from pathlib import Path

import physplan
import pytest
from physplan.errors import ScenarioError
from physplan.knowledge.load import resolve_scenario
from physplan_owl.source import OwlKnowledgeSource

HEADER = "pp:extraLevels 1 ."


def _variant(tmp_path: Path, replacement: str) -> Path:
    text = resolve_scenario("pick-or-push").read_text(encoding="utf-8")
    assert HEADER in text
    path = tmp_path / "variant.ttl"
    path.write_text(text.replace(HEADER, replacement), encoding="utf-8")
    return path


def test_pick_or_push_asks_one_level_so_both_plans_are_weighed() -> None:
    scenario = physplan.load_scenario("pick-or-push")
    assert scenario.extra_levels == 1
    found = physplan.plan_all(scenario)
    assert found.horizon == 4
    assert [len(plan.actions) for plan in found.plans] == [3, 4]  # push, then pick and place
    assert "asked by the scenario" in found.note


def test_a_run_s_levels_replace_the_scenario_s() -> None:
    scenario = physplan.load_scenario("pick-or-push")
    assert [len(p.actions) for p in physplan.plan_all(scenario, horizon=3).plans] == [3]
    given = physplan.plan_all(scenario, extra_levels=2)
    assert given.horizon == 5
    assert "asked by the scenario" not in given.note


def test_without_it_the_paper_s_horizon(tmp_path: Path) -> None:
    scenario = OwlKnowledgeSource().load(_variant(tmp_path, "."))
    assert scenario.extra_levels == 0
    assert [len(p.actions) for p in physplan.plan_all(scenario).plans] == [3]


@pytest.mark.parametrize("value", ["-1", "1.5", '"one"', "5000"])
def test_a_bad_value_is_one_line_naming_the_property(tmp_path: Path, value: str) -> None:
    path = _variant(tmp_path, f"pp:extraLevels {value} .")
    with pytest.raises(ScenarioError) as info:
        OwlKnowledgeSource().load(path)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(f"{path}: ")
    assert "pp:extraLevels" in message or "planning levels" in message
