"""What-if overrides of a study: ``entity.property=value`` strings, the ``--set`` grids and ``--perturb`` draws.

Every run of a study loads its scenario through :func:`load_with_overrides`,
the one place where an override meets a scenario. An override names an
entity of the scenario's world by name (the robot, a movable object) and one
of its physical properties by its ontology name, with or without ``pp:``:

==============  ===============================  ==================
property        entities                         unit
==============  ===============================  ==================
``mass``        the robot, movable objects       kg
``friction``    movable objects                  floor friction μ [-]
``minPushForce`` movable objects                 N
``maxForce``    the robot                        N
``drag``        the robot                        N·s/m
==============  ===============================  ==================

A perturbation (``--perturb mass=10%,friction=20%`` with ``--samples N``)
draws, for sample ``k``, every movable object's property ``p`` with spread
``s`` independently and uniformly from ``[v·(1 − s), v·(1 + s)]`` around its
value ``v`` (after the ``--set`` grid point), with a
:func:`numpy.random.default_rng` seeded by ``(perturb_seed, k)``; objects in
scenario order, properties in alphabetical order. So the same study draws the
same worlds on every machine.
"""

from __future__ import annotations

import hashlib
import math
import re
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path

import numpy as np
import pydantic

from physplan.catalog import bundled_scenarios, load_scenario, resolve_scenario
from physplan.errors import ScenarioError
from physplan.models import MovableObject, Robot, Scenario, World

__all__ = [
    "OVERRIDE_KEY",
    "PERTURBABLE",
    "PROPERTIES",
    "UNITS",
    "apply_overrides",
    "load_with_overrides",
    "merge_overrides",
    "override_text",
    "parse_override",
    "perturbations",
    "scenario_digest",
]

PROPERTIES: Mapping[str, Mapping[str, str]] = {
    "robot": {"mass": "mass", "maxForce": "max_force", "drag": "drag"},
    "movable object": {"mass": "mass", "friction": "friction", "minPushForce": "min_push_force"},
}
"""Ontology property name → :class:`~physplan.World` field, by kind of entity."""

UNITS: Mapping[str, str] = {"mass": "kg", "friction": "", "minPushForce": "N", "maxForce": "N", "drag": "N·s/m"}
"""The unit of each overridable property ('' for dimensionless)."""

PERTURBABLE = ("friction", "mass")
"""The properties ``--perturb`` draws (for every movable object)."""


OVERRIDE_KEY = re.compile(r"^(?P<entity>[A-Za-z][A-Za-z0-9_-]*)\.(?:pp:)?(?P<prop>[A-Za-z][A-Za-z0-9_]*)$")
"""``ENTITY.PROPERTY`` (``pp:`` before the property is allowed and dropped)."""


def override_text(entity: str, prop: str, value: float) -> str:
    """The canonical form ``entity.prop=value`` (``repr`` of the float, so it reads back exactly)."""
    return f"{entity}.{prop}={float(value)!r}"


def parse_override(text: str, *, source: str | None = None) -> tuple[str, str, float]:
    """``"box_c.mass=2"`` → ``("box_c", "mass", 2.0)``: the syntax only (the entity is checked when applied).

    :raises ScenarioError: for text that is not ``ENTITY.PROPERTY=VALUE`` or a value that is not a finite number.
    """
    key, sep, raw = text.strip().partition("=")
    match = OVERRIDE_KEY.match(key.strip())
    if not sep or match is None:
        raise ScenarioError(f"override {text!r}: expected ENTITY.PROPERTY=VALUE, e.g. box_c.mass=2.0", source=source)
    try:
        value = float(raw)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise ScenarioError(f"override {text!r}: the value must be a finite number, got {raw.strip()!r}", source=source)
    return match["entity"], match["prop"], value


def merge_overrides(*groups: Iterable[str]) -> tuple[str, ...]:
    """The overrides of ``groups`` in canonical form, one per entity and property: a later one replaces an earlier."""
    merged: dict[tuple[str, str], float] = {}
    for group in groups:
        for text in group:
            entity, prop, value = parse_override(text)
            merged.pop((entity, prop), None)
            merged[(entity, prop)] = value
    return tuple(override_text(entity, prop, value) for (entity, prop), value in merged.items())


def _problem(exc: pydantic.ValidationError) -> str:
    first = exc.errors()[0]
    return f"{first['msg']} (got {first.get('input')!r})"


