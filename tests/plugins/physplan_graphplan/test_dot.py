"""The planning graph's DOT is drawn as the paper's Fig. 2: levels left to right, facts numbered, plans highlighted."""

from __future__ import annotations

import itertools
import re
import shutil
import subprocess
from pathlib import Path

import physplan
import pytest
from physplan.models import PlanLimits

PLAN_COLOUR = "#1f5fbf"


@pytest.fixture(scope="module")
def two_rooms_dot() -> tuple[str, physplan.PlanSet]:
    scenario = physplan.load_scenario("two-rooms")
    planner = physplan.component("planner", "graphplan").create()
    text = planner.graph_dot(scenario.domain, scenario.problem, PlanLimits(), noops=False)  # type: ignore[attr-defined]
    return text, physplan.plan_all(scenario)


def _node_lines(text: str, prefix: str) -> dict[str, str]:
    return {m[1]: m[0] for m in re.finditer(rf"^\s+({prefix}\d+_\d+) \[.*\];$", text, flags=re.MULTILINE)}


def test_levels_run_left_to_right_in_their_own_columns(two_rooms_dot: tuple[str, physplan.PlanSet]) -> None:
    text, plans = two_rooms_dot
    assert "rankdir=LR;" in text
    assert "newrank=true;" in text  # without it Graphviz ignores rank=same inside clusters
    horizon = plans.horizon
    assert horizon == 5
    for k in range(horizon + 1):
        assert f'subgraph cluster_f{k} {{ label="S{k}"; style=rounded; color="#cccccc"; rank=same;' in text
    for k in range(1, horizon + 1):
        assert f'subgraph cluster_a{k} {{ label="A{k}"; style=rounded; color="#cccccc"; rank=same;' in text
    # Every edge goes from one level to the next: facts of S(k-1) into actions of Ak, actions of Ak into S(k).
    for source, target in re.findall(r"^\s+(\w+) -> (\w+)(?: \[[^]]*\])?;$", text, flags=re.MULTILINE):
        if target == "legend":
            continue
        level_of = {name: int(name[1:].split("_")[0]) for name in (source, target)}
        if source.startswith("f"):
            assert target.startswith("a"), (source, target)
            assert level_of[target] == level_of[source] + 1, (source, target)
        else:
            assert target.startswith("f"), (source, target)
            assert level_of[target] == level_of[source], (source, target)


def test_facts_are_numbered_with_a_legend_and_actions_name_what_they_connect(
    two_rooms_dot: tuple[str, physplan.PlanSet],
) -> None:
    text, _ = two_rooms_dot
    legend = dict(re.findall(r'<tr><td align="right">(\d+)</td><td align="left">([^<]+)</td></tr>', text))
    assert legend["1"] == "(has-access robot p1)"
    assert "(at robot goal p4)" in legend.values()
    assert "(at robot goal p5)" in legend.values()
    number = {fact: n for n, fact in legend.items()}
    facts = _node_lines(text, "f")
    assert all("shape=circle" in line for line in facts.values())
    # A fact's node shows its number; its text is the tooltip.
    assert re.search(
        rf'f0_\d+ \[shape=circle, .*label="{number["(has-access robot p1)"]}", tooltip="\(has-access robot p1\)"', text
    )
    # (move robot m_a p1) needs (has-access robot p1) and adds (at robot m_a p1): "1 → 6" style.
    move = number["(has-access robot p1)"], number["(at robot m_a p1)"]
    assert f'label="(move robot m_a p1)\\n{move[0]} → {move[1]}"' in text


def test_the_plans_actions_and_their_facts_are_highlighted(two_rooms_dot: tuple[str, physplan.PlanSet]) -> None:
    text, plans = two_rooms_dot
    actions = _node_lines(text, "a")
    hot = {
        (int(name[1:].split("_")[0]), re.search(r'label="([^\\"]+)', line)[1])  # type: ignore[index]
        for name, line in actions.items()
        if PLAN_COLOUR in line
    }
    expected = {(k, str(a)) for plan in plans.plans for k, step in enumerate(plan.steps, start=1) for a in step}
    assert hot == expected
    assert len(expected) == 8  # plan B's 3 actions and plan A's 5, at the levels of their Foata steps
    # The goal facts the plans reach are highlighted at the plans' last levels.
    legend = {fact: n for n, fact in re.findall(r'<td align="right">(\d+)</td><td align="left">([^<]+)</td>', text)}
    goal_p4 = re.search(rf'f5_\d+ \[shape=circle, .*label="{legend["(at robot goal p4)"]}".*\];', text)
    assert goal_p4 is not None
    assert PLAN_COLOUR in goal_p4[0]
    # Edges between highlighted nodes are drawn in the plan colour, the rest grey.
    assert f'[color="{PLAN_COLOUR}", penwidth=1.6]' in text
    assert text.count(PLAN_COLOUR) < text.count(" -> ")


@pytest.mark.skipif(
    shutil.which("dot") is None, reason="Graphviz's dot is not installed (optional: apt-get install graphviz)"
)
def test_graphviz_lays_the_levels_out_left_to_right(
    two_rooms_dot: tuple[str, physplan.PlanSet], tmp_path: Path
) -> None:
    text, _ = two_rooms_dot
    source = tmp_path / "graph.dot"
    source.write_text(text)
    laid = subprocess.run(["dot", "-Tplain", str(source)], capture_output=True, text=True, check=True).stdout
    x = {parts[1]: float(parts[2]) for parts in (line.split() for line in laid.splitlines()) if parts[0] == "node"}
    columns = [
        sorted(x[name] for name in x if name.startswith(f"{kind}{k}_"))
        for k in range(6)
        for kind in ("a", "f")
        if any(name.startswith(f"{kind}{k}_") for name in x)
    ]
    for left, right in itertools.pairwise(columns):
        assert max(left) < min(right), "a level overlaps the next one"
    assert x["legend"] > max(x[name] for name in x if name != "legend")
