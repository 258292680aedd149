"""Goal atoms decided from end poses: the start facts hold at the start poses, and moved poses are judged."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from physplan.models import Atom
from physplan_tamp import (
    BenchmarkFiles,
    ContactTolerances,
    TampProblem,
    Velocity,
    check_atom,
    rests_on,
)
from physplan_tamp.facts import support_word


def rz(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


def rx(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])


def at(x: float, y: float, z: float) -> np.ndarray:
    pose = np.eye(4)
    pose[:3, 3] = (x, y, z)
    return pose


def atom(text: str) -> Atom:
    predicate, *args = text.strip("()").split()
    return Atom(predicate=predicate, args=tuple(args))


@pytest.mark.parametrize("name", ["hanoi3", "blocksworldC", "nonmono"])
def test_the_start_facts_hold_at_the_start_poses(
    name: str, bundled: dict[str, BenchmarkFiles], load: Callable[[BenchmarkFiles], TampProblem]
) -> None:
    problem = load(bundled[name])
    poses = problem.start_poses()
    checked = 0
    for fact in problem.start.init:
        if support_word(fact.predicate) is None and fact.predicate not in ("clear", "smaller"):
            continue
        verdict = check_atom(fact, poses, problem.geometry(), problem.mapping)
        assert verdict.holds is True, (fact, verdict.reason)
        checked += 1
    assert checked >= 6


# --- Hanoi ---------------------------------------------------------------------------------------------------


def hanoi_solved(problem: TampProblem) -> dict[str, np.ndarray]:
    """The tower moved to peg3, as the scene builds it on peg1 (0.066 m per disc)."""
    peg3 = problem.scene.object("peg3").pose_array()
    return {f"disc{i}": at(peg3[0, 3], peg3[1, 3], peg3[2, 3] + 0.066 * (3 - i)) for i in (1, 2, 3)}


def test_hanoi_goal_holds_when_the_tower_is_on_peg3(
    bundled: dict[str, BenchmarkFiles], load: Callable[[BenchmarkFiles], TampProblem]
) -> None:
    problem = load(bundled["hanoi3"])
    assert not problem.check_goal({}).satisfied
    verdict = problem.check_goal(hanoi_solved(problem))
    assert verdict.satisfied
    assert verdict.alternative == 0
    assert verdict.alternatives[0][0].reason.startswith("disc3 rests centred on peg3")


def test_a_disc_resting_on_the_table_around_its_peg_is_on_the_peg(
    bundled: dict[str, BenchmarkFiles], load: Callable[[BenchmarkFiles], TampProblem]
) -> None:
    """The peg is shorter than the socket: a placed disc sits on the table, 4.7 mm below the peg's origin."""
    problem = load(bundled["hanoi3"])
    poses = hanoi_solved(problem)
    table_top = problem.scene.object("table").pose[2][3] + problem.mesh("table").bounds_max[2]
    poses["disc3"] = poses["disc3"].copy()
    poses["disc3"][2, 3] = table_top
    verdict = check_atom(atom("(on d3 peg3)"), {**problem.start_poses(), **poses}, problem.geometry(), problem.mapping)
    assert verdict.holds, verdict.reason


@pytest.mark.parametrize(
    ("change", "reason"),
    [
        (lambda p: p @ at(0.03, 0, 0), "disc1 is 30 mm off disc2's centre (tolerance 20 mm)"),
        (lambda p: p @ at(0, 0, 0.05), "disc1's origin is 51 mm above disc2's placement height"),
        (lambda p: p @ at(0, 0, -0.03), "disc1's origin is 29 mm below disc2's placement height"),
        (lambda p: p @ rx(0.3), "disc1 is tilted 17° from a stable orientation"),
    ],
)
def test_a_misplaced_disc_is_not_on(
    change: Callable[[np.ndarray], np.ndarray],
    reason: str,
    bundled: dict[str, BenchmarkFiles],
    load: Callable[[BenchmarkFiles], TampProblem],
) -> None:
    problem = load(bundled["hanoi3"])
    poses = hanoi_solved(problem)
    poses["disc1"] = change(poses["disc1"])
    verdict = problem.check_goal(poses)
    assert not verdict.satisfied
    on_d2 = verdict.alternatives[0][2]
    assert on_d2.atom == atom("(on d1 d2)")
    assert on_d2.holds is False
    assert on_d2.reason.startswith(reason), on_d2.reason


