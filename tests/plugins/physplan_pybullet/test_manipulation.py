"""The arm's motion planners (rrtconnect, bitstar) with the pick and place kinds, as the core plays an action out.

The tabletop scenario's first two actions, played out in physics with real
pybullet and OMPL; fixed seeds and budgets.
"""

from __future__ import annotations

from pathlib import Path

import physplan
import pytest
from physplan.actions.requests import motion_request
from physplan.models import ActionStatus, GroundAction, ManipulationProblem, MotionRequest, Scene
from physplan.physics.playout import play_action
from physplan.plugin.manager import get_plugin_manager
from physplan.testing.action_kinds import ActionKindConformance

pytest.importorskip("pybullet")
pytest.importorskip("trimesh")

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("pybullet-cache")


@pytest.fixture(scope="module")
def scenario() -> physplan.Scenario:
    return physplan.load_scenario("tabletop")


def _play(request: MotionRequest, cache: Path, motion: str = "rrtconnect") -> physplan.ActionOutcome:
    manager = get_plugin_manager()
    return play_action(
        manager.component("action", str(request.kind)).create(),
        request,
        physics=manager.component("propagator", "pybullet"),
        motion=manager.component("motion", motion),
        physics_options={"cache_dir": str(cache)},
    )


@pytest.fixture(scope="module")
def picked(scenario: physplan.Scenario, cache: Path) -> tuple[MotionRequest, physplan.ActionOutcome]:
    request = motion_request(scenario, GroundAction(name="pick", args=("blocker", "target")), seed=3)
    return request, _play(request, cache)


@pytest.fixture(scope="module")
def placed(
    scenario: physplan.Scenario, picked: tuple[MotionRequest, physplan.ActionOutcome], cache: Path
) -> tuple[MotionRequest, physplan.ActionOutcome]:
    _, pick = picked
    request = motion_request(
        scenario, GroundAction(name="place", args=("blocker", "pad_a")), pick.end_state, seed=4, held=pick.held
    )
    return request, _play(request, cache)


def test_a_pick_ends_with_the_object_in_the_hand_lifted(
    scenario: physplan.Scenario, picked: tuple[MotionRequest, physplan.ActionOutcome]
) -> None:
    _, outcome = picked
    assert outcome.status is ActionStatus.SOLVED, outcome.message
    assert [g.object for g in outcome.held] == ["blocker"]
    scene = scenario.world
    assert isinstance(scene, Scene)
    z = outcome.end_state[scene.object_offset("blocker") + 2]
    assert z > scene.body("blocker").pose.z + 0.05  # lifted off the target
    assert outcome.propagations > 0
    labels_carry = [a for a in outcome.applications if "blocker" in a.carried]
    assert labels_carry  # the lift carries it
    assert sum(a.lift for a in labels_carry) == pytest.approx(0.1, abs=0.03)


def test_the_terms_are_the_arms_analogues_of_the_papers(picked: tuple[MotionRequest, physplan.ActionOutcome]) -> None:
    request, outcome = picked
    terms = {t.name: t for t in outcome.terms}
    assert set(terms) == {"drive_effort", "lift_power", "joint_work"}
    assert (terms["drive_effort"].quantity, terms["drive_effort"].unit) == ("drive_effort", "N·m·s")
    assert (terms["lift_power"].quantity, terms["lift_power"].unit) == ("object_power", "J/s")
    assert (terms["joint_work"].quantity, terms["joint_work"].unit) == ("joint_work", "J")
    apps = outcome.applications
    effort = sum(sum(t * q for t, q in zip(a.torques, a.joint_travel, strict=True)) * a.duration for a in apps)
    assert terms["drive_effort"].value == pytest.approx(effort)
    assert terms["joint_work"].value == pytest.approx(sum(a.work for a in apps))
    carried = [a for a in apps if "blocker" in a.carried]
    mass = request.world.body("blocker").mass  # type: ignore[union-attr]
    power = mass * 9.81 * sum(a.lift for a in carried) / sum(a.duration for a in carried)
    assert terms["lift_power"].value == pytest.approx(power)
    assert all(len(a.torques) == len(a.joint_travel) == 7 for a in apps)
    assert all(a.force == (0.0, 0.0) for a in apps)


