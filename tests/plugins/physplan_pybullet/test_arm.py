"""physplan_pybullet.arm against real pybullet and OMPL: pick and place played out in physics, no mocks.

Fixed seeds and budgets (collision-check counts), never wall-clock limits.
"""

from __future__ import annotations

import math
import re
import subprocess
import sys
import textwrap
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from physplan_pybullet.arm import (
    PANDA_FROM_PR2,
    Attachment,
    BodySpec,
    Box,
    CollisionChecker,
    Compound,
    Cylinder,
    GraspFamily,
    Mesh,
    PandaArm,
    Part,
    PathBudget,
    PathStatus,
    Pose,
    Result,
    Scene,
    Sphere,
    Status,
    Surface,
    Workcell,
    convex_decomposition,
    pick,
    place,
    plan_path,
    quaternion_about,
    top_grasps,
)
from physplan_pybullet.arm.paths import first_collision
from physplan_pybullet.arm.playout import Recorder, settle
from physplan_pybullet.arm.tabletop import TRAY_REGION, tabletop

SEED = 1


@dataclass
class PickPlace:
    """One pick and place of the tabletop cube into the tray, and the world just before the place."""

    cell: Workcell
    pick: Result
    place: Result | None
    before_place: object | None


def _pick_and_place(cache: Path, *, seed: int = SEED, blocker: bool = False, mass: float = 0.1) -> PickPlace:
    cell = tabletop(cache, cube_mass=mass, blocker=blocker)
    picked = pick(cell, "cube", seed=seed)
    if not picked.solved:
        return PickPlace(cell, picked, None, None)
    before = cell.save()
    placed = place(cell, "cube", TRAY_REGION, seed=seed)
    return PickPlace(cell, picked, placed, before)


@pytest.fixture(scope="module")
def cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("panda-cache")


@pytest.fixture(scope="module")
def blocked(cache: Path) -> PickPlace:
    """The cube picked and placed into the tray with a wall in the way."""
    return _pick_and_place(cache, blocker=True)


# -- the whole task -----------------------------------------------------------------


def test_a_light_cube_is_picked_and_placed_upright_inside_the_tray(cache: Path) -> None:
    run = _pick_and_place(cache)
    assert run.pick.status is Status.SOLVED, run.pick.message
    assert run.place is not None
    assert run.place.status is Status.SOLVED, run.place.message
    scene = run.cell.scene
    com = scene.com_pose("cube").position
    assert TRAY_REGION.contains(com)
    tilt = math.acos(min(1.0, run.place.object_pose.rotate((0.0, 0.0, 1.0))[2]))
    assert tilt < math.radians(5)
    linear, angular = scene.velocity("cube")
    assert math.hypot(*linear) < 5e-3
    assert math.hypot(*angular) < 5e-2
    # The arm moved in physics and did work; the cube was lifted, then lowered into the tray.
    assert run.pick.work > 0
    assert run.place.work > 0
    assert run.pick.lift_work == pytest.approx(0.1 * 9.81 * 0.1, rel=0.1)
    assert run.place.lift_work < 0
    for result in (run.pick, run.place):
        trajectory = result.trajectory
        assert trajectory.steps == result.counts.physics_steps > 0
        assert trajectory.q.shape == trajectory.qd.shape == trajectory.tau.shape == (trajectory.steps, 7)
        assert trajectory.tracking_error < 0.05
        assert result.work == pytest.approx(float(np.abs(trajectory.tau * trajectory.qd).sum()) / 240.0)
        assert result.counts.ik_calls >= 3
        assert result.timing.physics > 0


def test_a_tall_cylinder_is_grasped_below_the_palm_at_any_angle(cache: Path) -> None:
    """A 10 cm can: grasped too deep, the palm lands on its top and the arm cannot follow its path."""
    can = BodySpec("can", Cylinder(0.03, 0.1), Pose((0.35, -0.35, 0.05)), mass=0.2)
    cell = tabletop(cache, extra=(can,))
    picked = pick(cell, "can", seed=4)
    assert picked.status is Status.SOLVED, picked.message
    assert picked.grasp is not None
    assert picked.grasp.angle not in (0.0, math.pi / 2, math.pi, 3 * math.pi / 2)  # a continuous family
    placed = place(cell, "can", TRAY_REGION, seed=4)
    assert placed.status is Status.SOLVED, placed.message
    assert TRAY_REGION.contains(cell.scene.com_pose("can").position)