def test_a_moving_disc_is_not_at_rest(
    bundled: dict[str, BenchmarkFiles], load: Callable[[BenchmarkFiles], TampProblem]
) -> None:
    problem = load(bundled["hanoi3"])
    poses = hanoi_solved(problem)
    assert problem.check_goal(poses, velocities={"disc1": Velocity(linear=0.001)}).satisfied
    verdict = problem.check_goal(poses, velocities={"disc1": Velocity(linear=0.2, angular=0.0)})
    assert not verdict.satisfied
    assert verdict.alternatives[0][2].reason == "disc1 is not at rest (0.200 m/s, 0.000 rad/s)"


def test_clear_and_smaller(bundled: dict[str, BenchmarkFiles], load: Callable[[BenchmarkFiles], TampProblem]) -> None:
    problem = load(bundled["hanoi3"])
    geometry, mapping = problem.geometry(), problem.mapping
    start = problem.start_poses()
    assert check_atom(atom("(clear d1)"), start, geometry, mapping).holds
    blocked = check_atom(atom("(clear d2)"), start, geometry, mapping)
    assert blocked.holds is False
    assert blocked.reason == "disc1 rests on disc2"
    assert check_atom(atom("(smaller d3 d1)"), start, geometry, mapping).holds
    assert check_atom(atom("(smaller d1 d3)"), start, geometry, mapping).holds is False


# --- Blocksworld ---------------------------------------------------------------------------------------------


def tower(problem: TampProblem, surface: str, offset: tuple[float, float] = (-0.15, 0.15)) -> dict[str, np.ndarray]:
    """a on ``surface`` (at ``offset`` in its frame), b on a, c on b, 8 cm per block."""
    base = problem.scene.object(surface).pose_array() @ at(*offset, problem.scene.object(surface).regions[0].minimum[2])
    return {name: base @ at(0, 0, 0.08 * i) for i, name in enumerate(("block_a", "block_b", "block_c"))}


@pytest.mark.parametrize(("surface", "alternative"), [("table", 0), ("blue_tray", 1), ("red_tray", 2)])
def test_blocksworld_goal_alternatives(
    surface: str,
    alternative: int,
    bundled: dict[str, BenchmarkFiles],
    load: Callable[[BenchmarkFiles], TampProblem],
) -> None:
    problem = load(bundled["blocksworldC"])
    offset = (-0.34, 0.4) if surface == "table" else (-0.15, 0.15)
    verdict = problem.check_goal(tower(problem, surface, offset))
    assert verdict.satisfied
    assert verdict.alternative == alternative
    assert [c.holds for c in verdict.alternatives[alternative]] == [True, True, True]


def test_a_block_off_its_support_is_not_on(
    bundled: dict[str, BenchmarkFiles], load: Callable[[BenchmarkFiles], TampProblem]
) -> None:
    problem = load(bundled["blocksworldC"])
    poses = tower(problem, "red_tray")
    poses["block_c"] = poses["block_c"] @ at(0.0, 0.03, 0.0)
    verdict = problem.check_goal(poses)
    assert not verdict.satisfied
    assert verdict.alternatives[2][1].reason == "block_c is 30 mm off block_b's centre (tolerance 20 mm)"
    lenient = problem.check_goal(poses, tolerances=ContactTolerances(centre=0.035))
    assert lenient.satisfied  # its centre of mass is still over block_b
    off_tray = tower(problem, "red_tray", (0.05, 0.15))
    reason = problem.check_goal(off_tray).alternatives[2][0].reason
    assert reason == "block_a's origin is 50 mm outside red_tray's placement region"


