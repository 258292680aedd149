"""``physplan plugins`` and ``physplan scenarios``: what is installed."""

from __future__ import annotations

import json

import click
from rich.console import Console
from rich.table import Table

from physplan.catalog import bundled_scenarios, load_scenario
from physplan.cli import cli
from physplan.errors import PhysplanError
from physplan.plugins import get_plugin_manager


@cli.command()
@click.option("--json", "as_json", is_flag=True, help="Print JSON instead of a table.")
def plugins(as_json: bool) -> None:
    """List installed plugins, their components and load errors."""
    infos = get_plugin_manager().plugins()
    if as_json:
        click.echo(json.dumps([info.as_dict() for info in infos], indent=2, sort_keys=True))
        return
    table = Table(title="physplan plugins")
    for column in ("plugin", "distribution", "version", "components", "errors"):
        table.add_column(column)
    for info in infos:
        components = "\n".join(f"{kind}: {', '.join(sorted(names))}" for kind, names in sorted(info.components.items()))
        table.add_row(info.name, info.distribution, info.version, components or "-", "\n".join(info.errors) or "-")
    Console().print(table)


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
        click.echo(json.dumps(listing, indent=2, sort_keys=True))
        return
    if not found:
        click.echo("no bundled scenarios")
        return
    table = Table(title="bundled scenarios")
    table.add_column("name")
    table.add_column("description")
    for name in found:
        table.add_row(name, _description(name))
    Console().print(table)
