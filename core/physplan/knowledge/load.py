"""The scenario catalog: bundled scenarios and how a name or path becomes a :class:`~physplan.Scenario`."""

from __future__ import annotations

import importlib.resources
from pathlib import Path
from typing import Any

from physplan.errors import ScenarioError
from physplan.files import check_input
from physplan.knowledge.overrides import OverridesLike, parse_overrides
from physplan.models import Override, Scenario
from physplan.plugin.manager import get_plugin_manager
from physplan.plugin.protocols import KnowledgeSource, TaskFileLoader

__all__ = [
    "bundled_scenarios",
    "installed_scenarios",
    "knowledge_source_for",
    "load_scenario",
    "resolve_scenario",
    "scenario_suffixes",
    "source_load",
    "source_validate",
]


def scenario_suffixes() -> frozenset[str]:
    """Every file suffix an installed knowledge source reads (as the sources declare them)."""
    return frozenset(s for c in get_plugin_manager().registry("knowledge") for s in c.suffixes)


def bundled_scenarios() -> dict[str, Path]:
    """Name → file of every scenario shipped with physplan (the package data ``physplan.scenarios``)."""
    root = importlib.resources.files("physplan.scenarios")
    suffixes = tuple(scenario_suffixes())
    found: dict[str, Path] = {}
    for entry in root.iterdir():
        name = entry.name
        if entry.is_file() and name.lower().endswith(suffixes) and not name.startswith("_"):
            found[name.rsplit(".", 1)[0]] = Path(str(entry))
    return dict(sorted(found.items()))


def installed_scenarios() -> dict[str, Path]:
    """Name → file of every scenario a user can name: physplan's own and those plugins register.

    A plugin's scenario (hook ``physplan_register_scenarios``) that takes the
    name of one of physplan's own is not listed (physplan's keeps its name),
    nor one whose factory fails or whose file is missing.
    """
    from physplan.errors import PhysplanError

    found = bundled_scenarios()
    for component in get_plugin_manager().registry("scenario"):
        if component.name in found or component.unavailable:
            continue
        try:
            path = Path(component.create())
        except PhysplanError:
            continue
        if path.is_file():
            found[component.name] = path
    return dict(sorted(found.items()))


def resolve_scenario(name_or_path: str | Path) -> Path:
    """A bundled name (``two-rooms``) or a path → an existing file.

    :raises ScenarioError: if it is neither.
    """
    text = str(name_or_path)
    path = Path(text)
    if path.exists():
        check_input(path, what="scenario file", max_bytes=None)  # the reader checks the size
        return path
    installed = installed_scenarios()
    if text in installed:
        return installed[text]
    if path.suffix or "/" in text or "\\" in text:
        raise ScenarioError("no such file", source=text)
    names = ", ".join(installed) or "none"
    raise ScenarioError(f"no such file or installed scenario; installed: {names}", source=text)


def knowledge_source_for(path: Path, name: str | None = None) -> tuple[str, KnowledgeSource]:
    """The knowledge source (name, instance) that reads ``path``.

    :param name: force a knowledge source by name.
    :raises ComponentNotFound: for an unknown ``name``.
    :raises ScenarioError: if no installed source reads the file.
    """
    registry = get_plugin_manager().registry("knowledge")
    if name is not None:
        component = registry.get(name)
        return component.name, component.create()
    for component in registry:
        if component.unavailable or (component.suffixes and path.suffix.lower() not in component.suffixes):
            continue
        source = component.create()
        if source.can_load(path):
            return component.name, source
    readers = ", ".join(f"{c.name} ({' '.join(sorted(c.suffixes))})" for c in registry) or "none installed"
    raise ScenarioError(f"no knowledge source reads this kind of file; installed: {readers}", source=str(path))


def _with_overrides(
    name: str, source: KnowledgeSource, method: str, path: Path, overrides: tuple[Override, ...]
) -> Any:
    """``source.method(path)``, handing ``overrides`` over when there are any.

    Only a source that declares the capability ``overrides`` is given any; to
    another, overrides are refused with one line.
    """
    call = getattr(source, method)
    if not overrides:
        return call(path)
    component = get_plugin_manager().registry("knowledge").get(name)
    if not component.supports("overrides"):
        given = " ".join(f"--set {o}" for o in overrides)
        raise ScenarioError(
            f"the knowledge source that reads it ({component.label}) cannot apply overrides ({given})",
            source=str(path),
        )
    return call(path, overrides=overrides)


