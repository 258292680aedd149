"""The planning graph as Graphviz DOT, drawn as the paper's Fig. 2.

State levels S0..ST and action levels A1..AT alternate left to right, one
column each. As in Fig. 2, each fact is a numbered circle (the numbers are
explained in a legend table at the right) and each action is labelled with
its ground action and the facts it connects (``5 → 2``: needs fact 5, adds
fact 2). The actions of the plans, at the level of their Foata step, are
drawn bold blue, with the facts they need and add and the edges between them;
everything else is grey, so the plans stand out as the paper's highlighted
states do. No-ops are small dots (``--no-noops`` leaves them out), mutex
pairs dashed red edges (``--mutexes``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from physplan.models import TaskPlan

from physplan_graphplan.grounding import bits

if TYPE_CHECKING:
    from physplan_graphplan.solver import Solver

__all__ = ["render_dot"]

_PLAN = "#1f5fbf"
_PLAN_FILL = "#dbe8fb"
_OTHER = "#9a9a9a"


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _html(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def render_dot(solver: Solver, levels: int, plans: Sequence[TaskPlan], *, noops: bool, mutexes: bool) -> str:
    """DOT text: state levels 0..``levels`` and the action levels between them, left to right, as Fig. 2.

    The plans' actions are highlighted at the level of their Foata step,
    with the facts they need (one level before) and add (at their level).
    """
    graph = solver.graph
    task = solver.task
    nf = graph.num_facts
    highlighted: set[tuple[int, str]] = set()
    for plan in plans:
        for k, step in enumerate(plan.steps, start=1):
            highlighted.update((k, str(a)) for a in step)
    # Facts are numbered in order of first appearance (level by level, by text), as Fig. 2 numbers them.
    number: dict[int, int] = {}
    for k in range(levels + 1):
        for f in sorted(bits(graph.level(k).facts), key=lambda f: task.facts[f]):
            number.setdefault(f, len(number) + 1)
    hot_nodes: set[tuple[int, int]] = set()
    hot_facts: set[tuple[int, int]] = set()
    for k in range(1, levels + 1):
        for u in bits(graph.level(k).nodes & graph.op_nodes):
            if (k, task.ops[u - nf].text) in highlighted:
                hot_nodes.add((k, u))
                hot_facts.update((k - 1, f) for f in bits(graph.pre[u]))
                hot_facts.update((k, f) for f in bits(graph.add[u]))
    title = f"planning graph: {levels + 1} state levels, {len(plans)} plan(s) highlighted"
    lines = [
        "digraph planning_graph {",
        "  rankdir=LR;",
        "  newrank=true;",
        "  ranksep=0.7;",
        "  nodesep=0.12;",
        f"  label={_quote(title)};",
        "  labelloc=t;",
        '  fontname="Helvetica";',
        f'  node [fontname="Helvetica", fontsize=10, color="{_OTHER}", fontcolor="#333333"];',
        f'  edge [color="{_OTHER}", arrowsize=0.5, penwidth=0.6];',
    ]
    for k in range(levels + 1):
        level = graph.level(k)
        lines.append(f'  subgraph cluster_f{k} {{ label="S{k}"; style=rounded; color="#cccccc"; rank=same;')
        for f in sorted(bits(level.facts), key=lambda f: number[f]):
            style = (
                f', style="bold,filled", color="{_PLAN}", fillcolor="{_PLAN_FILL}", fontcolor="{_PLAN}"'
                if (k, f) in hot_facts
                else ""
            )
            lines.append(
                f"    f{k}_{f} [shape=circle, width=0.35, fixedsize=true, label={_quote(str(number[f]))}, "
                f"tooltip={_quote(task.facts[f])}{style}];"
            )
        lines.append("  }")
        if k == 0:
            continue
        shown = level.nodes if noops else level.nodes & graph.op_nodes
        lines.append(f'  subgraph cluster_a{k} {{ label="A{k}"; style=rounded; color="#cccccc"; rank=same;')
        for u in bits(shown):
            if u < nf:
                lines.append(f'    a{k}_{u} [shape=point, width=0.06, tooltip="noop {number.get(u, 0)}"];')
                continue
            text = task.ops[u - nf].text
            needs = ",".join(str(number[f]) for f in sorted(bits(graph.pre[u]), key=lambda f: number[f]))
            adds = ",".join(str(number[f]) for f in sorted(bits(graph.add[u]), key=lambda f: number[f]))
            label = f"{text}\\n{needs} → {adds}"
            style = f', style=bold, color="{_PLAN}", fontcolor="{_PLAN}"' if (k, u) in hot_nodes else ""
            lines.append(f'    a{k}_{u} [shape=box, label="{label}"{style}];')
        lines.append("  }")
        for u in bits(shown):
            hot = (k, u) in hot_nodes
            edge = f' [color="{_PLAN}", penwidth=1.6]' if hot else ""
            for f in bits(graph.pre[u]):
                lines.append(f"  f{k - 1}_{f} -> a{k}_{u}{edge};")
            for f in bits(graph.add[u]):
                lines.append(f"  a{k}_{u} -> f{k}_{f}{edge};")
            for f in bits(graph.delete[u] & level.facts):
                lines.append(f"  a{k}_{u} -> f{k}_{f} [style=dotted, arrowhead=tee];")
        if mutexes and level.node_mutex is not None:
            for u in bits(shown):
                for v in bits(level.node_mutex[u] & shown):
                    if u < v:
                        lines.append(f"  a{k}_{u} -> a{k}_{v} [dir=none, style=dashed, color=red, constraint=false];")
    if mutexes:
        for k in range(levels + 1):
            level = graph.level(k)
            for f in bits(level.facts):
                for g in bits(level.fact_mutex[f]):
                    if f < g:
                        lines.append(f"  f{k}_{f} -> f{k}_{g} [dir=none, style=dashed, color=red, constraint=false];")
    rows = "".join(
        f'<tr><td align="right">{n}</td><td align="left">{_html(task.facts[f])}</td></tr>'
        for f, n in sorted(number.items(), key=lambda item: item[1])
    )
    lines.append(
        '  legend [shape=plaintext, label=<<table border="0" cellborder="1" cellspacing="0" cellpadding="3">'
        f'<tr><td colspan="2"><b>facts</b></td></tr>{rows}</table>>];'
    )
    last = list(bits(graph.level(levels).facts))
    if last:  # the legend in a column of its own, right of the last state level
        lines.append(f"  f{levels}_{last[0]} -> legend [style=invis];")
    lines.append("}")
    return "\n".join(lines) + "\n"
