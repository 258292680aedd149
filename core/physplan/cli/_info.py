"""``physplan plugins`` and ``physplan scenarios``: what is installed."""

from __future__ import annotations

import json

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


@cli.command()
@click.option("--json", "as_json", is_flag=True, help="Print JSON instead of a table.")
def plugins(as_json: bool) -> None:
    """List installed plugins, their components and load errors.

    A component that cannot be created on this installation is listed as
    unavailable, with the reason; it is never chosen as a default.
    """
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