def _with_task_files(
    name: str,
    source: KnowledgeSource,
    path: Path,
    overrides: tuple[Override, ...],
    *,
    pddl: tuple[str | Path, ...],
    meshes: str | Path | None,
) -> Scenario:
    """``source.load_files(path, pddl=..., meshes=...)``: only a source that declares ``task-files`` reads them."""
    component = get_plugin_manager().registry("knowledge").get(name)
    given = " ".join([*(f"--pddl {p}" for p in pddl), *([f"--meshes {meshes}"] if meshes is not None else [])])
    if not component.supports("task-files"):
        raise ScenarioError(
            f"the knowledge source that reads it ({component.label}) takes no task files ({given})", source=str(path)
        )
    if not isinstance(source, TaskFileLoader):
        from physplan.errors import ComponentError

        raise ComponentError(f"{component.label} declares task-files but has no load_files(path, pddl, meshes)")
    if overrides and not component.supports("overrides"):
        refused: Scenario = _with_overrides(name, source, "load", path, overrides)  # refused there, in one line
        return refused
    for file in pddl:
        check_input(Path(file), what="PDDL file", max_bytes=None)
    return source.load_files(
        path,
        pddl=tuple(Path(p) for p in pddl) or None,
        meshes=None if meshes is None else Path(meshes),
        overrides=overrides,
    )


def source_load(
    name: str,
    source: KnowledgeSource,
    path: Path,
    overrides: OverridesLike | None = None,
    *,
    pddl: tuple[str | Path, ...] = (),
    meshes: str | Path | None = None,
) -> Scenario:
    """``source.load(path, overrides=...)``, the overrides parsed first (``name``: the source's component).

    With ``pddl`` (a domain and a problem file) or ``meshes`` (a folder), the
    source must declare ``task-files``: it reads them with the scene
    (:class:`~physplan.plugin.protocols.TaskFileLoader`).

    :raises ScenarioError: for a malformed override, a source that cannot apply
        overrides or take task files, or whatever the source raises.
    """
    parsed = parse_overrides(overrides, source=str(path))
    scenario: Scenario
    if pddl or meshes is not None:
        scenario = _with_task_files(name, source, path, parsed, pddl=tuple(pddl), meshes=meshes)
    else:
        scenario = _with_overrides(name, source, "load", path, parsed)
    if parsed and scenario.overrides != parsed:
        # The report shows what the scenario was read with, whether or not the source recorded it.
        scenario = scenario.model_copy(update={"overrides": parsed})
    return scenario


def source_validate(
    name: str, source: KnowledgeSource, path: Path, overrides: OverridesLike | None = None
) -> list[str]:
    """``source.validate(path, overrides=...)``: every problem, one line each.

    :raises ScenarioError: for a malformed override or a source that cannot apply overrides.
    """
    parsed = parse_overrides(overrides, source=str(path))
    return list(_with_overrides(name, source, "validate", path, parsed))


def load_scenario(
    name_or_path: str | Path,
    *,
    knowledge: str | None = None,
    overrides: OverridesLike | None = None,
    pddl: tuple[str | Path, str | Path] | tuple[()] = (),
    meshes: str | Path | None = None,
) -> Scenario:
    """Load a bundled scenario by name or any scenario file by path.

    :param name_or_path: ``"two-rooms"`` or a path to a Turtle, RDF/XML, N-Triples file,
        or a TAMP benchmark scene (``.xml``).
    :param knowledge: force the knowledge source (default: the first that reads the file).
    :param overrides: what-if changes applied to the scenario as written, before
        it is checked: ``{"box_c.mass": 1.0}`` or ``["box_c.mass=1.0", "robot.maxForce=60"]``
        (see :mod:`physplan.knowledge.overrides`); the scenario records them.
    :param pddl: the PDDL domain and problem files of a scene file that has its
        task apart (the TAMP benchmark's XML scenes), in either order.
    :param meshes: the folder of the scene's meshes, when not where the source looks.
    :raises ScenarioError: naming the file and the offending element (an unknown
        entity or property, a value that is not a number or out of range included).
    :raises ComponentNotFound: for an unknown knowledge source.
    """
    path = resolve_scenario(name_or_path)
    name, source = knowledge_source_for(path, knowledge)
    return source_load(name, source, path, overrides, pddl=tuple(pddl), meshes=meshes)