def apply_overrides(scenario: Scenario, overrides: Sequence[str]) -> Scenario:
    """``scenario`` with each override applied to its world model, checked like a value written in the file.

    :raises ScenarioError: in one line naming the scenario and the override, for
        an unknown entity or property, or a value out of the property's range.
    """
    if not overrides:
        return scenario
    source = scenario.source
    world = scenario.world
    if world is None:
        raise ScenarioError("has no physical world, so nothing to override", source=source)
    robot = world.robot
    movable = {body.name: body for body in world.movable}
    for text in overrides:
        entity, prop, value = parse_override(text, source=source)
        body: Robot | MovableObject
        if entity == robot.name:
            kind, body = "robot", robot
        elif entity in movable:
            kind, body = "movable object", movable[entity]
        else:
            names = ", ".join([robot.name, *movable]) or "none"
            raise ScenarioError(
                f"override {text!r}: no robot or movable object {entity!r}; overridable: {names}", source=source
            )
        field = PROPERTIES[kind].get(prop)
        if field is None:
            known = ", ".join(PROPERTIES[kind])
            raise ScenarioError(
                f"override {text!r}: a {kind} has no overridable property {prop!r}; properties: {known}",
                source=source,
                element=entity,
            )
        try:
            changed = type(body).model_validate({**body.model_dump(), field: value})
        except pydantic.ValidationError as exc:
            raise ScenarioError(f"override {text!r}: {prop} {_problem(exc)}", source=source, element=entity) from None
        if kind == "robot":
            robot = changed  # type: ignore[assignment]
        else:
            movable[entity] = changed  # type: ignore[assignment]
    try:
        new_world = World.model_validate(
            {**dict(world), "robot": robot, "movable": tuple(movable[body.name] for body in world.movable)}
        )
    except pydantic.ValidationError as exc:
        raise ScenarioError(f"overrides {', '.join(overrides)}: {_problem(exc)}", source=source) from None
    return scenario.model_copy(update={"world": new_world})


def load_with_overrides(source: str, overrides: Sequence[str] = (), *, digest: str | None = None) -> Scenario:
    """Load the scenario ``source`` (a bundled name or a path) with ``overrides`` applied: how every study run starts.

    :param digest: the SHA-256 the scenario file must have (:func:`scenario_digest`),
        so a worker on another machine does not silently read another file.
    :raises ScenarioError: for a scenario that cannot be read, a file whose digest
        differs, or an override that does not apply.
    """
    if digest is not None and scenario_digest(source) != digest:
        raise ScenarioError(
            f"is not the file the study was planned with (SHA-256 {digest[:12]}...); "
            "on a cluster every worker needs the same scenario file at the same path",
            source=source,
        )
    # When scenarios take overrides themselves (the knowledge source applies them to the
    # scenario as written, before its checks), this becomes load_scenario(source, overrides=overrides).
    return apply_overrides(load_scenario(source), overrides)


def scenario_digest(source: str | Path) -> str:
    """The SHA-256 (hex) of the scenario file ``source`` names (bundled name or path).

    :raises ScenarioError: if it names no file.
    """
    path = resolve_scenario(source)
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError as exc:
        raise ScenarioError(f"cannot be read: {exc.strerror or exc}", source=str(source)) from None


def perturbations(world: World, spreads: Sequence[tuple[str, float]], *, seed: int, sample: int) -> tuple[str, ...]:
    """The overrides of perturbation sample ``sample``: every movable object's properties drawn around ``world``'s.

    :param spreads: (property, relative spread s in [0, 1)) pairs, properties from :data:`PERTURBABLE`.
    :param seed: the study's perturbation seed; with ``sample`` it seeds the generator.
    :returns: ``entity.property=value`` strings, objects in scenario order, properties alphabetical.
    """
    rng = np.random.default_rng([seed, sample])
    ordered = sorted(spreads)
    drawn: list[str] = []
    for body in world.movable:
        for prop, spread in ordered:
            value = float(getattr(body, PROPERTIES["movable object"][prop]))
            factor = float(rng.uniform(1.0 - spread, 1.0 + spread))
            drawn.append(override_text(body.name, prop, value * factor))
    return tuple(drawn)


def is_bundled(source: str) -> bool:
    """Whether ``source`` is the name of a bundled scenario (and not a file of that name)."""
    return not Path(source).exists() and source in bundled_scenarios()
