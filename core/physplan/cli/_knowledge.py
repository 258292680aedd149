"""``physplan validate``, ``physplan show`` and ``physplan export-pddl``: the scenario as physplan reads it."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import click
from rich.console import Console
from rich.table import Table

from physplan.cli import _terminal, cli
from physplan.cli._options import overrides_option
from physplan.cli._terminal import styled
from physplan.files import check_outputs
from physplan.knowledge.load import knowledge_source_for, load_scenario, resolve_scenario, source_validate
from physplan.knowledge.pddl_export import write_pddl
from physplan.models import ActionSchema, Scenario, World
from physplan.planning.plans import plan_all

__all__ = ["scenario_summary"]


def _action_summary(action: ActionSchema) -> dict[str, Any]:
    return {
        "name": action.name,
        "kind": action.kind,
        "parameters": [{"name": p.name, "type": p.type} for p in action.parameters],
        "roles": {b.role: b.parameter for b in action.roles},
        "preconditions": [str(a) for a in action.preconditions],
        "negative_preconditions": [str(a) for a in action.negative_preconditions],
        "add": [str(a) for a in action.add],
        "delete": [str(a) for a in action.delete],
    }


def _world_summary(world: World) -> dict[str, Any]:
    def body(model: Any) -> dict[str, Any]:
        data: dict[str, Any] = model.model_dump(mode="json")
        return data

    return {
        "bounds": world.bounds.model_dump(mode="json"),
        "gravity": world.gravity,
        "robot": body(world.robot),
        "fixed": [body(b) for b in world.fixed],
        "movable": [dict(body(b), sliding_force=round(world.sliding_force(b), 6)) for b in world.movable],
    }


def scenario_summary(scenario: Scenario) -> dict[str, Any]:
    """The JSON form of ``physplan show --json``: objects, regions, paths, initial facts, goal alternatives,
    predicates and action schemas (stable keys; units: metres, radians, kilograms, newtons)."""
    problem, domain, world = scenario.problem, scenario.domain, scenario.world
    summary: dict[str, Any] = {
        "scenario": scenario.id,
        "source": scenario.source,
        "knowledge": scenario.knowledge,
        "description": scenario.description,
        "overrides": {o.key: o.value for o in scenario.overrides},
        "domain": domain.name,
        "objects": [{"name": o.name, "type": o.type} for o in problem.objects],
        "regions": [],
        "paths": [],
        "init": [str(a) for a in problem.init],
        "goal": [[str(a) for a in alternative] for alternative in problem.goal],
        "predicates": [{"name": p.name, "types": list(p.types)} for p in domain.predicates],
        "actions": [_action_summary(a) for a in domain.actions],
        "world": None,
    }
    if world is not None and not isinstance(world, World):
        summary["world"] = world.model_dump(mode="json")  # a scene in space: its model as it is
    elif world is not None:
        summary["regions"] = [
            {
                "name": r.name,
                "kinds": [k.value for k in r.kinds],
                "owner": r.owner,
                "pose": r.pose.model_dump(mode="json"),
                "shape": r.shape.model_dump(mode="json"),
            }
            for r in world.regions
        ]
        summary["paths"] = [{"name": p.name, "from": p.source, "to": p.target, "via": list(p.via)} for p in world.paths]
        summary["world"] = _world_summary(world)
    return summary


def _print_summary(summary: dict[str, Any], console: Console) -> None:
    header = styled((summary["scenario"], "bold"), f"  ({summary['source']}, read by {summary['knowledge']})")
    console.print(header, soft_wrap=True)  # a long path stays one line
    if summary["description"]:
        console.print(summary["description"])
    if summary["overrides"]:
        given = ", ".join(f"{key} = {value}" for key, value in summary["overrides"].items())
        console.print(f"what if: {given} (--set)")
    by_type: dict[str, list[str]] = {}
    for obj in summary["objects"]:
        by_type.setdefault(obj["type"], []).append(obj["name"])
    console.print()
    console.print(styled(("objects", "bold")))
    for kind, names in by_type.items():
        console.print(f"  {kind}: {' '.join(names)}")
    world = summary["world"]
    if world is not None and world.get("kind") == "scene":
        _print_scene(world, console)
    elif world is not None:
        robot = world["robot"]
        console.print()
        console.print(
            styled(
                ("robot", "bold"),
                f" {robot['name']}: disc r={robot['shape']['radius']} m at "
                f"({robot['pose']['x']}, {robot['pose']['y']}) m, {robot['mass']} kg,",
            )
        )
        console.print(f"      max force {robot['max_force']} N, drag {robot['drag']} N·s/m")
        for wall in world["fixed"]:
            shape = wall["shape"]
            box = shape["kind"] == "box"
            size = f"{shape['size_x']} × {shape['size_y']} m" if box else f"r {shape.get('radius')} m"
            console.print(
                styled(("fixed", "bold"), f" {wall['name']}: {size} at ({wall['pose']['x']}, {wall['pose']['y']}) m")
            )
        table = Table(title="movable objects", title_justify="left")
        for column in ("name", "x, y [m]", "size [m]", "mass [kg]", "μ", "μ·m·g [N]"):
            table.add_column(column)
        for b in world["movable"]:
            shape = b["shape"]
            size = f"{shape['size_x']} × {shape['size_y']}" if shape["kind"] == "box" else f"r {shape.get('radius')}"
            table.add_row(
                b["name"],
                f"{b['pose']['x']}, {b['pose']['y']}",
                size,
                str(b["mass"]),
                str(b["friction"]),
                f"{b['sliding_force']:.1f}",
            )
        console.print(table)
        regions = Table(title="regions", title_justify="left")
        for column in ("name", "kinds", "centre [m]", "size [m]", "owner"):
            regions.add_column(column)
        for r in summary["regions"]:
            regions.add_row(
                r["name"],
                ", ".join(r["kinds"]),
                f"{r['pose']['x']}, {r['pose']['y']}",
                f"{r['shape'].get('size_x')} × {r['shape'].get('size_y')}",
                r["owner"] or "",
            )
        console.print(regions)
        paths = Table(title="paths", title_justify="left")
        for column in ("name", "from", "to", "via"):
            paths.add_column(column)
        for p in summary["paths"]:
            paths.add_row(p["name"], p["from"], p["to"], ", ".join(p["via"]))
        console.print(paths)
    console.print()
    console.print(styled(("initial facts", "bold")))
    for fact in summary["init"]:
        console.print(f"  {fact}")
    console.print()
    console.print(styled(("goal alternatives", "bold"), " (any one)"))
    for alternative in summary["goal"]:
        console.print("  " + (" ∧ ".join(alternative) or "(true)"))
    console.print()
    console.print(styled(("action schemas", "bold"), f" (domain {summary['domain']})"))
    for action in summary["actions"]:
        params = " ".join(f"{p['name']} - {p['type']}" for p in action["parameters"])
        console.print(f"  ({action['name']} {params})")
        console.print(f"      kind: {action['kind'] or 'none'}")
        if action["roles"]:
            roles = " ".join(f"{role}={param}" for role, param in action["roles"].items())
            console.print(f"      roles: {roles}")
        pre = action["preconditions"] + [f"(not {a})" for a in action["negative_preconditions"]]
        console.print(f"      pre: {' '.join(pre) or '-'}")
        console.print(f"      add: {' '.join(action['add']) or '-'}")
        console.print(f"      del: {' '.join(action['delete']) or '-'}")


def _print_scene(world: dict[str, Any], console: Console) -> None:
    """A scene in space: the arm (where its base stands, and why), the bodies, the areas."""
    arm = world["robot"]
    base = arm["base"]
    console.print()
    console.print(
        styled(
            ("arm", "bold"),
            f" {arm['name']} ({arm['urdf']}): base at ({base['x']:.3f}, {base['y']:.3f}, "
            f"{base['z']:.3f}) m; grip {arm['gripper']['max_force']} N, payload {arm['payload']} kg",
        )
    )
    if arm.get("base_source"):
        console.print(f"      base pose {arm['base_source']}")
    table = Table(title="bodies", title_justify="left")
    for column in ("name", "shape", "x, y, z [m]", "mass [kg]", "grasps", "placements"):
        table.add_column(column)
    for b in world["bodies"]:
        shape = b["shape"]
        kind = shape["kind"]
        if kind == "mesh":
            kind = f"mesh {Path(shape['file']).name}" + (" (convex)" if shape.get("convex") else "")
        pose = b["pose"]
        table.add_row(
            b["name"],
            kind,
            f"{pose['x']:.3f}, {pose['y']:.3f}, {pose['z']:.3f}",
            f"{b['mass']:.3g}" if b["mass"] else "static",
            ", ".join(g["name"] for g in b["grasps"]),
            ", ".join(p["name"] for p in b["placements"]),
        )
    console.print(table)
    for area in world["areas"]:
        console.print(styled(("area", "bold"), f" {area['name']}: {area['lower']} .. {area['upper']} m"))


_KNOWLEDGE = click.option(
    "--knowledge", default=None, metavar="NAME", help="Knowledge source to read the file with (default: by file type)."
)


@cli.command()
@click.argument("scenario")
@_KNOWLEDGE
@overrides_option
@click.pass_context
def validate(ctx: click.Context, scenario: str, knowledge: str | None, overrides: tuple[str, ...]) -> None:
    """Check SCENARIO (a bundled name or a file) and list every problem, one per line.

    Exit status 0 when it is clean, 2 otherwise.
    """
    path = resolve_scenario(scenario)
    name, source = knowledge_source_for(path, knowledge)
    problems = source_validate(name, source, path, overrides)
    if not problems:
        problems = _task_problems(load_scenario(path, knowledge=knowledge, overrides=overrides))
    if problems:
        for line in problems:
            _terminal.echo(" ".join(line.splitlines()))
        _terminal.echo(f"physplan: {len(problems)} problem{'s' if len(problems) != 1 else ''} in {path}", err=True)
        ctx.exit(2)
    _terminal.echo(f"{path}: ok")


def _task_problems(scenario: Scenario) -> list[str]:
    """A physical scenario whose goal no task plan reaches is not clean, whatever its geometry says.

    The default task planner is asked for one plan (classic mode); a task-level
    (PDDL) problem is not planned here, since that may be as hard as solving it.
    """
    if scenario.world is None:
        return []
    found = plan_all(scenario, mode="shortest")
    if found.plans:
        return []
    return [f"{scenario.source}: goal: no task plan reaches any goal alternative (task planner {found.planner})"]


@cli.command()
@click.argument("scenario")
@click.option("--json", "as_json", is_flag=True, help="Print JSON instead of text.")
@_KNOWLEDGE
@overrides_option
def show(scenario: str, as_json: bool, knowledge: str | None, overrides: tuple[str, ...]) -> None:
    """Show SCENARIO as physplan understood it: objects, regions, paths, initial facts, goals, actions."""
    summary = scenario_summary(load_scenario(scenario, knowledge=knowledge, overrides=overrides))
    if as_json:
        _terminal.echo_json(json.dumps(summary, indent=2, ensure_ascii=False) + "\n")
        return
    _print_summary(summary, _terminal.console())


@cli.command("export-pddl")
@click.argument("scenario")
@click.argument("directory", type=click.Path(file_okay=False, path_type=Path))
@click.option("--force", is_flag=True, help="Overwrite existing domain.pddl / problem.pddl.")
@_KNOWLEDGE
def export_pddl(scenario: str, directory: Path, force: bool, knowledge: str | None) -> None:
    """Write SCENARIO's task level as DIRECTORY/domain.pddl and DIRECTORY/problem.pddl.

    Goal alternatives become an (or ...). Existing files are kept unless --force.
    """
    if directory.is_dir():  # before the scenario is read: a file there that cannot be written costs nothing
        targets = [(directory / "domain.pddl", "PDDL domain"), (directory / "problem.pddl", "PDDL problem")]
        check_outputs(targets, inputs=[scenario])
    loaded = load_scenario(scenario, knowledge=knowledge)
    written = write_pddl(loaded.domain, loaded.problem, directory, force=force)
    for target in written:
        _terminal.echo(str(target))