def test_a_cube_is_placed_on_a_surface_within_its_extent(cache: Path) -> None:
    cell = tabletop(cache)
    assert pick(cell, "cube", seed=2).solved
    extent = (0.3, 0.45, -0.45, -0.3)
    result = place(cell, "cube", Surface("table", extent), seed=2)
    assert result.status is Status.SOLVED, result.message
    x, y, z = cell.scene.com_pose("cube").position
    assert extent[0] <= x <= extent[1]
    assert extent[2] <= y <= extent[3]
    assert z == pytest.approx(0.025, abs=2e-3)
    assert cell.scene.contacts("cube", "table")


def test_a_cube_too_heavy_for_the_arm_fails_naming_the_payload_and_the_limit(cache: Path) -> None:
    run = _pick_and_place(cache, mass=20.0)
    result = run.pick
    assert result.status is Status.TOO_HEAVY, result.message
    assert "payload 20 kg" in result.message
    assert "grip's force limit of 100 N" in result.message
    assert "effort limit 87 N·m" in result.message
    # What physics did: the cube came out of the hand during the lift and lies near where it was.
    assert "lift:" in result.message
    assert "slipped" in result.message
    assert run.cell.held is None
    assert result.object_pose.position[2] < 0.05


def test_with_a_grip_that_holds_the_joints_give_way(cache: Path) -> None:
    cell = tabletop(cache, cube_mass=20.0, grip_force_limit=2000.0)
    result = pick(cell, "cube", seed=SEED)
    assert result.status is Status.TOO_HEAVY, result.message
    assert re.search(r"needs .*\d+\.\d N·m at panda_joint2 \(effort limit 87 N·m\)", result.message)
    assert "fell 0.10 rad behind its reference" in result.message
    assert "at its torque limit" in result.message
    # The motors never exceed their limits: the arm sags instead.
    assert np.all(np.abs(result.trajectory.tau) <= np.array(cell.arm.limits.effort) * 1.0001)


def test_a_blocked_transfer_gets_a_path_free_at_one_hundredth_of_a_radian(blocked: PickPlace) -> None:
    assert blocked.pick.solved, blocked.pick.message
    assert blocked.place is not None
    assert blocked.place.status is Status.SOLVED, blocked.place.message
    assert blocked.place.counts.planner_calls >= 1
    path = blocked.place.path
    assert len(path) >= 3
    # Back to the world the transfer was planned in, the cube in the hand.
    cell = blocked.cell
    assert blocked.before_place is not None
    cell.restore(blocked.before_place)  # type: ignore[arg-type]
    held = cell.held
    assert held is not None
    touching = CollisionChecker(cell.arm, margin=0.0, attached=Attachment("cube", held.object_in_tool))
    assert first_collision(touching, [path[0], path[-1]], 0.01) is not None, "the straight line should be blocked"
    assert first_collision(touching, path, 0.01) is None


# -- determinism ----------------------------------------------------------------------

_SUBPROCESS = """
import sys
from pathlib import Path
from physplan_pybullet.arm import pick, place
from physplan_pybullet.arm.tabletop import TRAY_REGION, tabletop
cell = tabletop(Path(sys.argv[1]), blocker=True)
picked = pick(cell, "cube", seed={seed})
placed = place(cell, "cube", TRAY_REGION, seed={seed})
print(repr(picked.work), repr(placed.work), repr(placed.object_pose.position), repr(placed.path))
"""


