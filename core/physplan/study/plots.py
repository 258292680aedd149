"""A study's plots (``DIR/*.png``): the score's distribution per plan, and choice shares against μ and each swept value.

- ``alpha.png`` (named after the cost model's score): one panel per
  configuration, a box per plan and μ (median, quartiles, whiskers at 1.5 IQR);
- ``share-mu.png``: one panel per configuration, each plan's share of runs in
  which it was chosen against μ, with its 95 % Wilson band;
- ``share-ENTITY.PROPERTY.png`` for each ``--set`` grid: the shares against the
  grid's values, one panel per μ (columns) and other configuration (rows).

Drawn on bare :class:`matplotlib.figure.Figure` objects (no pyplot, no display)
and written atomically.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from physplan.files import output_file
from physplan.study.overrides import UNITS, parse_override

__all__ = ["MAX_PANELS", "configuration_label", "plot_study"]

MAX_PANELS = 12
"""At most this many panels per figure (the first configurations, in study order)."""

_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:grey")
_LABELLED = ("scenario", "physics", "motion", "cost", "planner")


def _varying(configurations: Sequence[Mapping[str, Any]]) -> list[str]:
    return [key for key in _LABELLED if len({str(c[key]) for c in configurations}) > 1]


def configuration_label(configuration: Mapping[str, Any], varying: Sequence[str], *, skip: str = "") -> str:
    """A short label: the fields that vary across the study, and the grid point (without ``skip``)."""
    parts = [str(configuration[key]) for key in varying]
    parts += [point for point in configuration["grid"] if not (skip and point.startswith(skip + "="))]
    if configuration["perturb"]:
        parts.append("perturbed " + ", ".join(f"{p} ±{s:.0%}" for p, s in configuration["perturb"]))
    return " · ".join(parts) or str(configuration["scenario"])


def _figure(panels: int, columns: int) -> tuple[Any, list[Any]]:
    from matplotlib.figure import Figure

    rows = math.ceil(panels / columns)
    figure = Figure(figsize=(4.4 * columns, 3.2 * rows + 0.5))
    axes = figure.subplots(rows, columns, squeeze=False)
    flat = list(axes.flat)
    for ax in flat[panels:]:
        ax.set_visible(False)
    return figure, flat[:panels]


def _save(figure: Any, path: Path) -> Path:
    from physplan.report.plot import plain_text

    plain_text(figure)  # names from the study (scenario files, grid keys) shown as written
    figure.tight_layout()
    with output_file(path) as temporary:
        figure.savefig(temporary, dpi=120, format="png", metadata={"Software": "physplan"})
    return path


def _legend(ax: Any) -> None:
    """A legend of the plans drawn, or a note that no plan was feasible."""
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7)
    else:
        ax.text(0.5, 0.5, "no feasible plan", transform=ax.transAxes, ha="center", va="center", fontsize=8)


def _colour(plan_id: int) -> str:
    return _COLOURS[(plan_id - 1) % len(_COLOURS)]


def _mu_text(mu: Any) -> str:
    return "default" if mu is None else f"{mu:g}"


def _scores(records: Sequence[Mapping[str, Any]], index: int, plan_id: int) -> list[float]:
    values = []
    for record in records:
        if record.get("report") is None:
            continue
        score = record["rankings"][index]["scores"].get(str(plan_id))
        if score is not None:
            values.append(float(score))
    return values


def _plot_scores(
    summary: Mapping[str, Any], records: Mapping[str, Sequence[Mapping[str, Any]]], folder: Path
) -> Path | None:
    shown = [c for c in summary["configurations"] if c["cost_schema"] and c["cost_schema"]["score"] and c["by_mu"]]
    if not shown:
        return None
    score = shown[0]["cost_schema"]["score"]
    varying = _varying(summary["configurations"])
    panels = shown[:MAX_PANELS]
    figure, axes = _figure(len(panels), min(len(panels), 3))
    for ax, configuration in zip(axes, panels, strict=True):
        plans = [plan["id"] for plan in configuration["plans"]]
        mus = [entry["mu"] for entry in configuration["by_mu"]]
        width = 0.8 / max(1, len(plans))
        for offset, plan_id in enumerate(plans):
            data = [_scores(records[configuration["group"]], i, plan_id) for i in range(len(mus))]
            positions = [i + (offset - (len(plans) - 1) / 2) * width for i in range(len(mus))]
            kept = [(p, d) for p, d in zip(positions, data, strict=True) if d]
            if not kept:
                continue
            boxes = ax.boxplot(
                [d for _, d in kept],
                positions=[p for p, _ in kept],
                widths=width * 0.9,
                patch_artist=True,
                medianprops={"color": "black"},
            )
            for box in boxes["boxes"]:
                box.set(facecolor=_colour(plan_id), alpha=0.5)
            ax.plot([], [], color=_colour(plan_id), lw=6, alpha=0.5, label=f"plan {plan_id}")
        ax.set_xticks(range(len(mus)), [_mu_text(mu) for mu in mus])
        ax.set_xlabel("μ")
        ax.set_ylabel(f"{score['symbol']} (lower wins)")
        ax.set_title(configuration_label(configuration, varying), fontsize=8)
        _legend(ax)
        ax.tick_params(labelsize=7)
    figure.suptitle(_title(f"{score['label']} per plan", summary, len(shown)), fontsize=9)
    return _save(figure, folder / f"{score['name']}.png")


def _title(what: str, summary: Mapping[str, Any], count: int) -> str:
    runs = summary["runs"]
    more = f"; first {MAX_PANELS} of {count} configurations" if count > MAX_PANELS else ""
    return f"{what} ({runs['finished']} runs{more})"


def _share_lines(ax: Any, xs: Sequence[float], plans: Mapping[int, list[tuple[float, float, float]]]) -> None:
    for plan_id, points in sorted(plans.items()):
        if not points:
            continue
        colour = _colour(plan_id)
        ax.plot(xs, [p[0] for p in points], marker="o", ms=3, color=colour, label=f"plan {plan_id}")
        ax.fill_between(xs, [p[1] for p in points], [p[2] for p in points], color=colour, alpha=0.15, lw=0)
    ax.set_ylim(-0.03, 1.03)
    ax.set_ylabel("share chosen (95 % CI)")
    _legend(ax)
    ax.tick_params(labelsize=7)


def _plot_share_mu(summary: Mapping[str, Any], folder: Path) -> Path | None:
    shown = [c for c in summary["configurations"] if c["by_mu"] and c["runs"]]
    if not shown or all(entry["mu"] is None for c in shown for entry in c["by_mu"]):
        return None
    varying = _varying(summary["configurations"])
    panels = shown[:MAX_PANELS]
    figure, axes = _figure(len(panels), min(len(panels), 3))
    for ax, configuration in zip(axes, panels, strict=True):
        entries = [entry for entry in configuration["by_mu"] if entry["mu"] is not None]
        xs = [float(entry["mu"]) for entry in entries]
        plans: dict[int, list[tuple[float, float, float]]] = {}
        for entry in entries:
            for plan in entry["plans"]:
                plans.setdefault(plan["id"], []).append((plan["share"], plan["low"], plan["high"]))
        _share_lines(ax, xs, plans)
        ax.set_xlabel("μ (weight of the push cost)")
        ax.set_title(configuration_label(configuration, varying), fontsize=8)
    figure.suptitle(_title("plan chosen against μ", summary, len(shown)), fontsize=9)
    return _save(figure, folder / "share-mu.png")


def _plot_share_grid(summary: Mapping[str, Any], key: str, folder: Path) -> Path | None:
    configurations = [c for c in summary["configurations"] if c["by_mu"] and c["runs"]]
    varying = _varying(summary["configurations"])
    rows: dict[str, list[tuple[float, Mapping[str, Any]]]] = {}
    for configuration in configurations:
        value = None
        for point in configuration["grid"]:
            entity, prop, number = parse_override(point)
            if f"{entity}.{prop}" == key:
                value = number
        if value is None:
            continue
        label = configuration_label(configuration, varying, skip=key)
        rows.setdefault(label, []).append((value, configuration))
    if not rows:
        return None
    mus = [entry["mu"] for entry in configurations[0]["by_mu"]]
    panels = [(label, i) for label in rows for i in range(len(mus))][:MAX_PANELS]
    figure, axes = _figure(len(panels), min(len(mus), 5) if len(panels) >= len(mus) else len(panels))
    for ax, (label, index) in zip(axes, panels, strict=True):
        points = sorted(rows[label], key=lambda item: item[0])
        xs = [value for value, _ in points]
        plans: dict[int, list[tuple[float, float, float]]] = {}
        for _, configuration in points:
            for plan in configuration["by_mu"][index]["plans"]:
                plans.setdefault(plan["id"], []).append((plan["share"], plan["low"], plan["high"]))
        plans = {pid: pts for pid, pts in plans.items() if len(pts) == len(xs)}
        _share_lines(ax, xs, plans)
        unit = UNITS.get(key.split(".", 1)[1], "")
        ax.set_xlabel(f"{key} ({unit})" if unit else key)
        ax.set_title(f"{label}, μ = {_mu_text(mus[index])}", fontsize=8)
    count = len(rows) * len(mus)
    figure.suptitle(_title(f"plan chosen against {key}", summary, count), fontsize=9)
    return _save(figure, folder / f"share-{key}.png")


def plot_study(
    summary: Mapping[str, Any], records: Mapping[str, Sequence[Mapping[str, Any]]], folder: str | Path
) -> list[Path]:
    """Draw the study's plots into ``folder``.

    :param summary: :func:`~physplan.study.summary.summarise`'s result.
    :param records: each configuration group's run records (for the score distributions).
    :returns: the files written (a plot with nothing to show is not drawn).
    """
    folder = Path(folder)
    written = [_plot_scores(summary, records, folder), _plot_share_mu(summary, folder)]
    for key, _ in summary["study"]["grid"]:
        written.append(_plot_share_grid(summary, key, folder))
    return [path for path in written if path is not None]
