"""A ready-made work cell: the Panda on a table, a cube, a tray, optionally a wall between them.

The scene of the package's tests and ``benchmarks/panda.py``: a 5 cm cube at
(0.5, −0.2) m on a table whose top is at z = 0 (the arm's base is at the
origin), a 20 × 20 cm tray with 5 cm walls centred at (0.45, 0.3) m, and with
``blocker`` a 30 cm high wall between the two that the straight joint-space
path through the tray runs into.
"""

from __future__ import annotations

from pathlib import Path

from physplan_pybullet.arm.arm import PandaArm
from physplan_pybullet.arm.poses import Pose
from physplan_pybullet.arm.scene import BodySpec, Box, Compound, Part, Scene
from physplan_pybullet.arm.tasks import Region
from physplan_pybullet.arm.workcell import Workcell

__all__ = ["TRAY_REGION", "tabletop", "tray"]

TRAY_CENTRE = (0.45, 0.3)
"""Centre of the tray [m]."""
TRAY_REGION = Region((0.36, 0.21, 0.0), (0.54, 0.39, 0.1))
"""The inside of the tray, up to 10 cm: where a placed object must come to rest [m]."""
CUBE_START = Pose((0.5, -0.2, 0.025))
"""The cube's start pose (a 5 cm cube resting on the table)."""


def tray(size: float = 0.2, wall: float = 0.01, height: float = 0.05) -> Compound:
    """An open box: a ``size`` × ``size`` floor ``wall`` thick and four walls ``height`` tall [m];
    its frame is at the centre of the floor's underside."""
    half = size / 2.0
    rise = height - wall
    parts = [Part(Box((size, size, wall)), Pose((0.0, 0.0, wall / 2.0)))]
    for x, y, sx, sy in (
        (-half + wall / 2.0, 0.0, wall, size),
        (half - wall / 2.0, 0.0, wall, size),
        (0.0, -half + wall / 2.0, size - 2.0 * wall, wall),
        (0.0, half - wall / 2.0, size - 2.0 * wall, wall),
    ):
        parts.append(Part(Box((sx, sy, rise)), Pose((x, y, wall + rise / 2.0))))
    return Compound(tuple(parts))


def tabletop(
    cache_dir: Path,
    *,
    cube_mass: float = 0.1,
    cube_size: float = 0.05,
    blocker: bool = False,
    extra: tuple[BodySpec, ...] = (),
    grip_force_limit: float = 100.0,
) -> Workcell:
    """The table scene with the arm at the origin, settled for 0.25 s.

    :param cache_dir: for the arm's URDF copy (and decompositions of ``extra`` meshes).
    :param cube_mass: [kg].
    :param cube_size: edge [m]; the cube rests on the table at (0.5, −0.2) m.
    :param blocker: add the wall between the cube and the tray.
    :param extra: more bodies.
    :param grip_force_limit: the grasp constraint's force limit [N].
    """
    bodies = [
        BodySpec("table", Box((1.0, 1.2, 0.05)), Pose((0.4, 0.0, -0.025))),
        BodySpec("cube", Box((cube_size, cube_size, cube_size)), Pose((0.5, -0.2, cube_size / 2.0)), mass=cube_mass),
        BodySpec("tray", tray(), Pose((TRAY_CENTRE[0], TRAY_CENTRE[1], 0.0))),
    ]
    if blocker:
        bodies.append(BodySpec("wall", Box((0.5, 0.04, 0.3)), Pose((0.5, 0.05, 0.15))))
    scene = Scene([*bodies, *extra], cache_dir=cache_dir)
    arm = PandaArm(scene)
    cell = Workcell(scene, arm, grip_force_limit=grip_force_limit)
    scene.step(60)
    return cell
