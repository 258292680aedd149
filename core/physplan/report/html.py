"""A run as HTML: one self-contained page (``physplan run --html``) and the notebook displays.

:func:`report_page` is a complete document: the verdict, the chosen plan, why
each other plan lost, one table per plan in the cost model's columns, the
trajectory plot as inline SVG, and the run's options, components and
provenance. It loads nothing (no script, no stylesheet, no font, no image
from elsewhere), so it opens the same from a file, a mail or an archive.

:func:`report_fragment` and :func:`scenario_fragment` are what
reports and scenarios show in Jupyter (``physplan`` registers them with IPython's HTML formatter).
"""

from __future__ import annotations

import html
from collections.abc import Iterable, Sequence
from pathlib import Path

from physplan.files import write_atomically
from physplan.models import PlanEvaluation, Report, Scenario, World

__all__ = ["check_html_path", "report_fragment", "report_page", "scenario_fragment", "write_html"]

_STYLE = """
.physplan { font-family: system-ui, -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; color: #222;
  line-height: 1.4; max-width: 1200px; }
.physplan h1 { font-size: 1.5em; margin: 0.2em 0; }
.physplan h2 { font-size: 1.2em; margin: 1.2em 0 0.4em; border-bottom: 1px solid #ddd; }
.physplan table { border-collapse: collapse; margin: 0.4em 0 1em; font-size: 0.9em; }
.physplan caption { text-align: left; font-weight: normal; padding: 0.2em 0; }
.physplan caption.chosen { font-weight: bold; }
.physplan th, .physplan td { border: 1px solid #ccc; padding: 0.2em 0.6em; text-align: left; vertical-align: top; }
.physplan th { background: #f3f3f3; }
.physplan td.num { text-align: right; font-variant-numeric: tabular-nums; }
.physplan tfoot td { background: #fafafa; }
.physplan .bad { color: #a00; }
.physplan .verdict { font-size: 1.05em; margin: 0.4em 0; }
.physplan code { font-family: ui-monospace, Menlo, Consolas, monospace; font-size: 0.92em; }
.physplan figure { margin: 0.5em 0; }
.physplan figure svg { max-width: 100%; height: auto; }
.physplan figcaption { font-size: 0.85em; color: #444; max-width: 60em; }
.physplan .muted { color: #666; font-size: 0.9em; }
"""


def check_html_path(path: str | Path) -> Path:
    """``path`` as a :class:`~pathlib.Path` if it names an ``.html`` (or ``.htm``) file.

    :raises PhysplanError: naming the file.
    """
    from physplan.errors import PhysplanError

    path = Path(path)
    if path.suffix.lower() not in (".html", ".htm"):
        raise PhysplanError(f"{path}: an HTML report needs a .html file name")
    return path


def _e(value: object) -> str:
    return html.escape(str(value), quote=True)


def _cost(value: float | None) -> str:
    return "∞" if value is None else f"{value:.5f}"


def _table(caption: str, head: Sequence[str], rows: Iterable[Sequence[str]], *, numeric: Sequence[int] = ()) -> str:
    """An HTML table; cells are escaped, columns in ``numeric`` right-aligned."""
    out = [f"<table><caption>{_e(caption)}</caption>", "<thead><tr>"]
    out += [f"<th>{_e(h)}</th>" for h in head]
    out.append("</tr></thead><tbody>")
    for row in rows:
        cells = "".join(
            f'<td class="num">{_e(c)}</td>' if i in numeric else f"<td>{_e(c)}</td>" for i, c in enumerate(row)
        )
        out.append(f"<tr>{cells}</tr>")
    out.append("</tbody></table>")
    return "".join(out)