def test_the_same_seed_gives_the_same_work_and_end_pose(blocked: PickPlace, cache: Path) -> None:
    assert blocked.place is not None
    again = _pick_and_place(cache, blocker=True)
    assert again.place is not None
    assert again.pick.work == blocked.pick.work
    assert again.place.work == blocked.place.work
    assert again.place.object_pose == blocked.place.object_pose
    assert again.place.path == blocked.place.path

    # In the same world, after a snapshot is restored: the place repeats exactly.
    cell = again.cell
    assert again.before_place is not None
    cell.restore(again.before_place)  # type: ignore[arg-type]
    repeated = place(cell, "cube", TRAY_REGION, seed=SEED)
    assert repeated.work == blocked.place.work
    assert repeated.object_pose == blocked.place.object_pose

    # In a fresh process, where OMPL's random generator has another history.
    script = textwrap.dedent(_SUBPROCESS).format(seed=SEED)
    done = subprocess.run([sys.executable, "-c", script, str(cache)], capture_output=True, text=True, check=True)
    line = done.stdout.strip().splitlines()[-1]
    expected = (
        f"{blocked.pick.work!r} {blocked.place.work!r} {blocked.place.object_pose.position!r} {blocked.place.path!r}"
    )
    assert line == expected


def test_a_snapshot_of_the_start_repeats_a_pick_exactly(cache: Path) -> None:
    cell = tabletop(cache)
    start = cell.save()
    first = pick(cell, "cube", seed=3)
    cell.restore(start)
    second = pick(cell, "cube", seed=3)
    fresh = pick(tabletop(cache), "cube", seed=3)
    assert first.solved
    assert first.work == second.work == fresh.work
    assert first.object_pose == second.object_pose == fresh.object_pose


@pytest.mark.parametrize("planner", ["rrtconnect", "bitstar"])
def test_ompl_queries_repeat_after_queries_with_other_seeds(cache: Path, planner: str) -> None:
    cell = tabletop(cache, blocker=True)
    arm = cell.arm
    checker = CollisionChecker(arm)
    snapshot = cell.save()
    down = quaternion_about((1.0, 0.0, 0.0), math.pi)
    rng = np.random.default_rng(0)
    a = arm.inverse_kinematics(Pose((0.5, -0.2, 0.15), down), rng, accept=checker.collision).q
    b = arm.inverse_kinematics(Pose((0.45, 0.3, 0.15), down), rng, accept=checker.collision).q
    assert a is not None
    assert b is not None
    budget = PathBudget(planner_checks=20_000, simplify_checks=500)

    def solve(seed: int) -> tuple[tuple[float, ...], ...]:
        result = plan_path(checker, a, b, arm.limits, np.random.default_rng(seed), planner=planner, budget=budget)
        assert result.status is PathStatus.SOLVED, result.message
        assert result.planner_calls >= 1
        return result.waypoints

    first = solve(11)
    other = solve(12)
    assert solve(11) == first
    assert other != first
    cell.restore(snapshot)


# -- pieces -----------------------------------------------------------------------------


def test_a_pr2_template_becomes_the_panda_tool_frame(cache: Path) -> None:
    """PR2 templates approach along x and close along y; on the Panda's URDF the fingers must do the same."""
    scene = Scene([], cache_dir=cache)
    arm = PandaArm(scene)
    # A top grasp in the PR2 convention: x (approach) pointing down the object's −z.
    template = Pose((0.0, 0.0, 0.02), quaternion_about((0.0, 1.0, 0.0), math.pi / 2.0))
    family = GraspFamily(template, convention="pr2", name="pr2-top")
    grasp = family.grasp(math.radians(30.0))
    object_pose = Pose((0.45, 0.1, 0.05))
    q = arm.inverse_kinematics(grasp.tool_pose(object_pose), np.random.default_rng(0)).q
    assert q is not None
    turned = object_pose @ Pose(orientation=quaternion_about((0.0, 0.0, 1.0), math.radians(30.0))) @ template
    approach, closing = turned.rotate((1.0, 0.0, 0.0)), turned.rotate((0.0, 1.0, 0.0))
    # Approach: from the hand towards the grasp point.
    hand, tool = np.array(arm.hand_pose().position), np.array(arm.tool_pose().position)
    assert np.dot((tool - hand) / np.linalg.norm(tool - hand), approach) > 0.999
    # Closing: the axis along which a finger moves as it opens.
    arm.set_configuration(q, (0.01, 0.01))
    near = np.array(arm.link_pose(arm.fingers[0]).position)
    arm.set_configuration(q, (0.04, 0.04))
    far = np.array(arm.link_pose(arm.fingers[0]).position)
    assert abs(np.dot((far - near) / np.linalg.norm(far - near), closing)) > 0.999
    assert PANDA_FROM_PR2.rotate((0.0, 0.0, 1.0)) == pytest.approx((1.0, 0.0, 0.0), abs=1e-12)
    scene.close()


