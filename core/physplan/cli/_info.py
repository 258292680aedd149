"""``physplan plugins`` and ``physplan scenarios``: what is installed."""

from __future__ import annotations

import json
from typing import Any

import click
from rich.table import Table

from physplan.cli import _terminal, cli
from physplan.errors import PhysplanError
from physplan.knowledge.load import bundled_scenarios, load_scenario
from physplan.plugin.manager import get_plugin_manager


def _unavailable() -> dict[str, dict[str, dict[str, str]]]:
    """plugin → kind → component name → why it cannot be created on this installation."""
    from physplan.plugin.registry import KINDS

    manager = get_plugin_manager()
    found: dict[str, dict[str, dict[str, str]]] = {}
    for kind in KINDS:
        for component in manager.registry(kind):
            if component.unavailable:
                found.setdefault(component.plugin, {}).setdefault(kind, {})[component.name] = component.unavailable
    return found


def _option_rows() -> list[dict[str, Any]]:
    """Every option of every component, as ``-o STAGE.NAME=VALUE`` sets it."""
    from physplan.models.components import STAGES
    from physplan.plugin.registry import KINDS

    stage_of = {kind: next(stage for stage, of in STAGES.items() if of == kind) for kind in KINDS}
    manager = get_plugin_manager()
    rows = []
    for kind in KINDS:
        for component in sorted(manager.registry(kind), key=lambda c: c.name):
            for option in component.options():
                described = option.as_dict()
                rows.append(
                    {
                        "kind": kind,
                        "component": component.name,
                        "plugin": component.plugin,
                        "option": option.name,
                        "set_with": f"-o {stage_of[kind]}.{option.name}=VALUE",
                        "type": described["type"],
                        "default": described["default"],
                        "description": described["description"],
                    }
                )
    return rows


def _shown(value: Any) -> str:
    return f"{value:g}" if isinstance(value, float) else json.dumps(value) if value is not None else "-"


def _print_options(as_json: bool) -> None:
    rows = _option_rows()
    if as_json:
        _terminal.echo_json(json.dumps(rows, indent=2, sort_keys=True) + "\n")
        return
    table = Table(title="component options (set with -o STAGE.NAME=VALUE, e.g. -o physics.substep=0.01)")
    table.add_column("-o", no_wrap=True)
    table.add_column("component", no_wrap=True)
    for column in ("type", "default", "what"):
        table.add_column(column)
    for row in rows:
        option = row["set_with"].removeprefix("-o ").removesuffix("=VALUE")
        component = f"{row['kind']} {row['component']}"
        table.add_row(option, component, row["type"], _shown(row["default"]), row["description"])
    _terminal.console(width=120).print(table)


@cli.command()
@click.option("--json", "as_json", is_flag=True, help="Print JSON instead of a table.")
@click.option(
    "--options",
    "options",
    is_flag=True,
    help="List every component's own options instead (name, type, default, unit), as -o STAGE.NAME=VALUE sets them.",
)
def plugins(as_json: bool, options: bool) -> None:
    """List installed plugins, their components and load errors.

    A component that cannot be created on this installation is listed as
    unavailable, with the reason; it is never chosen as a default. With
    --options: every component's own options, which run, study, execute and
    sim take as -o STAGE.NAME=VALUE (-o physics.substep=0.01).
    """
    if options:
        _print_options(as_json)
        return
    infos = get_plugin_manager().plugins()
    unavailable = _unavailable()
    if as_json:
        listing = [{**info.as_dict(), "unavailable": unavailable.get(info.name, {})} for info in infos]
        _terminal.echo_json(json.dumps(listing, indent=2, sort_keys=True) + "\n")
        return
    table = Table(title="physplan plugins")
    for column in ("plugin", "distribution", "version", "components", "errors"):
        table.add_column(column)
    for info in infos:
        missing = unavailable.get(info.name, {})
        lines = []
        for kind, names in sorted(info.components.items()):
            working = sorted(n for n in names if n not in missing.get(kind, {}))
            line = f"{kind}: {', '.join(working) or '-'}"
            if missing.get(kind):
                line += f" (unavailable: {', '.join(sorted(missing[kind]))})"
            lines.append(line)
        table.add_row(
            info.name,
            info.distribution,
            info.version,
            _terminal.lines(lines or ["-"]),
            _terminal.lines(info.errors or ["-"]),
        )
    console = _terminal.console()
    console.print(table)
    for plugin, kinds in sorted(unavailable.items()):
        for kind, reasons in sorted(kinds.items()):
            for name, reason in sorted(reasons.items()):
                console.print(
                    f"unavailable: {kind} {name!r} (plugin {plugin!r}): {reason}", highlight=False, soft_wrap=True
                )


def _description(name: str) -> str:
    """The scenario's own one-line description, or why it cannot be read."""
    try:
        return load_scenario(name).description
    except PhysplanError as exc:
        return f"(unreadable: {exc})"


@cli.command()
@click.option("--json", "as_json", is_flag=True, help="Print JSON instead of a table.")
def scenarios(as_json: bool) -> None:
    """List the bundled scenarios with their descriptions."""
    found = bundled_scenarios()
    if as_json:
        listing = {name: {"file": str(path), "description": _description(name)} for name, path in found.items()}
        _terminal.echo_json(json.dumps(listing, indent=2, sort_keys=True) + "\n")
        return
    if not found:
        _terminal.echo("no bundled scenarios")
        return
    table = Table(title="bundled scenarios")
    table.add_column("name")
    table.add_column("description")
    for name in found:
        table.add_row(name, _description(name))
    _terminal.console().print(table)
