"""Model checks of a World that SHACL cannot express: geometry, reachability, consistency."""

from __future__ import annotations

from physplan.models import Box, Region, RegionKind, World
from physplan.models.limits import integration_problems

from physplan_owl.geometry import outline, penetration
from physplan_owl.issues import Issue

__all__ = ["OVERLAP_TOLERANCE", "check_world"]

OVERLAP_TOLERANCE = 1e-6
"""Bodies overlapping by more than this [m] at the start are an error (touching is allowed)."""


def check_world(world: World, *, geometry_only: bool = False) -> list[Issue]:
    """Every problem of ``world``, one :class:`Issue` each.

    :param geometry_only: check bounds and overlaps only (for a partly read world, whose
        missing paths or regions would make reachability checks report false problems).
    """
    issues: list[Issue] = [Issue(p.element, p.message, p.prop) for p in integration_problems(world)]
    bounds = world.bounds
    bodies = [(world.robot.name, "robot", outline(world.robot.shape, world.robot.pose))]
    bodies += [(b.name, "object", outline(b.shape, b.pose)) for b in world.movable]
    walls = [(b.name, outline(b.shape, b.pose)) for b in world.fixed]

    def outside(poly: tuple[tuple[float, float], ...]) -> bool:
        return any(not bounds.contains(x, y, margin=-1e-9) for x, y in poly)

    limits = f"x {bounds.x_min}..{bounds.x_max} m, y {bounds.y_min}..{bounds.y_max} m"
    for name, _, poly in bodies:
        if outside(poly):
            issues.append(Issue(name, f"lies (partly) outside the workspace ({limits})", "pp:x"))
    for name, poly in walls:
        if outside(poly):
            issues.append(Issue(name, f"lies (partly) outside the workspace ({limits})", "pp:x"))
    for region in world.regions:
        if outside(outline(region.shape, region.pose)):
            issues.append(Issue(region.name, f"region lies (partly) outside the workspace ({limits})", "pp:x"))

    for i, (name_a, _, poly_a) in enumerate(bodies):
        for name_b, _, poly_b in bodies[i + 1 :]:
            depth = penetration(poly_a, poly_b)
            if depth > OVERLAP_TOLERANCE:
                issues.append(
                    Issue(
                        name_a,
                        f"overlaps {name_b} by {depth:.3f} m at the start (bodies must not "
                        "touch; leave a few cm of clearance)",
                        "pp:x",
                    )
                )
        for wall, poly_w in walls:
            depth = penetration(poly_a, poly_w)
            if depth > OVERLAP_TOLERANCE:
                issues.append(Issue(name_a, f"overlaps fixed obstacle {wall} by {depth:.3f} m at the start", "pp:x"))

    if geometry_only:
        return issues
    initial = [r for r in world.regions if r.has(RegionKind.INITIAL)]
    goals = [r for r in world.regions if r.has(RegionKind.GOAL)]
    if not initial:
        issues.append(
            Issue("pp:InitialRegion", "the scenario has no initial region (type one region pp:InitialRegion)")
        )
    if not goals:
        issues.append(Issue("pp:GoalRegion", "the scenario has no goal region (type one region pp:GoalRegion)"))
    if initial:
        robot = world.robot
        if not any(r.shape.kind == "box" and _centre_inside(r, robot.pose.x, robot.pose.y) for r in initial):
            issues.append(
                Issue(
                    robot.name,
                    f"starts at ({robot.pose.x}, {robot.pose.y}) m, outside every initial "
                    "region (" + ", ".join(r.name for r in initial) + ")",
                    "pp:x",
                )
            )
        names = {r.name for r in initial}
        if not any(p.source in names for p in world.paths):
            issues.append(
                Issue(
                    initial[0].name,
                    f"no path leaves the initial region (add a pp:Path with pp:fromRegion :{initial[0].name})",
                    "pp:fromRegion",
                )
            )
    for goal in goals:
        if not any(p.target == goal.name for p in world.paths):
            issues.append(
                Issue(
                    goal.name,
                    f"no path reaches the goal region (add a pp:Path with pp:toRegion :{goal.name})",
                    "pp:toRegion",
                )
            )
    diameter = 2 * world.robot.shape.radius
    entered = {p.target for p in world.paths} | {v for p in world.paths for v in p.via}
    for region in world.regions:
        shape = region.shape
        if region.name in entered and shape.kind == "box" and min(shape.size_x, shape.size_y) < diameter:
            issues.append(
                Issue(
                    region.name,
                    f"is {min(shape.size_x, shape.size_y)} m across, narrower than the "
                    f"robot ({diameter} m): the robot cannot enter it",
                    "pp:sizeX",
                )
            )
    for path in world.paths:
        if path.source == path.target:
            issues.append(Issue(path.name, f"path leaves and reaches the same region {path.source}", "pp:toRegion"))
    return issues


def _centre_inside(region: Region, x: float, y: float) -> bool:
    import math

    pose, shape = region.pose, region.shape
    if not isinstance(shape, Box):
        return False
    c, s = math.cos(-pose.yaw), math.sin(-pose.yaw)
    dx, dy = x - pose.x, y - pose.y
    lx, ly = c * dx - s * dy, s * dx + c * dy
    return bool(abs(lx) <= shape.size_x / 2 + 1e-9 and abs(ly) <= shape.size_y / 2 + 1e-9)