def test_the_fingers_open_wide_enough_for_80_mm_blocks(cache: Path) -> None:
    scene = Scene([], cache_dir=cache)
    arm = PandaArm(scene)
    assert arm.finger_travel == pytest.approx(0.05)
    assert arm.limits.effort == (87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0)
    families = top_grasps(Box((0.08, 0.08, 0.08)), max_width=2 * 0.046)
    assert {f.name for f in families} == {"top-x", "top-y"}
    scene.close()


def test_ik_solutions_are_checked_and_deterministic(cache: Path) -> None:
    cell = tabletop(cache)
    arm = cell.arm
    checker = CollisionChecker(arm)
    target = Pose((0.5, -0.2, 0.12), quaternion_about((1.0, 0.0, 0.0), math.pi))
    first = arm.inverse_kinematics(target, np.random.default_rng(5), start=arm.home, accept=checker.collision)
    second = arm.inverse_kinematics(target, np.random.default_rng(5), start=arm.home, accept=checker.collision)
    assert first.q is not None
    assert first == second
    assert first.position_error < 1e-3
    assert first.orientation_error < 1e-2
    assert arm.limits.contains(first.q)
    # Under the table: reachable by the solver, refused by the collision check, with the reason.
    below = arm.inverse_kinematics(Pose((0.5, -0.2, -0.02), target.orientation), np.random.default_rng(5))
    assert below.q is not None
    refused = arm.inverse_kinematics(
        Pose((0.5, -0.2, -0.02), target.orientation), np.random.default_rng(5), restarts=2, accept=checker.collision
    )
    assert refused.q is None
    assert "table" in refused.reason


# -- meshes --------------------------------------------------------------------------


