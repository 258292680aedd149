"""physplan_tamp: the platform-independent TAMP benchmark format (Lagriffoul et al., RA-L 2018).

Reads a problem's XML scene (bodies, poses, grasp families, stable orientations,
placement regions, attachments, the robot), its ``.obj`` meshes (with trimesh)
and its PDDL domain and problem (with physplan's PDDL reader, after repairing
the published files' defects); maps PDDL objects to bodies; derives the start
state from the scene and says where the PDDL disagrees; decides goal atoms from
end poses. Not registered as a plugin yet: import it.

    from physplan_tamp import bundled_problems, load_tamp_problem
    files = bundled_problems()["blocksworldC"]
    problem = load_tamp_problem(files.xml, files.problem)
    problem.corrections          # what was repaired and corrected, one sentence each
    problem.scenario             # a physplan.Scenario with the scene's start state
    problem.check_goal({"block_a": pose_a, ...})
"""

from __future__ import annotations

from physplan_tamp.contact import (
    BodyGeometry,
    Contact,
    ContactTolerances,
    Velocity,
    body_geometries,
    rests_on,
    scene_poses,
)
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

__all__ = [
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
    "find_problems",
    "load_mesh",
    "load_meshes",
    "load_tamp_problem",
    "load_task",
    "load_trimesh",
    "map_objects",
    "read_scene",
    "rests_on",
    "scene_poses",
    "support_relation",
]
