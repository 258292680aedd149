"""What a study runs: :class:`Study`, from command-line flags or a TOML study file.

A study is the cross product of its scenarios, ``--set`` grid points,
perturbation samples, physics engines, motion planners, cost models and
seeds; every μ is ranked from the same runs. The same keys work as flags and
in a study file (flags override the file)::

    scenarios = ["two-rooms"]
    seeds = "1-20"                  # or [1, 2, 3]
    physics = ["pymunk", "pybullet"]
    mu = [0, 0.5, 1]
    budget = 50000
    workers = 2
    out = "s"

    [set]
    "box_c.mass" = [1, 2, 4, 6]

    [perturb]
    mass = "10%"
    friction = 0.2                  # the same as "20%"
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import pydantic
from pydantic import Field, field_validator, model_validator

from physplan.errors import PhysplanError, ScenarioError, WorkLimitError
from physplan.files import check_input
from physplan.models import FrozenModel, OptionValue
from physplan.models.components import STAGES, component_kind
from physplan.study.overrides import OVERRIDE_KEY, PERTURBABLE
from physplan.work_limits import work_limit

__all__ = [
    "STUDY_FILE_KEYS",
    "Study",
    "StudyError",
    "parse_floats",
    "parse_grid",
    "parse_names",
    "parse_perturb",
    "parse_seeds",
    "read_study_file",
    "study_from",
]


MAX_STUDY_FILE_BYTES = 1024 * 1024
"""The largest study file read, in bytes (a study file is a few lines)."""


class StudyError(PhysplanError):
    """A study cannot be set up or go on (a bad study file, an output folder in use, a worker that died)."""


class Study(FrozenModel):
    """The configurations and seeds of a study, and where its runs execute.

    Names left empty mean the configured default component. ``mu`` empty means
    the cost model's own default.
    """

    scenarios: tuple[str, ...] = Field(min_length=1, description="bundled scenario names or scenario files")
    seeds: tuple[int, ...] = Field((1,), min_length=1, description="the seeds (each ≥ 1) every configuration runs with")
    physics: tuple[str, ...] = Field((), description="propagators (default: the configured one)")
    motion: tuple[str, ...] = Field((), description="motion planners (default: the configured one)")
    cost: tuple[str, ...] = Field((), description="cost models (default: the configured one)")
    planner: str | None = Field(None, description="task planner (default: graphplan)")
    mu: tuple[float, ...] = Field((), description="weights μ in [0, 1] every run is ranked at (no physics rerun)")
    grid: tuple[tuple[str, tuple[float, ...]], ...] = Field(
        (), description="(ENTITY.PROPERTY, values) of every --set grid, in the property's unit (mass kg, force N ...)"
    )
    perturb: tuple[tuple[str, float], ...] = Field(
        (), description="(property, relative spread in [0, 1)) drawn for every movable object, e.g. ('mass', 0.1)"
    )
    samples: int = Field(1, ge=1, description="perturbed worlds per configuration (with perturb)")
    perturb_seed: int = Field(1, ge=1, description="seed of the perturbation draws (with the sample index)")
    budget: int | None = Field(None, ge=1, description="propagations per action (default: the motion request's)")
    horizon: int | None = Field(None, ge=0, description="task-planning horizon T in levels (default: planner's rule)")
    extra_levels: int = Field(0, ge=0, description="levels added to the default horizon")
    max_plans: int | None = Field(None, ge=1, description="evaluate at most this many plans (the first in order)")
    component_options: tuple[tuple[str, str, OptionValue], ...] = Field(
        (), description="(kind, option, value) given to the components' factories"
    )
    executor: str | None = Field(None, description="where the runs execute (default: local)")
    workers: int = Field(1, ge=1, description="runs at a time; results do not depend on it")
    address: str | None = Field(None, description="scheduler address of an existing cluster (the dask executor)")

    @field_validator("seeds")
    @classmethod
    def _seeds(cls, value: tuple[int, ...]) -> tuple[int, ...]:
        for seed in value:
            if seed < 1:
                raise ValueError(f"seed {seed}: seeds are ≥ 1")
        if len(set(value)) != len(value):
            raise ValueError(f"seeds repeat: {list(value)}")
        return value

    @field_validator("mu")
    @classmethod
    def _mu(cls, value: tuple[float, ...]) -> tuple[float, ...]:
        for mu in value:
            if not (math.isfinite(mu) and 0 <= mu <= 1):
                raise ValueError(f"μ {mu}: not in [0, 1]")
        if len(set(value)) != len(value):
            raise ValueError(f"μ values repeat: {list(value)}")
        return tuple(sorted(value))

    @field_validator("grid")
    @classmethod
    def _grid(cls, value: tuple[tuple[str, tuple[float, ...]], ...]) -> tuple[tuple[str, tuple[float, ...]], ...]:
        grid = []
        for key, values in value:
            match = OVERRIDE_KEY.match(key.strip())
            if match is None:
                raise ValueError(f"--set {key}: expected ENTITY.PROPERTY, e.g. box_c.mass")
            if not values:
                raise ValueError(f"--set {key}: no values")
            if not all(math.isfinite(v) for v in values):
                raise ValueError(f"--set {key}: values must be finite numbers, got {list(values)}")
            if len(set(values)) != len(values):
                raise ValueError(f"--set {key}: values repeat: {list(values)}")
            grid.append((f"{match['entity']}.{match['prop']}", tuple(float(v) for v in values)))
        keys = [key for key, _ in grid]
        if len(set(keys)) != len(keys):
            raise ValueError(f"a property is set by two grids: {keys}")
        return tuple(grid)

    @field_validator("perturb")
    @classmethod
    def _perturb(cls, value: tuple[tuple[str, float], ...]) -> tuple[tuple[str, float], ...]:
        for prop, spread in value:
            if prop not in PERTURBABLE:
                raise ValueError(f"--perturb {prop}: properties that can be perturbed: {', '.join(PERTURBABLE)}")
            if not (math.isfinite(spread) and 0 <= spread < 1):
                raise ValueError(f"--perturb {prop}: the spread must be in [0 %, 100 %), got {spread:.6g}")
        if len({prop for prop, _ in value}) != len(value):
            raise ValueError(f"--perturb names a property twice: {[p for p, _ in value]}")
        return tuple(sorted(value))

    @model_validator(mode="after")
    def _samples_need_perturb(self) -> Study:
        if self.samples > 1 and not self.perturb:
            raise ValueError(f"samples={self.samples} without perturb: every sample would be the same world")
        return self


STUDY_FILE_KEYS = (
    *(name for name in Study.model_fields if name not in ("grid", "component_options")),
    "set",
    "options",
    "out",
)
"""The keys a study file may hold (``set`` is the grid, ``options`` the components' own options, ``out`` the folder)."""


def _items(value: Any) -> list[Any]:
    """``"a,b"`` or ``["a", "b,c"]`` → the items; anything else (a number, a table, true) is refused.

    :raises ValueError: for a value that is neither text nor a list.
    """
    if isinstance(value, str):
        return [part.strip() for part in value.split(",") if part.strip()]
    if not isinstance(value, list | tuple):
        raise ValueError(f"expected text or a list, got {value!r}")
    return [part for item in value for part in (_items(item) if isinstance(item, str) else [item])]


def parse_seeds(value: str | int | Iterable[Any]) -> tuple[int, ...]:
    """``"1-20"``, ``"1,3,5-7"``, ``[1, 2]`` or ``4`` → the seeds, in the order given.

    :raises ValueError: for anything else.
    :raises WorkLimitError: for more seeds than a study may run (``runs``, :mod:`physplan.work_limits`).
    """
    if isinstance(value, int) and not isinstance(value, bool):
        return (value,)
    if not isinstance(value, str | list | tuple):
        raise ValueError(f"expected seeds like 1-20, [1, 2] or 4, got {value!r}")
    seeds: list[int] = []
    for item in _items(value):
        if isinstance(item, int) and not isinstance(item, bool):
            seeds.append(item)
            continue
        if not isinstance(item, str):
            raise ValueError(f"expected seeds like 1-20 or 1,2,5, got {item!r}")
        text = item
        low, dash, high = text.partition("-")
        try:
            if dash:
                first, last = int(low), int(high)
                if last < first:
                    raise ValueError
                # One run per seed at least: a typo such as 1-3000000 is refused before any list is built.
                work_limit("runs").check(len(seeds) + last - first + 1, f"seeds {value}")
                seeds.extend(range(first, last + 1))
            else:
                seeds.append(int(text))
        except ValueError:
            raise ValueError(f"expected seeds like 1-20 or 1,2,5, got {text!r}") from None
    if not seeds:
        raise ValueError("no seeds given")
    return tuple(seeds)


def parse_names(value: str | Iterable[Any]) -> tuple[str, ...]:
    """``"pymunk,pybullet"`` or ``["pymunk", "pybullet"]`` → the names."""
    names = tuple(str(item) for item in _items(value))
    if not names:
        raise ValueError("no names given")
    return names


def _number(item: Any) -> float:
    if isinstance(item, bool):
        raise ValueError(f"expected a number, got {item!r}")
    try:
        return float(item)
    except (TypeError, ValueError):
        raise ValueError(f"expected a number, got {item!r}") from None


def parse_floats(value: str | float | Iterable[Any]) -> tuple[float, ...]:
    """``"0,0.5,1"``, ``[0, 0.5, 1]`` or ``0.5`` → the numbers."""
    if isinstance(value, int | float) and not isinstance(value, bool):
        return (float(value),)
    if isinstance(value, bool):
        raise ValueError(f"expected a number, got {value!r}")
    numbers = tuple(_number(item) for item in _items(value))
    if not numbers:
        raise ValueError("no numbers given")
    return numbers


def parse_grid(text: str) -> tuple[str, tuple[float, ...]]:
    """``"box_c.mass=1,2,4,6"`` → ``("box_c.mass", (1.0, 2.0, 4.0, 6.0))``."""
    key, sep, values = text.partition("=")
    if not sep or "." not in key:
        raise ValueError(f"expected ENTITY.PROPERTY=V1,V2,..., e.g. box_c.mass=1,2,4,6, got {text!r}")
    return key.strip(), parse_floats(values)


def _spread(item: Any) -> float:
    text = str(item).strip()
    if text.endswith("%"):
        return _number(text[:-1]) / 100.0
    return _number(item)


def parse_perturb(value: str | Mapping[str, Any]) -> tuple[tuple[str, float], ...]:
    """``"mass=10%,friction=0.2"`` or ``{"mass": "10%"}`` → ``(("friction", 0.2), ("mass", 0.1))``."""
    pairs: list[tuple[str, Any]] = []
    if not isinstance(value, str | Mapping):
        raise ValueError(f"expected PROPERTY=SPREAD text or a table, got {value!r}")
    if isinstance(value, Mapping):
        pairs = [(str(key), item) for key, item in value.items()]
    else:
        for part in _items(value):
            prop, sep, spread = str(part).partition("=")
            if not sep:
                raise ValueError(f"expected PROPERTY=SPREAD, e.g. mass=10%, got {part!r}")
            pairs.append((prop.strip(), spread))
    return tuple((prop, _spread(spread)) for prop, spread in pairs)


def _file_value(key: str, value: Any, folder: Path) -> tuple[str, Any]:
    """A study file's ``key = value`` as a :class:`Study` field."""
    if key == "scenarios":
        names = parse_names(value)
        return key, tuple(_relative(name, folder) for name in names)
    if key == "seeds":
        return key, parse_seeds(value)
    if key in ("physics", "motion", "cost"):
        return key, parse_names(value)
    if key == "mu":
        return key, parse_floats(value)
    if key == "set":
        if not isinstance(value, Mapping):
            raise ValueError('expected a table, e.g. [set] "box_c.mass" = [1, 2, 4]')
        return "grid", tuple((str(k), parse_floats(v)) for k, v in value.items())
    if key == "perturb":
        return key, parse_perturb(value)
    if key == "options":
        if not isinstance(value, Mapping):
            raise ValueError('expected a table, e.g. [options] "physics.substep" = 0.01')
        options = []
        for name, item in value.items():
            stage, dot, option = str(name).partition(".")
            kind = component_kind(stage)
            if not dot or kind is None:
                raise ValueError(f"expected KIND.NAME keys (kinds: {', '.join(STAGES)}), got {name!r}")
            options.append((kind, option, item))
        return "component_options", tuple(options)
    return key, value


def _relative(name: str, folder: Path) -> str:
    """A scenario named in a study file: a bundled name as it is, a relative path from the file's folder."""
    path = Path(name)
    if path.is_absolute() or ("/" not in name and not path.suffix):
        return name
    return str(folder / path)


def read_study_file(path: str | Path) -> dict[str, Any]:
    """The settings of a TOML study file, as :class:`Study` field values (and ``out``).

    Relative scenario paths are taken from the file's folder.

    :raises StudyError: naming the file and the key, for a file that cannot be
        read, is not TOML, or holds an unknown key or a malformed value.
    """
    path = Path(path)
    try:
        check_input(path, what="study file", max_bytes=MAX_STUDY_FILE_BYTES)
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except ScenarioError as exc:
        raise StudyError(str(exc)) from None
    except OSError as exc:
        raise StudyError(f"{path}: cannot read the study file: {exc.strerror or exc}") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise StudyError(f"{path}: not a TOML study file: {exc}") from None
    except RecursionError:
        raise StudyError(f"{path}: not a TOML study file: its tables or arrays nest too deep") from None
    settings: dict[str, Any] = {}
    for key, value in data.items():
        if key not in STUDY_FILE_KEYS:
            raise StudyError(f"{path}: unknown key {key!r}; keys: {', '.join(STUDY_FILE_KEYS)}")
        try:
            field, parsed = _file_value(key, value, path.parent)
        except (ValueError, WorkLimitError) as exc:
            raise StudyError(f"{path}: key {key!r}: {exc}") from None
        settings[field] = parsed
    return settings


def study_from(settings: Mapping[str, Any], *, origin: str = "study") -> Study:
    """A validated :class:`Study` from field values (a study file's, with flags over them).

    :param origin: named in the error (the study file, or "the command line").
    :raises StudyError: in one line naming the setting and what is wrong with it.
    """
    try:
        return Study.model_validate(dict(settings))
    except pydantic.ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(str(part) for part in first["loc"]) or "study"
        where = {"grid": "set", "component_options": "options"}.get(where.split(".")[0], where.split(".")[0])
        message = str(first["msg"]).removeprefix("Value error, ")
        if first["type"] == "extra_forbidden":
            message = f"unknown setting; settings: {', '.join(STUDY_FILE_KEYS)}"
        elif first["type"] not in ("value_error",):
            message = f"{message} (got {first.get('input')!r})"
        raise StudyError(f"{origin}: {where}: {message}") from None
