"""A whole benchmark problem: scene, meshes, PDDL, the object mapping and the start state from the scene.

:func:`load_tamp_problem` chains the modules of this package; :func:`find_problems`
pairs the XML and PDDL files of a benchmark folder; :func:`bundled_problems`
lists the problems physplan ships (``physplan.scenarios/tamp``).
"""

from __future__ import annotations

import importlib.resources
import re
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import numpy.typing as npt
from physplan.errors import ScenarioError
from physplan.models import FrozenModel, Scenario
from pydantic import Field

from physplan_tamp.contact import BodyGeometry, ContactTolerances, Velocity, body_geometries, scene_poses
from physplan_tamp.facts import StartState, derive_start_state
from physplan_tamp.goals import GoalCheck, check_goal
from physplan_tamp.mapping import ObjectMapping, map_objects
from physplan_tamp.meshes import MeshInfo, load_meshes
from physplan_tamp.scene import TampScene, read_scene
from physplan_tamp.task import TaskFiles, is_domain_file, load_task

__all__ = ["BenchmarkFiles", "TampProblem", "bundled_problems", "find_problems", "load_tamp_problem"]


class BenchmarkFiles(FrozenModel):
    """The files of one benchmark problem."""

    name: str = Field(description="the XML file's stem (hanoi3, blocksworldC, nonmono)")
    xml: str = Field(description="the scene")
    problem: str = Field(description="the PDDL problem")
    domain: str | None = Field(None, description="the PDDL domain; None: found beside the problem")


class TampProblem(FrozenModel):
    """A benchmark problem read whole; ``scenario`` has the start state derived from the scene."""

    name: str = Field(description="the XML file's stem")
    scene: TampScene = Field(description="the XML scene")
    meshes: tuple[MeshInfo, ...] = Field(description="every mesh file the scene uses, once each, in scene order")
    geometries: tuple[BodyGeometry, ...] = Field(description="each body's contact geometry, in scene order")
    task: TaskFiles = Field(description="the PDDL as read (with the published init), and the repairs made to read it")
    mapping: ObjectMapping = Field(description="PDDL objects → bodies")
    start: StartState = Field(description="the start state derived from the scene and its corrections")
    scenario: Scenario = Field(description="task-level scenario whose init is the scene's start state; goal as given")

    @property
    def corrections(self) -> tuple[str, ...]:
        """Every change made to the published PDDL: repairs to read it, then start facts removed or added."""
        return (*self.task.repairs, *self.start.corrections)

    def geometry(self) -> dict[str, BodyGeometry]:
        """Body name → contact geometry."""
        return {g.name: g for g in self.geometries}

    def mesh(self, body: str) -> MeshInfo:
        """The mesh of ``body``; ``KeyError`` if there is no such body."""
        path = self.scene.object(body).mesh
        return next(m for m in self.meshes if m.path == path)

    def start_poses(self) -> dict[str, npt.NDArray[np.float64]]:
        """Body name → start pose (4×4)."""
        return scene_poses(self.scene)

    def check_goal(
        self,
        poses: Mapping[str, npt.ArrayLike],
        *,
        velocities: Mapping[str, Velocity] | None = None,
        tolerances: ContactTolerances | None = None,
    ) -> GoalCheck:
        """Whether the problem's goal holds with ``poses`` (bodies not given stay at their start pose).

        :raises ValueError: for a malformed pose.
        """
        merged: dict[str, npt.ArrayLike] = {**self.start_poses(), **poses}
        return check_goal(
            self.scenario.problem.goal,
            merged,
            self.geometry(),
            self.mapping,
            velocities=velocities,
            tolerances=tolerances,
        )


