"""The planning graph as Graphviz DOT (the paper's Fig. 2)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from physplan.models import TaskPlan

from physplan_graphplan.grounding import bits

if TYPE_CHECKING:
    from physplan_graphplan.planner import Solver

__all__ = ["render_dot"]


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def render_dot(solver: Solver, levels: int, plans: Sequence[TaskPlan], *, noops: bool, mutexes: bool) -> str:
    """DOT text: fact levels 0..``levels`` and the action levels between them, left to right.

    Actions of the plans are drawn bold at the level of their Foata step;
    with ``mutexes`` the mutex pairs of each level are dashed red edges.
    """
    graph = solver.graph
    task = solver.task
    nf = graph.num_facts
    highlighted: set[tuple[int, str]] = set()
    for plan in plans:
        for k, step in enumerate(plan.steps, start=1):
            highlighted.update((k, str(a)) for a in step)
    lines = [
        "digraph planning_graph {",
        "  rankdir=LR;",
        '  node [fontname="Helvetica", fontsize=10];',
        f"  label={_quote(f'planning graph, {levels} levels, {len(plans)} plan(s)')};",
    ]
    for k in range(levels + 1):
        level = graph.level(k)
        lines.append(f"  subgraph cluster_f{k} {{ label={_quote(f'facts {k}')}; rank=same;")
        for f in bits(level.facts):
            lines.append(f"    f{k}_{f} [shape=ellipse, label={_quote(task.facts[f])}];")
        lines.append("  }")
        if k == 0:
            continue
        shown = level.nodes if noops else level.nodes & graph.op_nodes
        lines.append(f"  subgraph cluster_a{k} {{ label={_quote(f'actions {k}')}; rank=same;")
        for u in bits(shown):
            if u < nf:
                lines.append(f'    a{k}_{u} [shape=point, width=0.08, xlabel="noop"];')
            else:
                text = task.ops[u - nf].text
                style = ", style=bold, color=blue" if (k, text) in highlighted else ""
                lines.append(f"    a{k}_{u} [shape=box, label={_quote(text)}{style}];")
        lines.append("  }")
        for u in bits(shown):
            for f in bits(graph.pre[u]):
                lines.append(f"  f{k - 1}_{f} -> a{k}_{u};")
            for f in bits(graph.add[u]):
                lines.append(f"  a{k}_{u} -> f{k}_{f};")
            for f in bits(graph.delete[u] & level.facts):
                lines.append(f"  a{k}_{u} -> f{k}_{f} [style=dotted, color=gray, arrowhead=tee];")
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
    lines.append("}")
    return "\n".join(lines) + "\n"
