"""The knowledge source ``tamp``: a benchmark problem (XML scene, meshes, PDDL) as a scenario in space.

``physplan run SCENE.xml`` finds the PDDL files the benchmark lays out beside
the scene (:func:`~physplan_tamp.problem.find_problems`);
``physplan run SCENE.xml --pddl DOMAIN.pddl --pddl PROBLEM.pddl [--meshes DIR]``
names them. The scenario is :func:`~physplan_tamp.world.scene_scenario`'s.

``.xml`` is also RDF/XML's suffix (the ``owl`` source): this source reads
only files whose root element is the benchmark's ``<problem>``.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path

from physplan.errors import PhysplanError, ScenarioError
from physplan.models import Override, Scenario

from physplan_tamp.problem import find_problems, load_tamp_problem
from physplan_tamp.scene import read_scene
from physplan_tamp.task import is_domain_file
from physplan_tamp.world import scene_scenario

__all__ = ["TampKnowledgeSource", "is_benchmark_scene"]


def is_benchmark_scene(path: Path) -> bool:
    """Whether ``path`` is an XML file whose root element is ``<problem>`` (the benchmark's scenes)."""
    if Path(path).suffix.lower() != ".xml" or not Path(path).is_file():
        return False
    try:
        for _, element in ET.iterparse(path, events=("start",)):
            return bool(element.tag == "problem")
    except (ET.ParseError, OSError):
        return False
    return False


def _pair(path: Path, pddl: Sequence[Path] | None) -> tuple[Path | None, Path]:
    """(domain or None, problem) for the scene ``path``: the files given, or those laid out beside it."""
    if pddl:
        files = [Path(p) for p in pddl]
        if len(files) != 2:
            raise ScenarioError(f"--pddl takes a domain and a problem file, got {len(files)} file(s)", source=str(path))
        for file in files:
            if not file.is_file():
                raise ScenarioError("no such file", source=str(file))
        domains = [f for f in files if is_domain_file(f)]
        if len(domains) != 1:
            raise ScenarioError(
                f"--pddl: expected one domain and one problem file, found {len(domains)} domain(s) in "
                f"{files[0].name}, {files[1].name}",
                source=str(files[0]),
            )
        problem = next(f for f in files if f != domains[0])
        return domains[0], problem
    for root in dict.fromkeys((path.parent, path.parent.parent)):
        for found in find_problems(root):
            if Path(found.xml).resolve() == path.resolve():
                return (Path(found.domain) if found.domain else None), Path(found.problem)
    raise ScenarioError(
        "no PDDL problem beside it (the benchmark's layout); give --pddl DOMAIN.pddl --pddl PROBLEM.pddl",
        source=str(path),
    )


class TampKnowledgeSource:
    """Reads a TAMP benchmark problem into a :class:`~physplan.Scenario` whose world is a :class:`~physplan.Scene`."""

    def can_load(self, path: Path) -> bool:
        """Whether ``path`` is a benchmark scene (an ``.xml`` file with a ``<problem>`` root)."""
        return is_benchmark_scene(Path(path))

    def load(self, path: Path, overrides: Sequence[Override] = ()) -> Scenario:
        """Read the scene ``path`` and the PDDL laid out beside it, with ``overrides`` applied.

        :raises ScenarioError: one line naming the file and the element.
        """
        return self.load_files(path, overrides=overrides)

    def load_files(
        self,
        path: Path,
        *,
        pddl: Sequence[Path] | None = None,
        meshes: Path | None = None,
        overrides: Sequence[Override] = (),
    ) -> Scenario:
        """Read the scene ``path`` with the PDDL domain and problem ``pddl`` (default: beside it) and the meshes
        in ``meshes`` (default: the benchmark's ``*_meshes`` folders).

        :raises ScenarioError: one line naming the file and the element.
        """
        path = Path(path)
        if not path.is_file():
            raise ScenarioError("no such file", source=str(path))
        read_scene(path, meshes)  # the scene's own mistakes first, whatever the PDDL
        domain, problem = _pair(path, pddl)
        loaded = load_tamp_problem(path, problem, domain, mesh_dirs=meshes)
        return scene_scenario(loaded, overrides, scenario_id=path.stem)

    def validate(self, path: Path, overrides: Sequence[Override] = ()) -> list[str]:
        """Every problem of ``path`` as one line (the first one: reading stops at it); empty when clean."""
        try:
            self.load(path, overrides)
        except PhysplanError as exc:
            return [str(exc)]
        return []