def load_tamp_problem(
    xml: str | Path,
    problem: str | Path,
    domain: str | Path | None = None,
    *,
    mesh_dirs: Path | str | Sequence[Path | str] | None = None,
    tolerances: ContactTolerances | None = None,
    require_mapping: bool = True,
) -> TampProblem:
    """Read a benchmark problem: scene, meshes, PDDL, mapping, and the start state from the scene.

    :param xml: the XML scene.
    :param problem: the PDDL problem.
    :param domain: the PDDL domain (default: found beside the problem).
    :param mesh_dirs: folder(s) with the meshes (default: the benchmark's ``*_meshes`` layout).
    :param tolerances: how close a pose must be to a placement to count as resting there.
    :param require_mapping: raise if a PDDL object has no body (else it is listed in ``mapping.unmapped``).
    :raises ScenarioError: one line naming the file and the element, for any bad
        input (see :func:`~physplan_tamp.scene.read_scene`, :func:`~physplan_tamp.meshes.load_meshes`,
        :func:`~physplan_tamp.task.load_task`), or a PDDL object with no body.
    """
    scene = read_scene(xml, mesh_dirs)
    by_body = load_meshes(scene)
    meshes = tuple({m.path: m for m in by_body.values()}.values())
    geometries = body_geometries(scene, by_body)
    task = load_task(problem, domain)
    scenario = task.scenario
    names = [o.name for o in (*scenario.problem.objects, *scenario.domain.constants)]
    mapping = map_objects(names, scene)
    if require_mapping:
        mapping.require_complete(task.problem_file)
    start = derive_start_state(
        scene, geometries, mapping, scenario.domain, scenario.problem, dropped=task.dropped, tolerances=tolerances
    )
    corrected = scenario.model_copy(
        update={
            "problem": scenario.problem.model_copy(update={"init": start.init}),
            "description": f"TAMP benchmark problem {Path(xml).stem}: {Path(xml).name} + {Path(problem).name}, "
            f"start state from the scene",
        }
    )
    return TampProblem(
        name=Path(xml).stem,
        scene=scene,
        meshes=meshes,
        geometries=tuple(geometries[n] for n in scene.names),
        task=task,
        mapping=mapping,
        start=start,
        scenario=corrected,
    )


def _key(stem: str) -> str:
    """A problem file's stem without its ``pb`` word: ``hanoi_pb_3`` → ``hanoi3``, ``nonmono_pb`` → ``nonmono``."""
    return re.sub(r"_?pb(?=_|\d|$)_?", "", stem.lower())


def find_problems(root: str | Path) -> list[BenchmarkFiles]:
    """Every (XML, PDDL problem) pair under ``root``, laid out as the benchmark does.

    In each folder holding PDDL files, each XML beside it or in a ``*_xml``
    folder beside it is paired with the problem file whose stem, without its
    ``pb`` word, is the XML's stem (``hanoi3.xml`` ↔ ``hanoi_pb_3.pddl``), or
    with the folder's only problem file (``clutter.xml`` ↔ ``clutter_pb7.pddl``).
    XML files with no problem file are left out.
    """
    found: list[BenchmarkFiles] = []
    for folder in sorted({p.parent for p in Path(root).rglob("*.pddl")}):
        problems = [p for p in sorted(folder.glob("*.pddl")) if not is_domain_file(p)]
        xmls = sorted([*folder.glob("*.xml"), *folder.glob("*_xml/*.xml")])
        by_key = {_key(p.stem): p for p in problems}
        for xml in xmls:
            match = by_key.get(xml.stem.lower()) or (problems[0] if len(problems) == 1 else None)
            if match is not None:
                found.append(BenchmarkFiles(name=xml.stem, xml=str(xml), problem=str(match)))
    return found


def bundled_problems() -> dict[str, BenchmarkFiles]:
    """Name → files of each benchmark problem physplan ships (Hanoi 3, Blocksworld C, non-monotonic).

    :raises ScenarioError: if the package data is missing (a broken install).
    """
    root = Path(str(importlib.resources.files("physplan.scenarios") / "tamp"))
    if not root.is_dir():
        raise ScenarioError("the bundled TAMP benchmark problems are not installed", source=str(root))
    return {files.name: files for files in find_problems(root)}