def test_robot_atoms_are_undecided(
    bundled: dict[str, BenchmarkFiles], load: Callable[[BenchmarkFiles], TampProblem]
) -> None:
    problem = load(bundled["blocksworldC"])
    start = problem.start_poses()
    for text in ("(holding a)", "(arm-empty)"):
        verdict = check_atom(atom(text), start, problem.geometry(), problem.mapping)
        assert verdict.holds is None
    assert check_atom(atom("(on a zz)"), start, problem.geometry(), problem.mapping).holds is None


def test_missing_or_malformed_poses_are_refused(
    bundled: dict[str, BenchmarkFiles], load: Callable[[BenchmarkFiles], TampProblem]
) -> None:
    problem = load(bundled["blocksworldC"])
    with pytest.raises(ValueError, match="no pose for body 'block_b'"):
        check_atom(atom("(on b a)"), {"block_a": np.eye(4)}, problem.geometry(), problem.mapping)
    with pytest.raises(ValueError, match="pose of block_b must be a 4x4 matrix"):
        problem.check_goal({"block_b": np.eye(3)})


# --- the non-monotonic problem -------------------------------------------------------------------------------


def test_nonmono_goal(bundled: dict[str, BenchmarkFiles], load: Callable[[BenchmarkFiles], TampProblem]) -> None:
    problem = load(bundled["nonmono"])
    start = problem.check_goal({})
    assert not start.satisfied
    failing = [c.atom for c in start.alternatives[0] if not c.holds]
    assert failing == [atom(f"(on-surface gs{i} gt{i})") for i in (1, 2, 3)]
    moved = {
        f"stick_green{i}": problem.scene.object(f"target_green{i}").pose_array() @ at(0, 0, 0.001) for i in (1, 2, 3)
    }
    assert problem.check_goal(moved).satisfied


# --- as a family of poses ---------------------------------------------------------------------------------------


@settings(max_examples=50, deadline=None)
@given(
    yaw=st.floats(-math.pi, math.pi),
    turn=st.floats(-math.pi, math.pi),
    shift=st.tuples(st.floats(-2, 2), st.floats(-2, 2), st.floats(-1, 1)),
)
def test_on_holds_for_any_yaw_and_any_placement_of_the_pair(
    bundled: dict[str, BenchmarkFiles],
    load: Callable[[BenchmarkFiles], TampProblem],
    yaw: float,
    turn: float,
    shift: tuple[float, float, float],
) -> None:
    """Turning the top block about the vertical stays stable (its <sop>); moving both together changes nothing."""
    problem = load(bundled["blocksworldC"])
    geometry = problem.geometry()
    move = at(*shift) @ rz(turn)
    below = move @ at(0.5, 0.0, 0.0)
    above = below @ at(0, 0, 0.08) @ rz(yaw)
    contact = rests_on(geometry["block_b"], above, geometry["block_a"], below)
    assert contact.holds, contact.reason
    assert contact.tilt == pytest.approx(0.0, abs=1e-7)


@settings(max_examples=50, deadline=None)
@given(tilt=st.floats(0.12, math.pi / 2), yaw=st.floats(-math.pi, math.pi))
def test_any_tilt_beyond_the_tolerance_is_not_on(
    bundled: dict[str, BenchmarkFiles], load: Callable[[BenchmarkFiles], TampProblem], tilt: float, yaw: float
) -> None:
    problem = load(bundled["blocksworldC"])
    geometry = problem.geometry()
    below = at(0.5, 0.0, 0.0)
    above = below @ at(0, 0, 0.08) @ rz(yaw) @ rx(tilt)
    contact = rests_on(geometry["block_b"], above, geometry["block_a"], below)
    assert not contact.holds
    assert contact.tilt == pytest.approx(tilt, abs=1e-6)
