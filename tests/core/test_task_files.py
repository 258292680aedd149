"""Task files given apart from a scene (``--pddl DOMAIN --pddl PROBLEM``, ``--meshes DIR``): the core hands them to a
knowledge source that declares ``task-files``, refuses them to one that does not, and records them in the run."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any, ClassVar

import physplan
import pytest
from physplan import Registry, hookimpl
from physplan.errors import ScenarioError
from physplan.models import Domain, Override, Problem, Scenario


class SceneWithTask:
    """A source of ``.scene`` files whose task comes in files of its own."""

    seen: ClassVar[dict[str, Any]] = {}

    def can_load(self, path: Path) -> bool:
        return Path(path).suffix == ".scene"

    def load(self, path: Path, overrides: Sequence[Override] = ()) -> Scenario:
        return self.load_files(path, overrides=overrides)

    def load_files(
        self,
        path: Path,
        *,
        pddl: Sequence[Path] | None = None,
        meshes: Path | None = None,
        overrides: Sequence[Override] = (),
    ) -> Scenario:
        SceneWithTask.seen = {"pddl": tuple(pddl or ()), "meshes": meshes}
        return Scenario(
            id=Path(path).stem,
            source=str(path),
            domain=Domain(name="d"),
            problem=Problem(name="p", domain="d", goal=((),)),
            knowledge="scenes",
        )

    def validate(self, path: Path, overrides: Sequence[Override] = ()) -> list[str]:
        return []


class Plugin:
    @hookimpl
    def physplan_register_knowledge_sources(self, registry: Registry[Any]) -> None:
        registry.add("scenes", SceneWithTask, suffixes={".scene"}, capabilities={"task-files"})


@pytest.fixture
def files(tmp_path: Path) -> tuple[Path, Path, Path]:
    scene, domain, problem = tmp_path / "w.scene", tmp_path / "d.pddl", tmp_path / "p.pddl"
    for path in (scene, domain, problem):
        path.write_text("-")
    return scene, domain, problem


def test_the_task_files_go_to_a_source_that_reads_them(plugin_sandbox: Any, files: tuple[Path, Path, Path]) -> None:
    plugin_sandbox(entry_points=False).register(Plugin(), "scenes")
    scene, domain, problem = files
    physplan.load_scenario(scene, pddl=(domain, problem), meshes=scene.parent)
    assert SceneWithTask.seen == {"pddl": (domain, problem), "meshes": scene.parent}
    physplan.load_scenario(scene)
    assert SceneWithTask.seen == {"pddl": (), "meshes": None}


def test_a_missing_task_file_is_named(plugin_sandbox: Any, files: tuple[Path, Path, Path]) -> None:
    plugin_sandbox(entry_points=False).register(Plugin(), "scenes")
    scene, domain, _ = files
    with pytest.raises(ScenarioError, match=r"gone\.pddl"):
        physplan.load_scenario(scene, pddl=(domain, scene.parent / "gone.pddl"))


def test_a_source_without_task_files_refuses_them_in_one_line(files: tuple[Path, Path, Path]) -> None:
    _, domain, problem = files
    with pytest.raises(
        ScenarioError, match=r"two-rooms\.ttl: .*\(plugin 'owl'\)\) takes no task files \(--pddl .*d\.pddl"
    ):
        physplan.load_scenario("two-rooms", pddl=(domain, problem))


def test_the_run_options_record_the_task_files() -> None:
    options = physplan.RunOptions(pddl=("d.pddl", "p.pddl"), meshes="m")
    assert options.model_dump(mode="json")["pddl"] == ["d.pddl", "p.pddl"]
    with pytest.raises(ValueError, match="a domain and a problem file, got one"):
        physplan.RunOptions(pddl=("d.pddl",))


def test_the_cli_takes_pddl_twice_and_meshes(physplan_cli: Any, files: tuple[Path, Path, Path]) -> None:
    _, domain, _ = files
    result = physplan_cli("run", "two-rooms", "--pddl", str(domain))
    assert result.exit_code == 2
    assert "--pddl takes a domain and a problem file, got one" in result.stderr
    result = physplan_cli("run", "--help")
    assert "--pddl FILE" in result.stdout
    assert "--meshes DIR" in result.stdout
