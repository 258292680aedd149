"""Command-line options generated from :class:`~physplan.RunOptions`: each option is written once, in the model.

:func:`run_options` adds ``--planner``, ``--physics``, ``--seed``, ``--budget``
... to a click command, with the model's description as help and its bounds as
click ranges; :func:`collect` turns the parsed values back into a
``RunOptions``. ``-o/--option KIND.NAME=VALUE`` sets a component's own option
(``-o physics.substep=0.01``, ``-o motion.cell_size=0.1``).
"""

from __future__ import annotations

import contextlib
import json
import types
from collections.abc import Callable, Iterable
from typing import Annotated, Any, TypeVar, Union, get_args, get_origin

import annotated_types
import click

from physplan.errors import PhysplanError
from physplan.knowledge.load import resolve_scenario
from physplan.knowledge.overrides import parse_overrides
from physplan.models import RunOptions
from physplan.models.components import STAGES, component_kind

__all__ = ["collect", "overrides_option", "parse_component_option", "run_options", "task_files_options"]

F = TypeVar("F", bound=Callable[..., Any])


_HIDDEN = {"component_options", "overrides", "pddl", "meshes"}
_METAVARS = {"seed": "N", "budget": "N", "workers": "N", "horizon": "T", "extra_levels": "K", "max_plans": "N"}


def _base(annotation: Any) -> Any:
    """The plain type under ``X | None`` and ``Annotated[X, ...]``."""
    origin = get_origin(annotation)
    if origin is Union or origin is types.UnionType:
        return _base(next(a for a in get_args(annotation) if a is not type(None)))
    if origin is Annotated:
        return _base(get_args(annotation)[0])
    return annotation


def _click_type(name: str) -> click.ParamType[Any]:
    info = RunOptions.model_fields[name]
    kind = _base(info.annotation)
    low: float | None = None
    high: float | None = None
    open_low = False
    for meta in info.metadata:
        if isinstance(meta, annotated_types.Ge):
            low = float(meta.ge)  # type: ignore[arg-type]
        elif isinstance(meta, annotated_types.Gt):
            low, open_low = float(meta.gt), True  # type: ignore[arg-type]
        elif isinstance(meta, annotated_types.Le):
            high = float(meta.le)  # type: ignore[arg-type]
    if kind is int:
        return click.IntRange(min=None if low is None else int(low), max=None if high is None else int(high))
    if kind is float:
        return click.FloatRange(min=low, max=high, min_open=open_low)
    return click.STRING


def run_options(*, exclude: Iterable[str] = ()) -> Callable[[F], F]:
    """Add a click option for every :class:`~physplan.RunOptions` field (but ``exclude``), and ``-o/--option``."""
    excluded = set(exclude)
    skipped = excluded | _HIDDEN

    def decorate(command: F) -> F:
        decorated: Any = command if "overrides" in excluded else overrides_option(command)
        decorated = task_files_options(decorated)
        decorated = click.option(
            "-o",
            "--option",
            "component_options",
            multiple=True,
            metavar="KIND.NAME=VALUE",
            help="A component's own option, e.g. -o physics.substep=0.01 or -o motion.cell_size=0.1 "
            "('physplan plugins --options' lists them). Repeatable.",
        )(decorated)
        for name in reversed(list(RunOptions.model_fields)):
            if name in skipped:
                continue
            info = RunOptions.model_fields[name]
            default = info.default
            text = (info.description or "").rstrip(".")
            help_text = text[0].upper() + text[1:] + "." if text else None
            decorated = click.option(
                "--" + name.replace("_", "-"),
                name,
                type=_click_type(name),
                default=default,
                show_default=default is not None,
                metavar=_METAVARS.get(name),
                help=help_text,
            )(decorated)
        return decorated  # type: ignore[no-any-return]

    return decorate


def parse_component_option(text: str) -> tuple[str, str, Any]:
    """``"physics.substep=0.01"`` → ``("propagator", "substep", 0.01)``.

    The value is read as JSON when it is JSON (numbers, true/false, null, lists), else kept as text.

    :raises click.BadParameter: for text not of the form KIND.NAME=VALUE or an unknown KIND.
    """
    key, sep, raw = text.partition("=")
    stage, dot, option = key.strip().partition(".")
    if not sep or not dot or not option:
        raise click.BadParameter(f"expected KIND.NAME=VALUE (e.g. physics.substep=0.01), got {text!r}")
    if stage not in STAGES:
        raise click.BadParameter(f"unknown component kind {stage!r} in {text!r}; kinds: {', '.join(STAGES)}")
    try:
        value: Any = json.loads(raw)
    except ValueError:
        value = raw
    kind = component_kind(stage)
    assert kind is not None  # checked above
    return kind, option, value


def collect(values: dict[str, Any], *, source: str | None = None) -> RunOptions:
    """The :class:`~physplan.RunOptions` of a command's parsed values (other values are ignored).

    :param source: the scenario the command reads (a bundled name or a path), named in an override's error.
    """
    given = {name: values[name] for name in RunOptions.model_fields if name in values and name not in _HIDDEN}
    extra = tuple(parse_component_option(text) for text in values.get("component_options", ()))
    where = source
    if source is not None:
        with contextlib.suppress(PhysplanError):  # an unknown scenario is reported when it is read
            where = str(resolve_scenario(source))
    overrides = parse_overrides(values.get("overrides") or (), source=where)
    files = {"pddl": tuple(values.get("pddl") or ()), "meshes": values.get("meshes")}
    from physplan.pipeline.run import run_options

    return run_options(None, **given, component_options=extra, overrides=overrides, **files)


def task_files_options(command: F) -> F:
    """``--pddl FILE`` (twice: a domain and a problem) and ``--meshes DIR``, for a scene file with its task apart."""
    command = click.option(
        "--meshes",
        default=None,
        metavar="DIR",
        help="The folder of the scene's meshes (default: where its knowledge source looks).",
    )(command)
    return click.option(
        "--pddl",
        multiple=True,
        metavar="FILE",
        help="The PDDL domain and problem of a scene file that has its task apart (a TAMP benchmark XML scene): "
        "give it twice.",
    )(command)


def overrides_option(command: F) -> F:
    """``--set ENTITY.PROPERTY=VALUE`` (repeatable), handed to the command as ``overrides``."""
    option = click.option(
        "--set",
        "overrides",
        multiple=True,
        metavar="ENTITY.PROPERTY=VALUE",
        help="What if: give a scenario individual's numeric property another value before the scenario is "
        "checked, e.g. --set box_c.mass=1.0 (repeatable; properties as in the ontology: mass, friction, "
        "maxForce, drag, x, y, ...).",
    )
    return option(command)
