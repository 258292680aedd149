"""What-if overrides: ``--set ENTITY.PROPERTY=VALUE`` parsed and checked for syntax.

An override names one individual of a scenario by its local name (``box_c``,
``robot``, ``floor``) and one numeric property of the ontology by its local
name, with or without the ``pp:`` prefix (``mass``, ``pp:friction``,
``maxForce``, ``x``), and gives it a number in the property's unit. Whether the
individual and the property exist, and whether the value is in range, is for
the knowledge source to check when it applies the override to the scenario as
written (before any validation, so the new value is checked like one written in
the file).

The accepted forms, as the CLI and the Python API take them::

    parse_overrides(["box_c.mass=1.0", "robot.maxForce=60"])
    parse_overrides({"box_c.mass": 1.0, "box_c.friction": "0.3"})
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Mapping

from physplan.errors import ScenarioError
from physplan.models import Override

__all__ = ["OverridesLike", "parse_override", "parse_overrides"]

OverridesLike = Mapping[str, float | int | str] | Iterable[str | Override]
"""What ``overrides=`` accepts: ``{"box_c.mass": 1.0}``, ``["box_c.mass=1.0"]`` or :class:`Override` objects."""

_KEY = re.compile(r"^(?P<entity>[A-Za-z][A-Za-z0-9_-]*)\.(?:pp:)?(?P<property>[A-Za-z][A-Za-z0-9_]*)$")


def _number(text: str | float | int, key: str, written: str, source: str | None) -> float:
    entity, prop = key.split(".", 1) if "." in key else (key, "")
    if isinstance(text, bool) or not isinstance(text, str | float | int):
        raise ScenarioError(
            f"pp:{prop}: the value of --set {written} must be a number, got {text!r}", source=source, element=entity
        )
    try:
        value = float(text)
    except ValueError:
        raise ScenarioError(
            f"pp:{prop}: the value of --set {written} must be a number, got {text!r}", source=source, element=entity
        ) from None
    if not math.isfinite(value):
        raise ScenarioError(
            f"pp:{prop}: the value of --set {written} must be a finite number, got {text!r}",
            source=source,
            element=entity,
        )
    return value


def _split_key(key: str, written: str, source: str | None) -> tuple[str, str]:
    match = _KEY.match(key.strip())
    if match is None:
        raise ScenarioError(
            f"--set {written}: expected ENTITY.PROPERTY=VALUE, e.g. box_c.mass=1.0 (an individual of the scenario "
            "and a numeric property of the ontology)",
            source=source,
        )
    return match["entity"], match["property"]


def parse_override(text: str, *, source: str | None = None) -> Override:
    """``"box_c.mass=1.0"`` → ``Override(entity="box_c", prop="mass", value=1.0)``.

    :param source: the scenario file, named in error messages.
    :raises ScenarioError: for text that is not ``ENTITY.PROPERTY=VALUE`` or a value that is not a finite number.
    """
    written = text.strip()
    key, sep, value = written.partition("=")
    if not sep:
        raise ScenarioError(
            f"--set {written}: expected ENTITY.PROPERTY=VALUE, e.g. box_c.mass=1.0 (no '=' found)", source=source
        )
    entity, prop = _split_key(key, written, source)
    return Override(entity=entity, prop=prop, value=_number(value.strip(), f"{entity}.{prop}", written, source))


def parse_overrides(overrides: OverridesLike | None, *, source: str | None = None) -> tuple[Override, ...]:
    """Every override of ``overrides``, in order, checked for syntax.

    :param overrides: a mapping ``{"box_c.mass": 1.0}``, strings ``"box_c.mass=1.0"``,
        :class:`~physplan.models.Override` objects, or None (no overrides).
    :param source: the scenario file, named in error messages.
    :raises ScenarioError: for malformed text, a value that is not a finite
        number, or the same entity and property set twice.
    """
    if overrides is None:
        return ()
    if isinstance(overrides, str):
        overrides = [overrides]
    parsed: list[Override] = []
    if isinstance(overrides, Mapping):
        for key, value in overrides.items():
            written = f"{key}={value}"
            entity, prop = _split_key(str(key), written, source)
            parsed.append(Override(entity=entity, prop=prop, value=_number(value, f"{entity}.{prop}", written, source)))
    else:
        for item in overrides:
            parsed.append(item if isinstance(item, Override) else parse_override(str(item), source=source))
    seen: dict[str, Override] = {}
    for override in parsed:
        if override.key in seen:
            raise ScenarioError(
                f"pp:{override.prop}: set twice (--set {seen[override.key]} and --set {override}); give it once",
                source=source,
                element=override.entity,
            )
        seen[override.key] = override
    return tuple(parsed)
