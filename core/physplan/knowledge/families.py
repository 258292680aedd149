"""Scenario families: worlds generated from parameters and a seed (component kind ``family``).

``physplan.generate_scenario("corridors", seed=1, rooms=3, corridors=8)`` is the
text of one scenario file of the ``corridors`` family; :func:`write_scenario`
writes it and checks that the installed knowledge source reads it without a
problem (a family that writes an invalid file is a broken component, not bad
input). ``physplan generate`` and ``physplan scenarios --families`` are the
command-line faces.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pydantic

from physplan.errors import ComponentError, PlanningError
from physplan.files import write_atomically
from physplan.knowledge.load import knowledge_source_for, source_validate
from physplan.plugin.lookup import select
from physplan.plugin.protocols import ScenarioFamily
from physplan.plugin.registry import Component

__all__ = ["family_parameters", "generate_scenario", "scenario_family", "write_scenario"]


def scenario_family(name: str, **parameters: Any) -> tuple[Component[ScenarioFamily], ScenarioFamily]:
    """The installed family ``name`` built with ``parameters`` (validated against its options model).

    :raises ComponentNotFound: for an unknown family, listing the installed ones.
    :raises PluginError: for an unknown parameter or a value out of range, in one line naming the family.
    """
    component = select("family", name)
    model = component.options_model
    if model is not None:
        try:
            model.model_validate(parameters)
        except pydantic.ValidationError as exc:
            raise PlanningError(f"{component.label}: {_parameter_problem(exc, parameters)}") from None
    return component, component.create(**parameters)


def _parameter_problem(exc: pydantic.ValidationError, given: dict[str, Any]) -> str:
    """The first problem of a family's parameters, naming them as ``physplan generate`` takes them."""
    first = exc.errors()[0]
    names = [str(part) for part in first["loc"] if isinstance(part, str)]
    message = str(first["msg"]).removeprefix("Value error, ")
    if first["type"] == "extra_forbidden":
        return f"no parameter --{names[0].replace('_', '-')}" if names else message
    if names:
        return f"parameter --{names[0].replace('_', '-')}: {message} (got {first.get('input')!r})"
    shown = " ".join(f"--{key.replace('_', '-')} {value!r}" for key, value in given.items()) or "the defaults"
    return f"{message} (got {shown})"


def family_parameters(name: str) -> dict[str, tuple[Any, str]]:
    """Parameter → (default, description) of the installed family ``name``."""
    component = select("family", name)
    return {option.name: (option.default, option.description) for option in component.options()}


def generate_scenario(name: str, seed: int = 1, **parameters: Any) -> str:
    """The text of the scenario file that family ``name`` writes for ``parameters`` and ``seed``.

    A pure function of the three: the same call gives the same bytes.

    :raises PlanningError: for a seed < 1 or a bad parameter.
    :raises ComponentError: for a family that does not return text.
    """
    if seed < 1:
        raise PlanningError(f"the seed of a generated scenario must be >= 1, got {seed}")
    component, family = scenario_family(name, **parameters)
    text = family.generate(seed)
    if not isinstance(text, str):
        raise ComponentError(f"{component.label} generated a {type(text).__name__}, not the text of a file")
    return text


def write_scenario(name: str, path: str | Path, seed: int = 1, *, check: bool = True, **parameters: Any) -> Path:
    """Write the scenario of family ``name`` (see :func:`generate_scenario`) to ``path``, atomically.

    :param check: validate the file with the knowledge source that reads it before it is put in place; a
        problem is the family's fault (:class:`ComponentError` naming it), and ``path`` is left as it was.
    :returns: the path written (with the family's suffix when ``path`` has none).
    """
    component, family = scenario_family(name, **parameters)
    target = Path(path)
    if not target.suffix:
        target = target.with_suffix(family.suffix)
    text = generate_scenario(name, seed, **parameters)

    def write_checked(temporary: Path) -> None:
        temporary.write_text(text, encoding="utf-8")
        if not check:
            return
        source_name, source = knowledge_source_for(temporary)
        problems = [
            str(p).replace(str(temporary), str(target)) for p in source_validate(source_name, source, temporary)
        ]
        if problems:
            raise ComponentError(
                f"{component.label} wrote a scenario that {source_name!r} rejects: {problems[0]}"
                + (f" (and {len(problems) - 1} more)" if len(problems) > 1 else "")
            )

    # Checked before it replaces anything: a family's bad file never takes the place of the user's.
    write_atomically(target, write_checked)
    return target
