"""``physplan plugins`` and ``physplan scenarios``: what is installed."""

from __future__ import annotations

import json
from typing import Any

import click
from rich.table import Table

from physplan.cli import _terminal, cli
from physplan.errors import PhysplanError
from physplan.knowledge.load import bundled_scenarios, installed_scenarios, load_scenario
from physplan.plugin.manager import get_plugin_manager


def _unavailable() -> dict[str, dict[str, dict[str, str]]]:
    """plugin → kind → component name → why it cannot be created on this installation."""
    from physplan.models.components import RUN_KINDS as KINDS

    manager = get_plugin_manager()
    found: dict[str, dict[str, dict[str, str]]] = {}
    for kind in KINDS:
        for component in manager.registry(kind):
            if component.unavailable:
                found.setdefault(component.plugin, {}).setdefault(kind, {})[component.name] = component.unavailable
    return found


def _kinds_table() -> Table | None:
    """The installed action kinds: plugin, roles, needs, cost terms, and which components play and price them."""
    from physplan.actions.matching import kind_spec, plays, prices
    from physplan.models import CostSchema

    manager = get_plugin_manager()
    kinds = list(manager.registry("action"))
    if not kinds:
        return None
    schemas: dict[str, CostSchema] = {}
    for cost in manager.registry("cost"):
        try:
            schema = cost.create().schema
        except PhysplanError:
            continue
        if isinstance(schema, CostSchema):
            schemas[cost.name] = schema
    table = Table(title="action kinds")
    for column in ("kind", "plugin", "roles", "needs", "cost terms", "played by", "priced by"):
        table.add_column(column)
    for component in kinds:
        try:
            spec = kind_spec(component.name)
        except PhysplanError as exc:
            table.add_row(component.name, component.plugin, f"(broken: {exc})", "", "", "", "")
            continue
        declared = [(component.name, spec)]
        if spec.in_space is not None and spec.in_space != spec.model_copy(update={"in_space": None}):
            declared.append((f"{component.name} (in space)", spec.in_space))
        for label, each in declared:
            roles = ", ".join(r.name + ("*" if r.repeated else "") + ("" if r.required else "?") for r in each.roles)
            motion = [
                m.name for m in manager.registry("motion") if not m.unavailable and plays(m, component.name, each)
            ]
            priced = [name for name, schema in schemas.items() if prices(schema, each)]
            table.add_row(
                label,
                component.plugin,
                roles,
                ", ".join(each.needs) or "-",
                _terminal.lines([f"{t.name} [{t.unit}] ({t.quantity})" for t in each.terms] or ["-"]),
                f"{each.family}: {', '.join(motion) or 'none installed'}",
                ", ".join(priced) or "none installed",
            )
    table.caption = (
        "roles: * may repeat, ? optional; played by: its motion-problem family and the planners that solve it"
    )
    return table


def _option_rows() -> list[dict[str, Any]]:
    """Every option of every component, as ``-o STAGE.NAME=VALUE`` sets it."""
    from physplan.models.components import RUN_KINDS as KINDS
    from physplan.models.components import STAGES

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
    kinds = _kinds_table()
    if kinds is not None:
        console.print(kinds)
    for plugin, kinds_ in sorted(unavailable.items()):
        for kind, reasons in sorted(kinds_.items()):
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


def _families(as_json: bool) -> None:
    """The installed scenario families with their parameters (``physplan scenarios --families``)."""
    registry = get_plugin_manager().registry("family")
    listing: dict[str, dict[str, Any]] = {
        component.name: {
            "from": f"plugin {component.plugin}",
            "description": component.description,
            "parameters": {o.name: {"default": o.default, "description": o.description} for o in component.options()},
        }
        for component in registry
    }
    if as_json:
        _terminal.echo_json(json.dumps(listing, indent=2, sort_keys=True) + "\n")
        return
    if not listing:
        _terminal.echo("no installed scenario families")
        return
    table = Table(title="scenario families (physplan generate FAMILY --PARAMETER VALUE --seed S --out FILE)")
    for column in ("family", "from", "parameters", "description"):
        table.add_column(column)
    for name, entry in listing.items():
        parameters = "\n".join(
            f"--{p.replace('_', '-')} (default {v['default']}): {v['description']}"
            for p, v in entry["parameters"].items()
        )
        table.add_row(name, entry["from"], parameters, entry["description"])
    _terminal.console().print(table)


@cli.command()
@click.option("--json", "as_json", is_flag=True, help="Print JSON instead of a table.")
@click.option("--families", is_flag=True, help="List the scenario families ('physplan generate') instead.")
def scenarios(as_json: bool, families: bool) -> None:
    """List the scenarios physplan bundles and those installed plugins ship, with their descriptions."""
    if families:
        _families(as_json)
        return
    found = installed_scenarios()
    own = bundled_scenarios()
    registry = get_plugin_manager().registry("scenario")

    def origin(name: str) -> str:
        return "physplan" if name in own else f"plugin {registry.get(name).plugin}"

    if as_json:
        listing = {
            name: {"file": str(path), "description": _description(name), "from": origin(name)}
            for name, path in found.items()
        }
        _terminal.echo_json(json.dumps(listing, indent=2, sort_keys=True) + "\n")
        return
    if not found:
        _terminal.echo("no installed scenarios")
        return
    table = Table(title="scenarios")
    table.add_column("name")
    table.add_column("from")
    table.add_column("description")
    for name in found:
        table.add_row(name, origin(name), _description(name))
    _terminal.console().print(table)
