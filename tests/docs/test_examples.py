"""The docs' worked examples are real: the scenario validates and plans as the docs say,
excerpts are verbatim, the example plugin runs on it."""

from __future__ import annotations

import re
import sys
from collections.abc import Callable
from pathlib import Path

import physplan
import pytest
from click.testing import Result

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
DETOUR = DOCS / "examples" / "detour.ttl"

_EXCERPT = re.compile(
    r"^<!-- excerpt: (?P<path>\S+) -->\n(?P<fence>`{3,})\w*\n(?P<code>.*?)^(?P=fence)$", re.DOTALL | re.MULTILINE
)


def _needs(kind: str, name: str) -> None:
    if name not in physplan.components(kind):  # type: ignore[arg-type]
        pytest.skip(f"{kind} {name!r} is not installed yet")


def test_excerpts_are_verbatim_parts_of_their_files() -> None:
    found = 0
    for page in sorted(DOCS.rglob("*.md")):
        for match in _EXCERPT.finditer(page.read_text(encoding="utf-8")):
            found += 1
            source = (ROOT / match["path"]).read_text(encoding="utf-8")
            assert match["code"] in source, f"{page.relative_to(DOCS)}: excerpt no longer in {match['path']}"
    assert found >= 1


def test_the_worked_scenario_is_clean_for_its_knowledge_source() -> None:
    _needs("knowledge", "owl")
    source = physplan.component("knowledge", "owl").create()
    assert source.can_load(DETOUR)
    assert source.validate(DETOUR) == []


def test_physplan_validate_accepts_the_worked_scenario(physplan_cli: Callable[..., Result]) -> None:
    _needs("knowledge", "owl")
    from physplan.cli import cli

    if "validate" not in cli.commands:
        pytest.skip("physplan validate is not available yet")
    result = physplan_cli("validate", str(DETOUR))
    assert result.exit_code == 0, result.output


def test_the_worked_scenario_has_the_two_plans_the_docs_list() -> None:
    _needs("knowledge", "owl")
    _needs("planner", "graphplan")
    plans = physplan.plan_all(physplan.load_scenario(DETOUR))
    assert [str(p) for p in plans.plans] == [
        "(move robot goal p3)",
        "(move robot m_crate p1) (push robot crate m_crate north p2 p1) (move robot goal p2)",
    ]


def test_the_example_cost_plugin_runs_the_worked_scenario(plugin_sandbox: Callable[..., object]) -> None:
    for kind, name in (("knowledge", "owl"), ("planner", "graphplan"), ("propagator", "pymunk"), ("motion", "kpiece1")):
        _needs(kind, name)
    sys.path.insert(0, str(ROOT / "examples" / "physplan-example" / "src"))
    try:
        import physplan_example
    finally:
        sys.path.pop(0)
    sandbox = plugin_sandbox(entry_points=True)
    if "energy" not in physplan.components("cost"):
        sandbox.register(physplan_example, "energy")  # type: ignore[attr-defined]
    report = physplan.run(DETOUR, cost="energy", seed=1)
    assert dict(report.components)["cost"].name == "energy"
    assert report.ranking.best is not None
    assert report.cost.score is None
    for evaluation in report.evaluations:
        assert evaluation.feasible
        assert evaluation.score is None
        total = sum(c.get("work") or 0.0 for c in evaluation.costs)
        assert evaluation.total("work") == pytest.approx(total)