def plan_table(report: Report, evaluation: PlanEvaluation) -> str:
    """One plan as a table: per-action costs by the cost model's components, the totals and the score."""
    schema = report.cost
    chosen = evaluation.plan_id == report.ranking.best
    title = f"plan {evaluation.plan_id}" + (" (chosen)" if chosen else "")
    head = ["#", "action", "status", *(c.heading for c in schema.components)]
    width = len(head)
    out = [
        f'<table class="plan" id="plan-{evaluation.plan_id}">',
        f'<caption class="{"chosen" if chosen else ""}">{_e(title)}</caption>',
        "<thead><tr>" + "".join(f"<th>{_e(h)}</th>" for h in head) + "</tr></thead><tbody>",
    ]
    for position, (outcome, costs) in enumerate(zip(evaluation.outcomes, evaluation.costs, strict=True), start=1):
        status = outcome.status.value
        status_cell = f'<td class="bad">{_e(status)}</td>' if status != "solved" else f"<td>{_e(status)}</td>"
        cells = "".join(
            f'<td class="num">{_e(_cost(costs.get(c.name)) if c.name in costs else "")}</td>' for c in schema.components
        )
        title_attr = f' title="{_e(outcome.message)}"' if outcome.message else ""
        out.append(
            f'<tr><td class="num">{position}</td><td{title_attr}><code>{_e(outcome.action)}</code></td>'
            f"{status_cell}{cells}</tr>"
        )
    out.append("</tbody><tfoot>")
    totals = "".join(f'<td class="num">{_e(_cost(evaluation.total(c.name)))}</td>' for c in schema.components)
    out.append(f"<tr><td></td><td>total</td><td></td>{totals}</tr>")
    if schema.score is not None:
        shown = "infeasible" if evaluation.score is None else f"{evaluation.score:.5f}"
        pad = "<td></td>" * (width - 4)
        out.append(f'<tr><td></td><td>{_e(schema.score.label)}</td><td></td>{pad}<td class="num">{_e(shown)}</td></tr>')
    out.append("</tfoot></table>")
    return "".join(out)


def _verdict(report: Report) -> str:
    schema = report.cost
    settings = [f"{symbol} = {value}" for symbol, value in schema.parameters] + [f"seed {report.seed}"]
    best = report.best
    if best is None:
        why = f": {report.message}" if report.message else ""
        return f"<p class='verdict'><strong>no feasible plan</strong> ({_e(', '.join(settings))}){_e(why)}</p>"
    if schema.score is not None and best.score is not None:
        settings.insert(0, f"{schema.score.symbol} = {best.score:.5f}")
    return f"<p class='verdict'><strong>chosen: plan {best.plan_id}</strong> ({_e(', '.join(settings))})</p>"


def _chosen(report: Report) -> str:
    best = report.best
    if best is None:
        return ""
    steps = "".join(
        f"<li>step {k}: " + ", ".join(f"<code>{_e(a)}</code>" for a in step) + "</li>"
        for k, step in enumerate(best.plan.steps, start=1)
    )
    return f"<ol class='chosen-plan'>{steps}</ol>" if steps else ""


def _reasons(report: Report) -> str:
    if not report.ranking.reasons:
        return ""
    items = "".join(f"<li>plan {plan_id}: {_e(why)}</li>" for plan_id, why in report.ranking.reasons)
    return f"<ul class='reasons'>{items}</ul>"


def _plot(report: Report) -> str:
    """The trajectory plot as inline SVG in a figure with its caption; a note when it cannot be drawn."""
    if report.world is None:
        return "<p class='muted'>(no plot: the report has no world)</p>"
    if not isinstance(report.world, World):
        from physplan.errors import PhysplanError
        from physplan.report.plot import figure_svg
        from physplan.report.scene import draw_scene_report

        try:
            svg = figure_svg(draw_scene_report(report))
        except PhysplanError as exc:
            return f"<p class='muted'>(no pictures of the scene: {_e(exc)})</p>"
        caption = (
            "<figcaption>The propagator's renders: each plan's start and the world after each action; the "
            "object an action picks or places in orange (in the hand after a pick).</figcaption>"
        )
        return f"<figure class='trajectories'>{svg}{caption}</figure>"
    from physplan.report.plot import draw_report, figure_svg

    svg = figure_svg(draw_report(report.world, report))
    note = (
        ""
        if report.has_trajectories
        else "<figcaption>The report was written without its trajectories (physplan run --keep-trajectories "
        "keeps them): the plot shows where each plan left the boxes and the robot.</figcaption>"
    )
    return f"<figure class='trajectories'>{svg}{note}</figure>"