def _write_cup(path: Path, *, size: float = 0.16, wall: float = 0.01, height: float = 0.06) -> Path:
    """A concave open box as one triangle mesh: a floor and four walls, each a closed box, touching."""
    half = size / 2.0
    boxes = [
        ((-half, -half, 0.0), (half, half, wall)),
        ((-half, -half, wall), (-half + wall, half, height)),
        ((half - wall, -half, wall), (half, half, height)),
        ((-half + wall, -half, wall), (half - wall, -half + wall, height)),
        ((-half + wall, half - wall, wall), (half - wall, half, height)),
    ]
    faces = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4)]
    faces += [(1, 2, 6), (1, 6, 5), (2, 3, 7), (2, 7, 6), (3, 0, 4), (3, 4, 7)]
    lines = []
    for k, ((x0, y0, z0), (x1, y1, z1)) in enumerate(boxes):
        corners = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0)]
        corners += [(x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
        lines += [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in corners]
        lines += [f"f {a + 8 * k + 1} {b + 8 * k + 1} {c + 8 * k + 1}" for a, b, c in faces]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def _at_rest(scene: Scene) -> bool:
    cell = _cell_without_arm(scene)
    outcome = settle(cell, Recorder(scene.timestep), max_steps=960)
    return outcome.at_rest


def _cell_without_arm(scene: Scene) -> Workcell:
    # settle() holds the arm still; the arm stands far away from the bodies under test.
    arm = PandaArm(scene, Pose((-2.0, 0.0, 0.0)))
    return Workcell(scene, arm)


def test_a_static_concave_mesh_holds_what_falls_into_it(cache: Path, tmp_path: Path) -> None:
    cup = _write_cup(tmp_path / "cup.obj")
    dumbbell = Compound(
        (
            Part(Sphere(0.012), Pose((-0.03, 0.0, 0.0))),
            Part(Sphere(0.012), Pose((0.03, 0.0, 0.0))),
            Part(Cylinder(0.005, 0.06), Pose(orientation=quaternion_about((0.0, 1.0, 0.0), math.pi / 2))),
        )
    )
    scene = Scene(
        [
            BodySpec("floor", Box((1.0, 1.0, 0.02)), Pose((0.0, 0.0, -0.01))),
            BodySpec("cup", Mesh(cup), Pose((0.0, 0.0, 0.0))),
            BodySpec("ball", Sphere(0.02), Pose((0.03, 0.02, 0.15)), mass=0.05),
            BodySpec("dumbbell", dumbbell, Pose((-0.02, -0.03, 0.25)), mass=0.08),
        ],
        cache_dir=cache,
    )
    # The exact triangles, not a hull: the ball lands on the cup's floor (1 cm thick), inside its walls.
    assert _at_rest(scene)
    ball = scene.pose("ball").position
    assert ball[2] == pytest.approx(0.01 + 0.02, abs=2e-3)
    assert max(abs(ball[0]), abs(ball[1])) < 0.07
    dumbbell_z = scene.pose("dumbbell").position[2]
    assert 0.01 < dumbbell_z < 0.06
    assert scene.pose("cup") == Pose((0.0, 0.0, 0.0))
    scene.close()


def test_poses_are_link_frames_even_when_the_centre_of_mass_is_elsewhere(cache: Path) -> None:
    # An L of two boxes standing on the floor: its centre of mass is 3.7 cm off the link frame.
    shape = Compound((Part(Box((0.05, 0.05, 0.05))), Part(Box((0.05, 0.1, 0.05)), Pose((0.05, 0.025, 0.0)))))
    start = Pose((0.2, 0.1, 0.025), quaternion_about((0.0, 0.0, 1.0), 0.4))
    scene = Scene(
        [BodySpec("floor", Box((1.0, 1.0, 0.02)), Pose((0.0, 0.0, -0.01))), BodySpec("l", shape, start, mass=0.3)],
        cache_dir=cache,
    )
    assert scene.pose("l").distance(start)[0] < 1e-9
    offset = scene.com_offset("l").position
    assert offset == pytest.approx((0.05 * 2 / 3, 0.025 * 2 / 3, 0.0))
    assert scene.com_pose("l").position == pytest.approx(start.apply(offset), abs=1e-9)
    assert _at_rest(scene)
    # It rests where it was put (a frame error would have dropped or tipped it).
    moved, turned = scene.pose("l").distance(start)
    assert moved < 2e-3
    assert turned < 1e-2
    scene.close()


@pytest.mark.slow
def test_a_dynamic_concave_mesh_is_decomposed_not_hulled(request: pytest.FixtureRequest, tmp_path: Path) -> None:
    # V-HACD takes many seconds per mesh: the decomposition is kept in pytest's cache between runs.
    # (without the cache plugin, -p no:cacheprovider, a temporary folder: decomposed again)
    store = getattr(request.config, "cache", None)
    cache = Path(store.mkdir("physplan_pybullet.arm")) if store is not None else tmp_path / "cache"
    cache.mkdir(exist_ok=True)
    cup = _write_cup(cache / "cup.obj")
    pieces = convex_decomposition(cup, cache)
    assert convex_decomposition(cup, cache) == pieces  # cached by content hash
    copy = tmp_path / "renamed.obj"
    copy.write_bytes(cup.read_bytes())
    assert convex_decomposition(copy, cache) == pieces
    scene = Scene(
        [
            BodySpec("table", Box((0.6, 0.6, 0.04)), Pose((0.0, 0.0, -0.02))),
            BodySpec("cup", Mesh(cup), Pose((0.0, 0.0, 0.001)), mass=0.3),
            BodySpec("ball", Sphere(0.02), Pose((0.02, -0.01, 0.12)), mass=0.05),
        ],
        cache_dir=cache,
    )
    assert _at_rest(scene)
    # A convex hull would carry the ball on its top at 6 cm + 2 cm; the pieces hold it on the floor.
    ball = scene.pose("ball").position
    assert ball[2] < 0.04
    cup_pose = scene.pose("cup")
    assert cup_pose.position[2] == pytest.approx(0.0, abs=3e-3)
    assert cup_pose.distance(Pose((0.0, 0.0, 0.0)))[1] < math.radians(2)
    scene.close()
