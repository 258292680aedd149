"""A report as the terminal shows it: one table per plan in the cost model's own columns, then the verdict.

The columns are what the cost model declares (:class:`~physplan.CostSchema`):
one per cost component, headed by its name and unit, then a row of totals and,
when the model ranks by a score, a row with the score. For the paper's model
that is Table I of the paper: move (N·m·s), push (J/s), task-feasibility α.
"""

from __future__ import annotations

import math

from rich.console import Console
from rich.table import Table
from rich.text import Text

from physplan.cli._terminal import styled
from physplan.models import PlanEvaluation, Report, Scene

__all__ = ["plan_table", "print_report", "verdict"]


def _cost(value: float | None) -> str:
    return "∞" if value is None else f"{value:.5f}"


def plan_table(report: Report, evaluation: PlanEvaluation) -> Table:
    """One plan: per-action costs by component, the totals, the score."""
    schema = report.cost
    chosen = evaluation.plan_id == report.ranking.best
    title = f"plan {evaluation.plan_id}" + (" (chosen)" if chosen else "")
    table = Table(title=title, title_justify="left", title_style="bold" if chosen else "")
    table.add_column("#", justify="right")
    table.add_column("action")
    table.add_column("status")
    for component in schema.components:
        table.add_column(component.heading, justify="right")
    for position, (outcome, costs) in enumerate(zip(evaluation.outcomes, evaluation.costs, strict=True), start=1):
        cells = [_cost(costs.get(c.name)) if c.name in costs else "" for c in schema.components]
        table.add_row(str(position), str(outcome.action), outcome.status.value, *cells)
    table.add_section()
    table.add_row("", "total", "", *(_cost(evaluation.total(c.name)) for c in schema.components))
    if schema.score is not None:
        score = evaluation.score
        shown = "infeasible" if score is None else f"{score:.5f}"
        table.add_row("", schema.score.label, "", *([""] * (len(schema.components) - 1)), shown)
    return table


def verdict(report: Report) -> Text:
    """``chosen: plan 2 (α = 0.63237, μ = 0.5, seed 1): (move ...) ...`` (its start in bold), or why none was."""
    schema = report.cost
    settings = [f"{symbol} = {value}" for symbol, value in schema.parameters] + [f"seed {report.seed}"]
    best = report.best
    if best is None:
        why = f": {report.message}" if report.message else ""
        return styled(("no feasible plan", "bold"), f" ({', '.join(settings)}){why}")
    if schema.score is not None and best.score is not None:
        settings.insert(0, f"{schema.score.symbol} = {best.score:.5f}")
    return styled((f"chosen: plan {best.plan_id}", "bold"), f" ({', '.join(settings)}): {best.plan}")


TABLES = 12
"""With more plans than this, only the chosen plan's table is printed (the JSON report has them all)."""


def search_line(report: Report) -> str:
    """``search: best-first, 64 plans: 2 evaluated, 47 pruned by bounds, ...; proven`` (one line)."""
    s = report.search
    parts = [f"{s.evaluated} evaluated"]
    for count, what in (
        (s.infeasible, "infeasible"),
        (s.nogood, "pruned by nogoods"),
        (s.bound, "pruned by bounds"),
        (s.not_reached, "not decided"),
    ):
        if count:
            parts.append(f"{count} {what}")
    work = f"{s.played} of {s.actions} actions played, {s.shared} shared, {s.propagations} propagations"
    verdict_text = "proven" if s.proven else "not proven"
    line = f"search: {s.mode}, {s.plans} plans: {', '.join(parts)}; {work}; {verdict_text}"
    return line + (f" ({s.note})" if s.note else "")


def print_report(report: Report, console: Console) -> None:
    """The tables of the plans (only the chosen one's when there are many), the verdict, and why each other
    plan lost, failed or was pruned (in a scene in space, first where the arm's base stands and how that was
    chosen)."""
    many = len(report.evaluations) > TABLES
    if isinstance(report.world, Scene):
        arm = report.world.robot
        base = arm.base
        where = f"({base.x:.3f}, {base.y:.3f}, {base.z:.3f}) m, yaw {math.degrees(base.yaw):.0f}°"
        console.print(
            f"arm {arm.name}: base at {where}" + (f", {arm.base_source}" if arm.base_source else ""),
            soft_wrap=True,
            highlight=False,
        )
    for evaluation in report.evaluations:
        if many and evaluation.plan_id != report.ranking.best:
            continue
        console.print(plan_table(report, evaluation))
        console.print()
    if many:
        console.print(f"({len(report.evaluations) - 1} other plans: their tables are in the JSON report)")
    console.print(verdict(report), soft_wrap=True)
    s = report.search
    if s.mode != "exhaustive" or not s.complete or many:
        console.print(search_line(report), soft_wrap=True, highlight=False)
    if any(word in s.horizon for word in ("cut", "grow", "may exist")):
        console.print(f"{s.horizon}", soft_wrap=True, highlight=False)
    for plan_id, why in report.ranking.reasons:
        console.print(f"plan {plan_id}: {why}", soft_wrap=True, highlight=False)