def _provenance(report: Report) -> str:
    p = report.provenance
    rows = [
        ("scenario", report.scenario),
        ("scenario SHA-256", report.scenario_sha256 or "(not from a file)"),
        ("scenario file", p.source),
        ("seed", str(report.seed)),
        ("budget", f"{report.budget} propagations per action"),
        ("horizon", "" if report.horizon is None else f"{report.horizon} levels"),
        ("physplan", p.physplan),
        ("Python", p.python),
        ("platform", p.platform),
        ("started", p.started),
    ]
    out = [_table("provenance", ["what", "value"], rows)]
    out.append(_table("libraries", ["library", "version"], p.libraries))
    components = [
        (
            stage,
            c.name,
            c.plugin,
            c.distribution,
            c.version,
            ", ".join(f"{k}={v}" for k, v in c.options),
        )
        for stage, c in report.components
    ]
    out.append(_table("components", ["stage", "name", "plugin", "distribution", "version", "options"], components))
    options = [(name, "default" if value is None else str(value)) for name, value in report.options]
    out.append(_table("options", ["option", "value"], options))
    if report.timings:
        out.append(
            _table("timings", ["phase", "wall time (s)"], ((k, f"{v:.2f}") for k, v in report.timings), numeric=(1,))
        )
    return "".join(out)


def report_fragment(report: Report, *, plot: bool = True, provenance: bool = False) -> str:
    """The report as an HTML fragment (a ``<div>`` with its own style): verdict, chosen plan, reasons, tables, plot.

    :param plot: include the trajectory plot (inline SVG).
    :param provenance: include the provenance, libraries, components and options tables.
    """
    parts = [f"<style>{_STYLE}</style><div class='physplan'>", _verdict(report), _chosen(report), _reasons(report)]
    parts += [plan_table(report, ev) for ev in report.evaluations]
    if plot and report.evaluations:
        parts.append(_plot(report))
    if provenance:
        parts.append(_provenance(report))
    parts.append("</div>")
    return "".join(parts)


def report_page(report: Report) -> str:
    """The report as one self-contained HTML document (nothing loaded from elsewhere)."""
    title = f"physplan report: {report.scenario}"
    sections = [
        f"<h1>{_e(title)}</h1>",
        _verdict(report),
        "<h2>The chosen plan</h2>",
        _chosen(report) or "<p>none: no plan is feasible.</p>",
        "<h2>Why the others lost</h2>",
        _reasons(report) or "<p>there is no other plan.</p>",
        "<h2>Plans</h2>",
        "".join(plan_table(report, ev) for ev in report.evaluations) or f"<p>{_e(report.message)}</p>",
    ]
    if report.evaluations:
        sections += ["<h2>Trajectories</h2>", _plot(report)]
    sections += ["<h2>How it was made</h2>", _provenance(report)]
    body = "".join(sections)
    return (
        "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
        "<meta name='viewport' content='width=device-width, initial-scale=1'>"
        "<link rel='icon' href='data:,'>"
        f"<title>{_e(title)}</title><style>body {{ margin: 1.5em; }}{_STYLE}</style></head>"
        f"<body><main class='physplan'>{body}</main></body></html>\n"
    )


def write_html(report: Report, path: str | Path) -> Path:
    """Write :func:`report_page` to ``path`` atomically; returns the path."""
    path = check_html_path(path)
    write_atomically(path, report_page(report))
    return path


def scenario_fragment(scenario: Scenario, *, plot: bool = True) -> str:
    """A scenario as an HTML fragment: what it holds (objects, regions, goal alternatives) and its world."""
    rows: list[tuple[str, str]] = [("id", scenario.id), ("source", scenario.source)]
    if scenario.description:
        rows.append(("description", scenario.description))
    rows.append(("actions", ", ".join(a.name for a in scenario.domain.actions)))
    goals = scenario.problem.goal
    rows.append(("goal alternatives", "; ".join(f"{i}: " + " ".join(map(str, g)) for i, g in enumerate(goals, 1))))
    world = scenario.world
    parts = [
        f"<style>{_STYLE}</style><div class='physplan'>",
        _table(f"scenario {scenario.id}", ["what", "value"], rows),
    ]
    if isinstance(world, World):
        bodies = [("robot", world.robot.name, f"{world.robot.mass:g} kg", f"max force {world.robot.max_force:g} N")]
        bodies += [
            (
                "box",
                body.name,
                f"{body.mass:g} kg",
                f"μ = {body.friction:g}, slides at {body.sliding_force:.3g} N",
            )
            for body in world.movable
        ]
        parts.append(_table("bodies", ["kind", "name", "mass", "physics"], bodies))
        if plot:
            from physplan.report.plot import draw_world, figure_svg

            parts.append(f"<figure>{figure_svg(draw_world(world, scenario.id))}</figure>")
    parts.append("</div>")
    return "".join(parts)