def test_a_place_leaves_the_object_at_rest_on_its_target(
    scenario: physplan.Scenario, placed: tuple[MotionRequest, physplan.ActionOutcome]
) -> None:
    _, outcome = placed
    assert outcome.status is ActionStatus.SOLVED, outcome.message
    assert outcome.held == ()
    scene = scenario.world
    assert isinstance(scene, Scene)
    k = scene.object_offset("blocker")
    pad = scene.body("pad_a").pose
    x, y, z = outcome.end_state[k : k + 3]
    assert abs(x - pad.x) <= 0.05
    assert abs(y - pad.y) <= 0.05
    assert z == pytest.approx(pad.z + 0.01, abs=0.01)
    assert max(abs(v) for v in outcome.end_state[k + 7 : k + 13]) < 0.05


def test_the_trajectory_holds_scene_states_and_joint_targets(
    scenario: physplan.Scenario, placed: tuple[MotionRequest, physplan.ActionOutcome]
) -> None:
    request, outcome = placed
    trajectory = outcome.trajectory
    assert trajectory.states[0] == request.state
    assert len(trajectory.states) == len(trajectory.controls) + 1 == len(trajectory.durations) + 1
    assert all(len(s) == scenario.world.state_size for s in trajectory.states)  # type: ignore[union-attr]
    assert all(len(c) == 9 for c in trajectory.controls)


def test_the_same_request_gives_the_same_outcome(
    picked: tuple[MotionRequest, physplan.ActionOutcome], cache: Path
) -> None:
    request, outcome = picked
    again = _play(request, cache)
    assert again.model_copy(update={"planning_time": 0.0, "physics_time": 0.0}) == outcome.model_copy(
        update={"planning_time": 0.0, "physics_time": 0.0}
    )


def test_bitstar_plays_the_same_kinds(scenario: physplan.Scenario, cache: Path) -> None:
    request = motion_request(scenario, GroundAction(name="pick", args=("blocker", "target")), seed=5)
    assert _play(request, cache, motion="bitstar").status is ActionStatus.SOLVED


def test_a_target_too_heavy_for_the_arm_fails_naming_the_payload(cache: Path) -> None:
    heavy = physplan.load_scenario("tabletop", overrides={"target.mass": 20.0})
    scene = heavy.world
    assert isinstance(scene, Scene)
    state = list(scene.initial_state())
    k = scene.object_offset("blocker")
    pad = scene.body("pad_a").pose
    state[k : k + 3] = [pad.x, pad.y, pad.z + 0.01]  # the blocker already set aside
    request = motion_request(heavy, GroundAction(name="pick", args=("target", "table")), state, seed=3)
    outcome = _play(request, cache)
    assert outcome.status is ActionStatus.TOO_HEAVY
    assert "payload 20 kg" in outcome.message
    assert "rated payload of 3 kg" in outcome.message
    assert all(t.value is None for t in outcome.terms)


@pytest.mark.parametrize("check", ["declaration", "problem", "missing_roles", "play_out"])
def test_pick_passes_the_action_kind_kit_in_space(check: str, scenario: physplan.Scenario, cache: Path) -> None:
    request = motion_request(scenario, GroundAction(name="pick", args=("blocker", "target")), seed=3)
    kit = ActionKindConformance(
        get_plugin_manager().component("action", "pick").create,
        request=request,
        physics_options={"cache_dir": str(cache)},
    )
    kit.run(check)


def test_the_planner_refuses_what_it_cannot_do(scenario: physplan.Scenario, cache: Path) -> None:
    from physplan_pybullet.manipulation import ArmPlanner

    propagator = get_plugin_manager().component("propagator", "pybullet").create(cache_dir=str(cache))
    propagator.reset(scenario.world)
    request = motion_request(scenario, GroundAction(name="place", args=("blocker", "pad_a")), seed=1)
    problem = ManipulationProblem(
        operation="place", object="blocker", surface="pad_a", placement=scenario.world.body("pad_a").placements[0]
    )
    outcome = ArmPlanner().solve(request, problem, propagator)
    assert outcome.status is ActionStatus.INVALID
    assert "does not hold" in outcome.message
    propagator.close()
