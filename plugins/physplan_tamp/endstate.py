"""Whether a played-out plan reached the benchmark's goal, decided from the scene's end state alone.

A plan's last action leaves the scene in a state vector (the arm's joints,
then each dynamic body's pose and velocity, after physics settled: the place
kinds let it settle before they end). :func:`end_state_goal` reads the
bodies' poses and speeds out of it and decides the goal with
:func:`~physplan_tamp.goals.check_goal`: a disc rests on the right peg or
disc, the tower stands on the tray, by the meshes' geometry and the
benchmark's placement regions, not by the task planner's facts. A body still
moving rests on nothing.

:func:`report_goal` does it for a run's report (``physplan run ... --json``):
the chosen plan's end state, else the plan that got furthest.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt
from physplan.errors import ScenarioError
from physplan.models import ActionStatus, Report, Scene

from physplan_tamp.contact import Velocity
from physplan_tamp.goals import GoalCheck
from physplan_tamp.problem import TampProblem

__all__ = ["end_state_goal", "poses_from_state", "report_goal"]


def _matrix(position: Sequence[float], quaternion: Sequence[float]) -> npt.NDArray[np.float64]:
    x, y, z, w = (float(v) for v in quaternion)
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / norm, y / norm, z / norm, w / norm
    out = np.eye(4)
    out[:3, :3] = (
        (1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)),
        (2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)),
        (2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)),
    )
    out[:3, 3] = [float(v) for v in position]
    return out


def _scenario_names(problem: TampProblem) -> dict[str, str]:
    """XML body name → the scenario's name for it (its PDDL object, else its own), as the scene names them."""
    return {body: problem.mapping.pddl(body) or body for body in problem.scene.names}


def poses_from_state(
    problem: TampProblem, scene: Scene, state: Sequence[float]
) -> tuple[dict[str, npt.NDArray[np.float64]], dict[str, Velocity]]:
    """XML body name → 4×4 pose and → speed, for every dynamic body of ``scene`` in ``state``.

    :raises ScenarioError: when ``state`` is not a state of ``scene``.
    """
    if len(state) != scene.state_size:
        raise ScenarioError(
            f"an end state of {len(state)} values is not a state of this scene ({scene.state_size})",
            source=problem.scene.source,
        )
    poses: dict[str, npt.NDArray[np.float64]] = {}
    speeds: dict[str, Velocity] = {}
    for xml, name in _scenario_names(problem).items():
        body = scene.body(name)
        if not body.movable:
            continue
        k = scene.object_offset(name)
        poses[xml] = _matrix(state[k : k + 3], state[k + 3 : k + 7])
        speeds[xml] = Velocity(
            linear=math.sqrt(sum(float(v) ** 2 for v in state[k + 7 : k + 10])),
            angular=math.sqrt(sum(float(v) ** 2 for v in state[k + 10 : k + 13])),
        )
    return poses, speeds


def end_state_goal(problem: TampProblem, scene: Scene, state: Sequence[float]) -> GoalCheck:
    """Whether the goal of ``problem`` holds in ``state`` of ``scene`` (the scenario's world), by geometry."""
    poses, speeds = poses_from_state(problem, scene, state)
    return problem.check_goal(poses, velocities=speeds)


def report_goal(problem: TampProblem, report: Report) -> tuple[int, GoalCheck] | None:
    """(plan id, the goal's verdict) on the end state of the report's chosen plan, else of the plan whose
    actions got furthest before one failed; None when no plan has an action played out.

    :raises ScenarioError: when the report's world is not the problem's scene.
    """
    scene = report.world
    if not isinstance(scene, Scene):
        raise ScenarioError("the report's world is not a scene in space", source=problem.scene.source)
    evaluations = list(report.evaluations)
    if not evaluations:
        return None
    pick = next((e for e in evaluations if e.plan_id == report.ranking.best), None)
    if pick is None:
        played = [e for e in evaluations if e.outcomes]
        if not played:
            return None
        pick = max(played, key=lambda e: sum(1 for o in e.outcomes if o.status is ActionStatus.SOLVED))
    if not pick.outcomes:
        return None
    return pick.plan_id, end_state_goal(problem, scene, pick.outcomes[-1].end_state)
