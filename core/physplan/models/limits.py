"""What the physics engines can integrate: the ranges of a world's numbers, with the reasons.

A value can be a fine number and still break a simulation: a floor drag of
2000 N·s/m on a 10 kg robot flips its velocity every 1/60 s sub-step and the
solver never settles; a maximum force of 10¹⁶ N moves the robot farther in one
sub-step than the world is wide; a mass of 10³⁰⁸ kg needs an infinite force to
slide. :func:`integration_problems` names each such value, its body and the
limit, so ``physplan validate`` refuses the world before any engine sees it,
and every propagator checks the same at ``reset`` with its own sub-step.

The limits, with Δt the physics sub-step (1/60 s by default) and m the body's mass:

- masses between 1 g and 100 t; sizes (box sides, disc radii) between 1 mm and
  10 km; the workspace at most 10 km across;
- gravity in (0, 100] m/s²; floor friction μ in [0, 10];
- the robot's maximum force at most 10⁶ N and at most 10⁴ m/s² of acceleration
  (F/m), so one sub-step adds at most about 170 m/s;
- the floor drag explicit-stable: drag·Δt/m < 1, so a sub-step never reverses
  the robot's velocity;
- an object's friction force μ·m·g at most 10⁶ N.
"""

from __future__ import annotations

from dataclasses import dataclass

from physplan.models.geometry import Box, Disc, Polygon
from physplan.models.world import World

__all__ = ["DEFAULT_SUBSTEP", "LIMITS", "IntegrationProblem", "integration_problems"]

DEFAULT_SUBSTEP = 1.0 / 60.0
"""The bundled engines' default physics sub-step [s], which ``physplan validate`` checks against."""


@dataclass(frozen=True)
class _Limits:
    mass: tuple[float, float] = (1e-3, 1e5)
    size: tuple[float, float] = (1e-3, 1e4)
    workspace: float = 1e4
    gravity: float = 100.0
    force: float = 1e6
    acceleration: float = 1e4
    friction_force: float = 1e6


LIMITS = _Limits()
"""The numbers of the module docs."""


@dataclass(frozen=True)
class IntegrationProblem:
    """One value out of what the engines integrate: where, which property, and why."""

    element: str
    prop: str
    message: str

    def __str__(self) -> str:
        return f"{self.element}: {self.message}"


def _sizes(shape: Box | Disc | Polygon) -> list[tuple[str, float]]:
    if isinstance(shape, Box):
        return [("pp:sizeX", shape.size_x), ("pp:sizeY", shape.size_y)]
    if isinstance(shape, Disc):
        return [("pp:radius", shape.radius)]
    xs = [x for x, _ in shape.points]
    ys = [y for _, y in shape.points]
    return [("pp:points", max(max(xs) - min(xs), max(ys) - min(ys)))]


def integration_problems(world: World, *, substep: float = DEFAULT_SUBSTEP) -> list[IntegrationProblem]:
    """Every value of ``world`` the engines cannot integrate stably with sub-step ``substep`` [s]."""
    problems: list[IntegrationProblem] = []

    def add(element: str, prop: str, message: str) -> None:
        problems.append(IntegrationProblem(element, prop, message))

    low, high = LIMITS.mass
    robot = world.robot
    bodies = [(robot.name, robot.mass, robot.shape), *((b.name, b.mass, b.shape) for b in world.movable)]
    for name, mass, _ in bodies:
        if not low <= mass <= high:
            add(name, "pp:mass", f"mass {mass:g} kg is outside what the engines integrate ({low:g} to {high:g} kg)")
    for name, shape in [(n, s) for n, _, s in bodies] + [(b.name, b.shape) for b in world.fixed]:
        for prop, size in _sizes(shape):
            if not LIMITS.size[0] <= size <= LIMITS.size[1]:
                add(
                    name,
                    prop,
                    f"size {size:g} m is outside what the engines integrate "
                    f"({LIMITS.size[0]:g} to {LIMITS.size[1]:g} m)",
                )
    b = world.bounds
    extent = max(b.x_max - b.x_min, b.y_max - b.y_min)
    if extent > LIMITS.workspace:
        add("workspace", "pp:maxX", f"is {extent:g} m across, more than the engines integrate ({LIMITS.workspace:g} m)")
    if world.gravity > LIMITS.gravity:
        add("workspace", "pp:gravity", f"gravity {world.gravity:g} m/s² is more than {LIMITS.gravity:g} m/s²")
    if robot.max_force > LIMITS.force:
        add(robot.name, "pp:maxForce", f"maximum force {robot.max_force:g} N is more than {LIMITS.force:g} N")
    elif low <= robot.mass and robot.max_force / robot.mass > LIMITS.acceleration:
        add(
            robot.name,
            "pp:maxForce",
            f"maximum force {robot.max_force:g} N gives {robot.max_force / robot.mass:g} m/s² on {robot.mass:g} kg, "
            f"more than the engines integrate ({LIMITS.acceleration:g} m/s²)",
        )
    if robot.drag * substep / robot.mass >= 1.0:
        limit = robot.mass / substep
        add(
            robot.name,
            "pp:drag",
            f"drag {robot.drag:g} N·s/m reverses the robot's velocity within one {substep:.4g} s physics sub-step "
            f"(drag·Δt/m = {robot.drag * substep / robot.mass:.3g}, must stay below 1: at most {limit:.4g} N·s/m "
            f"for {robot.mass:g} kg)",
        )
    for body in world.movable:
        needed = world.sliding_force(body)
        if needed > LIMITS.friction_force:
            add(
                body.name,
                "pp:friction",
                f"floor friction μ·m·g = {needed:.3g} N is more than the engines integrate "
                f"({LIMITS.friction_force:g} N)",
            )
    return problems
