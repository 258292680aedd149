"""What-if overrides of a study: ``entity.property=value`` strings, the ``--set`` grids and ``--perturb`` draws.

Every run of a study loads its scenario through :func:`load_with_overrides`,
which hands the overrides to the knowledge source (``load_scenario(source,
overrides=...)``): they are applied to the scenario as written and checked
like values written in the file. An override names an individual of the
scenario by name and one of its numeric properties by its ontology name, with
or without ``pp:``; the ones a study's grids and perturbations use most:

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
import re
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path

import numpy as np

from physplan.errors import ScenarioError
from physplan.knowledge.load import installed_scenarios, load_scenario, resolve_scenario
from physplan.knowledge.overrides import parse_override as parse_core_override
from physplan.models import Scenario, World

__all__ = [
    "OVERRIDE_KEY",
    "PERTURBABLE",
    "PROPERTIES",
    "UNITS",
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
    """``"box_c.mass=2"`` → ``("box_c", "mass", 2.0)``: the syntax only (the entity is checked on reading).

    :raises ScenarioError: for text that is not ``ENTITY.PROPERTY=VALUE`` or a value that is not a finite number.
    """
    override = parse_core_override(text, source=source)
    return override.entity, override.prop, override.value


def merge_overrides(*groups: Iterable[str]) -> tuple[str, ...]:
    """The overrides of ``groups`` in canonical form, one per entity and property: a later one replaces an earlier."""
    merged: dict[tuple[str, str], float] = {}
    for group in groups:
        for text in group:
            entity, prop, value = parse_override(text)
            merged.pop((entity, prop), None)
            merged[(entity, prop)] = value
    return tuple(override_text(entity, prop, value) for (entity, prop), value in merged.items())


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
    # The knowledge source applies them to the scenario as written, before its checks.
    return load_scenario(source, overrides=overrides)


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
    return not Path(source).exists() and source in installed_scenarios()
