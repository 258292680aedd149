"""physplan plugin 'tamp' (bundled): the platform-independent TAMP benchmark format (Lagriffoul et al., RA-L 2018).

Registers the knowledge source ``tamp`` (``physplan run SCENE.xml [--pddl
DOMAIN.pddl --pddl PROBLEM.pddl] [--meshes DIR]``: a scenario in space with the
Franka Panda, :mod:`physplan_tamp.source`) and the scenario ``tabletop`` (a
cube blocked by another, to be put in a tray; in the benchmark's format).

The package reads a problem's XML scene (bodies, poses, grasp families, stable
orientations, placement regions, attachments, the robot), its ``.obj`` meshes
(with trimesh) and its PDDL domain and problem (with physplan's PDDL reader,
after repairing the published files' defects); maps PDDL objects to bodies;
derives the start state from the scene and says where the PDDL disagrees;
decides goal atoms from end poses. As a library:

    from physplan_tamp import bundled_problems, load_tamp_problem
    files = bundled_problems()["blocksworldC"]
    problem = load_tamp_problem(files.xml, files.problem)
    problem.corrections          # what was repaired and corrected, one sentence each
    problem.scenario             # a physplan.Scenario with the scene's start state
    problem.check_goal({"block_a": pose_a, ...})
    report_goal(problem, report)  # the goal on a run's end state, by geometry
"""

from __future__ import annotations

import importlib
import importlib.resources
import importlib.util
from pathlib import Path
from typing import TYPE_CHECKING, Any

from physplan import Registry, hookimpl
from physplan.plugin.protocols import KnowledgeSource

if TYPE_CHECKING:
    from physplan_tamp.contact import (
        BodyGeometry,
        Contact,
        ContactTolerances,
        Velocity,
        body_geometries,
        rests_on,
        scene_poses,
    )
    from physplan_tamp.endstate import end_state_goal, poses_from_state, report_goal
    from physplan_tamp.facts import StartState, Support, derive_start_state, support_relation
    from physplan_tamp.goals import AtomCheck, GoalCheck, check_atom, check_goal
    from physplan_tamp.mapping import MappedObject, MatchRule, ObjectMapping, map_objects
    from physplan_tamp.meshes import MeshInfo, load_mesh, load_meshes, load_trimesh
    from physplan_tamp.problem import BenchmarkFiles, TampProblem, bundled_problems, find_problems, load_tamp_problem
    from physplan_tamp.scene import (
        GraspFamily,
        GraspType,
        JointGroup,
        PlacementRegion,
        RobotSpec,
        SceneObject,
        StableOrientation,
        TampScene,
        read_scene,
    )
    from physplan_tamp.task import DroppedFact, TaskFiles, load_task

_LIBRARY = {
    "AtomCheck": "physplan_tamp.goals",
    "BenchmarkFiles": "physplan_tamp.problem",
    "BodyGeometry": "physplan_tamp.contact",
    "Contact": "physplan_tamp.contact",
    "ContactTolerances": "physplan_tamp.contact",
    "DroppedFact": "physplan_tamp.task",
    "GoalCheck": "physplan_tamp.goals",
    "GraspFamily": "physplan_tamp.scene",
    "GraspType": "physplan_tamp.scene",
    "JointGroup": "physplan_tamp.scene",
    "MappedObject": "physplan_tamp.mapping",
    "MatchRule": "physplan_tamp.mapping",
    "MeshInfo": "physplan_tamp.meshes",
    "ObjectMapping": "physplan_tamp.mapping",
    "PlacementRegion": "physplan_tamp.scene",
    "RobotSpec": "physplan_tamp.scene",
    "SceneObject": "physplan_tamp.scene",
    "StableOrientation": "physplan_tamp.scene",
    "StartState": "physplan_tamp.facts",
    "Support": "physplan_tamp.facts",
    "TampProblem": "physplan_tamp.problem",
    "TampScene": "physplan_tamp.scene",
    "TaskFiles": "physplan_tamp.task",
    "Velocity": "physplan_tamp.contact",
    "body_geometries": "physplan_tamp.contact",
    "bundled_problems": "physplan_tamp.problem",
    "check_atom": "physplan_tamp.goals",
    "check_goal": "physplan_tamp.goals",
    "derive_start_state": "physplan_tamp.facts",
    "end_state_goal": "physplan_tamp.endstate",
    "find_problems": "physplan_tamp.problem",
    "load_mesh": "physplan_tamp.meshes",
    "load_meshes": "physplan_tamp.meshes",
    "load_tamp_problem": "physplan_tamp.problem",
    "load_task": "physplan_tamp.task",
    "load_trimesh": "physplan_tamp.meshes",
    "map_objects": "physplan_tamp.mapping",
    "poses_from_state": "physplan_tamp.endstate",
    "read_scene": "physplan_tamp.scene",
    "report_goal": "physplan_tamp.endstate",
    "rests_on": "physplan_tamp.contact",
    "scene_poses": "physplan_tamp.contact",
    "support_relation": "physplan_tamp.facts",
}
"""The package's library names and their modules, imported on first use (trimesh loads with them)."""

__all__ = [
    "TABLETOP",
    "AtomCheck",
    "BenchmarkFiles",
    "BodyGeometry",
    "Contact",
    "ContactTolerances",
    "DroppedFact",
    "GoalCheck",
    "GraspFamily",
    "GraspType",
    "JointGroup",
    "MappedObject",
    "MatchRule",
    "MeshInfo",
    "ObjectMapping",
    "PlacementRegion",
    "RobotSpec",
    "SceneObject",
    "StableOrientation",
    "StartState",
    "Support",
    "TampProblem",
    "TampScene",
    "TaskFiles",
    "Velocity",
    "body_geometries",
    "bundled_problems",
    "check_atom",
    "check_goal",
    "derive_start_state",
    "end_state_goal",
    "find_problems",
    "load_mesh",
    "load_meshes",
    "load_tamp_problem",
    "load_task",
    "load_trimesh",
    "map_objects",
    "physplan_register_knowledge_sources",
    "physplan_register_scenarios",
    "poses_from_state",
    "read_scene",
    "report_goal",
    "rests_on",
    "scene_poses",
    "support_relation",
]


TABLETOP = "tabletop/tabletop.xml"
"""The ``tabletop`` scenario's scene, inside the package data ``physplan.scenarios``."""


def _source() -> KnowledgeSource:
    from physplan_tamp.source import TampKnowledgeSource

    return TampKnowledgeSource()


def _tabletop() -> Path:
    return Path(str(importlib.resources.files("physplan.scenarios") / TABLETOP))


def __getattr__(name: str) -> Any:
    module = _LIBRARY.get(name)
    if module is None:
        raise AttributeError(f"module 'physplan_tamp' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


@hookimpl
def physplan_register_knowledge_sources(registry: Registry[KnowledgeSource]) -> None:
    """Register the knowledge source ``tamp``."""
    registry.add(
        "tamp",
        _source,
        description="TAMP benchmark problems (Lagriffoul et al. 2018): XML scene, .obj meshes, PDDL; "
        "a scene in space with the Franka Panda",
        suffixes={".xml"},
        capabilities={"overrides", "task-files"},
        unavailable="" if importlib.util.find_spec("trimesh") else "needs trimesh: pip install 'physplan[tamp]'",
    )


@hookimpl
def physplan_register_scenarios(registry: Registry[Any]) -> None:
    """Register the scenario ``tabletop``."""
    registry.add("tabletop", _tabletop, description="the Panda moves a blocking cube aside, then puts a cube in a tray")
