"""``physplan sim``: push the robot of a scenario with a constant force and print where everything ends up.

A by-hand check of a propagator: the same scenario, force and duration should
give nearly the same result in every engine (``--physics pymunk`` vs
``--physics pybullet``).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from typing import Any

import click

from physplan.cli import _terminal, cli
from physplan.cli._options import overrides_option
from physplan.errors import PhysicsError, ScenarioError
from physplan.interrupts import between_propagations
from physplan.knowledge.load import load_scenario
from physplan.models import StepLog, World, planar
from physplan.models.limits import DEFAULT_SUBSTEP
from physplan.plugin.lookup import select
from physplan.work_limits import work_limit

__all__ = ["MAX_SECONDS", "SimulationResult", "simulate"]

MAX_SECONDS = 3600.0
"""The longest push ``physplan sim`` simulates [s]: an hour of simulated time is 36,000 controls."""


@dataclass(frozen=True)
class SimulationResult:
    """The outcome of :func:`simulate`: start and end state vectors and the summed step logs."""

    world: World
    physics: str
    force: tuple[float, float]
    seconds: float
    start: tuple[float, ...]
    state: tuple[float, ...]
    robot_distance: float
    displacements: tuple[float, ...]
    impulses: tuple[float, ...]
    touched_fixed: bool

    def as_dict(self) -> dict[str, Any]:
        """The documented ``sim --json`` form."""
        bodies: dict[str, Any] = {
            self.world.robot.name: dict(zip(("x", "y", "vx", "vy"), self.state[:4], strict=True)),
        }
        for i, body in enumerate(self.world.movable):
            values = self.state[self.world.object_slice(i)]
            bodies[body.name] = dict(zip(("x", "y", "yaw", "vx", "vy", "wz"), values, strict=True))
            bodies[body.name]["displacement"] = self.displacements[i]
            bodies[body.name]["impulse"] = self.impulses[i]
        return {
            "physics": self.physics,
            "force": list(self.force),
            "seconds": self.seconds,
            "state": list(self.state),
            "bodies": bodies,
            "robot_distance": self.robot_distance,
            "touched_fixed": self.touched_fixed,
        }


def simulate(
    world: World,
    physics: str,
    force: tuple[float, float],
    seconds: float,
    *,
    step: float = 0.1,
    options: dict[str, Any] | None = None,
) -> SimulationResult:
    """Apply ``force`` [N] to the robot for ``seconds`` [s] from the world's start state.

    The force is applied in controls of ``step`` seconds (the last one shorter),
    as the motion planner would; their logs are summed.

    :raises PhysicsError: for a non-finite force or a duration that is not positive.
    :raises WorkLimitError: for more physics sub-steps than the documented limit (``sim_substeps``).
    :raises ComponentNotFound: for an unknown propagator name.
    """
    if not (math.isfinite(seconds) and seconds > 0):
        raise PhysicsError(f"--seconds must be a positive number of seconds, got {seconds!r}")
    if seconds > MAX_SECONDS:
        raise PhysicsError(f"--seconds {seconds:g} is more than physplan sim simulates ({MAX_SECONDS:g} s at most)")
    if not (math.isfinite(step) and step > 0):
        raise PhysicsError(f"the control step must be a positive number of seconds, got {step!r}")
    substep = float((options or {}).get("substep", DEFAULT_SUBSTEP))
    if math.isfinite(substep) and substep > 0:
        work_limit("sim_substeps").check(seconds / substep, f"--seconds {seconds:g} with a sub-step of {substep:g} s")
    propagator = select("propagator", physics).create(**(options or {}))
    propagator.reset(world)
    start = tuple(float(v) for v in propagator.get_state())
    distance = 0.0
    displacements = [0.0] * len(world.movable)
    impulses = [0.0] * len(world.movable)
    touched = False
    remaining = seconds
    with between_propagations(propagator) as checked:  # Ctrl-C and SIGTERM wait for the next control
        while remaining > 1e-12:
            duration = min(step, remaining)
            log: StepLog = checked.step(force, duration)
            distance += log.robot_distance
            displacements = [a + b for a, b in zip(displacements, log.displacements, strict=True)]
            impulses = [a + b for a, b in zip(impulses, log.impulses, strict=True)]
            touched = touched or log.touched_fixed
            remaining -= duration
    return SimulationResult(
        world=world,
        physics=physics,
        force=force,
        seconds=seconds,
        start=start,
        state=tuple(float(v) for v in propagator.get_state()),
        robot_distance=distance,
        displacements=tuple(displacements),
        impulses=tuple(impulses),
        touched_fixed=touched,
    )


def _force(_ctx: click.Context, _param: click.Parameter, value: str) -> tuple[float, float]:
    parts = value.split(",")
    try:
        fx, fy = (float(p) for p in parts)
    except ValueError:
        raise click.BadParameter(f"expected FX,FY in newtons (e.g. 20,-5), got {value!r}") from None
    return fx, fy


@cli.command()
@click.argument("scenario")
@click.option("--physics", default=None, help="Propagator (default: pymunk, or $PHYSPLAN_DEFAULT_PROPAGATOR).")
@click.option(
    "--force",
    "force",
    required=True,
    callback=_force,
    metavar="FX,FY",
    help="Planar force on the robot [N], e.g. --force=20,-5 (clipped to the robot's max force).",
)
@click.option(
    "--seconds",
    type=click.FloatRange(min=0.0, min_open=True, max=MAX_SECONDS),
    required=True,
    help=f"How long to apply it [s] (at most {MAX_SECONDS:g}).",
)
@click.option(
    "--substep",
    type=click.FloatRange(min=0.0, min_open=True, max=1.0),
    default=None,
    help="Physics sub-step [s] (default: the engine's, 1/60).",
)
@click.option("--json", "as_json", is_flag=True, help="Print JSON instead of a table.")
@overrides_option
def sim(
    *,
    scenario: str,
    physics: str | None,
    force: tuple[float, float],
    seconds: float,
    substep: float | None,
    as_json: bool,
    overrides: tuple[str, ...],
) -> None:
    """Push the robot of SCENARIO with a constant force and print the resulting state."""
    loaded = load_scenario(scenario, overrides=overrides)
    world = loaded.world
    if world is None:
        raise ScenarioError(
            "has no physical world (task level only); physplan sim needs geometry and masses",
            source=str(loaded.source or scenario),
        )
    world = planar(world, f"{loaded.source}: physplan sim")
    name = select("propagator", physics, needs={"planar"}, purpose="physplan sim").name
    options = {} if substep is None else {"substep": substep}
    result = simulate(world, name, force, seconds, options=options)
    if not all(math.isfinite(v) for v in (*result.state, result.robot_distance, *result.impulses)):
        raise PhysicsError(
            f"the simulation with {name} ended in a non-finite state (it diverged); "
            "the scenario's masses, forces or drag are outside what the engine integrates"
        )
    if as_json:
        _terminal.echo_json(json.dumps(result.as_dict(), indent=2, sort_keys=True, allow_nan=False) + "\n")
        return
    from rich.table import Table

    table = Table(title=f"{scenario}: {force[0]:g},{force[1]:g} N for {seconds:g} s with {name}")
    for column in ("body", "x (m)", "y (m)", "yaw (rad)", "vx (m/s)", "vy (m/s)", "wz (rad/s)", "moved (m)"):
        table.add_column(column, justify="left" if column == "body" else "right")
    s, s0 = result.state, result.start
    table.add_row(
        world.robot.name,
        f"{s[0]:.4f}",
        f"{s[1]:.4f}",
        "-",
        f"{s[2]:.4f}",
        f"{s[3]:.4f}",
        "-",
        f"{result.robot_distance:.4f}",
    )
    for i, body in enumerate(world.movable):
        x, y, yaw, vx, vy, wz = s[world.object_slice(i)]
        o = world.object_offset(i)
        moved = math.hypot(x - s0[o], y - s0[o + 1])
        table.add_row(
            body.name, f"{x:.4f}", f"{y:.4f}", f"{yaw:.4f}", f"{vx:.4f}", f"{vy:.4f}", f"{wz:.4f}", f"{moved:.4f}"
        )
    _terminal.console().print(table)
    _terminal.echo(
        f"robot distance {result.robot_distance:.4f} m; touched a fixed obstacle: "
        f"{'yes' if result.touched_fixed else 'no'}"
    )
