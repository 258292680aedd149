"""Which installed components can play out and price the action kinds a scenario uses, checked before any work.

A scenario names kinds (each schema's ``kind``); the kinds are components of
their own (``physplan plugins`` lists them). Before a run the core checks, for
every kind the plans use:

- the kind is installed, and every schema of it binds its roles as it declares
  (required roles bound, single roles bound once, no role it does not have);
- every role's value is what the role says (the robot, a movable object, a region, a path);
- the propagator offers what the world and the kind need (``planar``, ``attach``...);
- the motion planner solves the kind's problem family or plays the kind by name;
- the cost model prices one of the quantities the kind's terms measure.

Each failure is one error that says what is missing and lists the installed
components that would do.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any, Literal

from physplan.errors import CapabilityError, DomainError
from physplan.models import ActionSchema, CostSchema, KindSpec, Scenario, Scene, TaskPlan, World
from physplan.plugin.defaults import default_in_space
from physplan.plugin.manager import get_plugin_manager
from physplan.plugin.registry import Component, capability_of

__all__ = [
    "check_kinds",
    "check_schemas",
    "default_that_plays",
    "installed_kinds",
    "kind_spec",
    "kinds_of",
    "plays",
    "prices",
    "world_needs",
]


def installed_kinds() -> str:
    """The installed action kinds, for messages: ``move (plugin pushing), push (plugin pushing)``."""
    registry = get_plugin_manager().registry("action")
    return ", ".join(f"{c.name} (plugin {c.plugin})" for c in registry) or "none"


def kind_spec(name: str, *, where: str = "") -> KindSpec:
    """The declaration of the installed action kind ``name``.

    :param where: what names the kind, for the message (``"two-rooms.ttl: action 'push'"``).
    :raises DomainError: if no installed plugin registers the kind, listing those that are.
    """
    registry = get_plugin_manager().registry("action")
    if name not in registry:
        prefix = f"{where}: " if where else ""
        raise DomainError(
            f"{prefix}action kind {name!r} is not installed (no plugin registers it); installed kinds: "
            f"{installed_kinds()}"
        )
    spec = registry.get(name).create().spec
    if not isinstance(spec, KindSpec):
        from physplan.errors import ComponentError

        raise ComponentError(f"{registry.get(name).label} declares no KindSpec (its spec is {spec!r})")
    return spec


def kinds_of(scenario: Scenario, plans: Iterable[TaskPlan] | None = None) -> list[str]:
    """The action kinds the plans' actions use (every schema's when ``plans`` is None), sorted."""
    if plans is None:
        return sorted({a.kind for a in scenario.domain.actions if a.kind is not None})
    names = {action.name for plan in plans for action in plan.actions}
    return sorted({a.kind for a in scenario.domain.actions if a.name in names and a.kind is not None})


def check_schemas(scenario: Scenario, schemas: Iterable[ActionSchema] | None = None) -> dict[str, KindSpec]:
    """Check that every schema with a kind (or those given) binds its kind's roles as declared.

    The declaration that applies is the kind's for the scenario's world: in the
    plane, or in space (:meth:`KindSpec.for_world`).

    :returns: kind name → its declaration for this world, for the kinds checked.
    :raises DomainError: for a kind that is not installed, not played in this
        kind of world, or a binding that does not fit, naming the schema.
    """
    spatial = isinstance(scenario.world, Scene)
    specs: dict[str, KindSpec] = {}
    for schema in scenario.domain.actions if schemas is None else schemas:
        if schema.kind is None:
            continue
        where = f"{scenario.source}: action {schema.name!r}"
        spec = specs.get(schema.kind)
        if spec is None:
            declared = kind_spec(schema.kind, where=where)
            effective = declared.for_world(spatial)
            if effective is None:
                raise DomainError(
                    f"{where} is of kind {schema.kind!r}, which is played in the plane only; "
                    f"scenario {scenario.id!r} is a scene in space"
                )
            spec = specs[schema.kind] = effective
        _check_roles(schema, spec, where)
    return specs


def _check_roles(schema: ActionSchema, spec: KindSpec, where: str) -> None:
    listing = ", ".join(r.name for r in spec.roles) or "none"
    counts: dict[str, int] = {}
    for binding in schema.roles:
        if spec.role(binding.role) is None:
            raise DomainError(
                f"{where} binds role {binding.role!r}, which kind {schema.kind!r} does not have; its roles: {listing}"
            )
        counts[binding.role] = counts.get(binding.role, 0) + 1
    for role in spec.roles:
        bound = counts.get(role.name, 0)
        if role.required and bound == 0:
            raise DomainError(
                f"{where} does not bind role {role.name!r}, which kind {schema.kind!r} requires"
                + (f" ({role.description})" if role.description else "")
            )
        if bound > 1 and not role.repeated:
            raise DomainError(f"{where} binds role {role.name!r} {bound} times; kind {schema.kind!r} takes one")


def _entity_problem(world: World | Scene, entity: str, value: str) -> str:
    """Why ``value`` is not a ``entity`` of ``world`` ('' when it is)."""
    if entity == "robot":
        return "" if value == world.robot.name else f"it is not the robot ({world.robot.name!r})"
    if entity == "object":
        return "" if value in {m.name for m in world.movable} else "it is not a movable object"
    if entity == "region":
        return "" if value in {r.name for r in world.regions} else "it is not a region"
    if entity == "path":
        return "" if value in {p.name for p in world.paths} else "it is not a path"
    if entity == "surface":
        surfaces = {r.name for r in world.regions}
        if isinstance(world, Scene):  # in space: a body with a placement region, or an area
            surfaces |= {b.name for b in world.bodies if b.placements}
        return "" if value in surfaces else "it is not a placement surface or region"
    return ""


def _check_values(scenario: Scenario, plans: Sequence[TaskPlan], specs: dict[str, KindSpec]) -> None:
    world = scenario.world
    if world is None:
        return
    seen: set[str] = set()
    for plan in plans:
        for action in plan.actions:
            text = str(action)
            if text in seen:
                continue
            seen.add(text)
            schema = scenario.domain.action(action.name)
            if schema.kind is None:
                continue
            binding = action.binding(schema)
            spec = specs[schema.kind]
            for role_binding in schema.roles:
                role = spec.role(role_binding.role)
                value = binding[role_binding.parameter]
                problem = _entity_problem(world, role.entity if role else "any", value)
                if problem:
                    raise DomainError(
                        f"{scenario.source}: {action}: role {role_binding.role!r} of kind {schema.kind!r} is "
                        f"{value!r}, but {problem}"
                    )


def world_needs(world: World | Scene) -> frozenset[str]:
    """The propagator capabilities a world needs to be simulated at all (``planar``; a scene: ``3d``, ...)."""
    return frozenset(world.needs)


def plays(motion: Component[Any], kind: str, spec: KindSpec) -> bool:
    """Whether motion planner ``motion`` plays out ``kind``: it solves its problem family, or names the kind."""
    try:
        family = capability_of(spec.family)
    except ValueError:
        family = None
    return (family is not None and family in motion.capabilities) or kind in motion.kinds


def prices(schema: CostSchema, spec: KindSpec) -> bool:
    """Whether a cost model of ``schema`` prices a kind of ``spec``: a component sums one of the quantities its
    terms measure, or the model has a component it computes itself (no quantities declared)."""
    if any(not component.quantities for component in schema.components):
        return True
    return bool(spec.quantities() & schema.quantities())


def check_kinds(
    scenario: Scenario,
    plans: Sequence[TaskPlan],
    *,
    physics: Component[Any],
    motion: Component[Any],
    cost: Component[Any] | None = None,
    cost_schema: CostSchema | None = None,
    purpose: str = "",
) -> None:
    """Check, before any work, that the components can play out and price every kind the plans use.

    :raises DomainError: for a kind that is not installed, a schema that does not bind
        its kind's roles, or a role value of the wrong sort.
    :raises CapabilityError: for a propagator, motion planner or cost model that
        cannot do a kind, listing the installed components that can.
    """
    names = kinds_of(scenario, plans)
    used = [a for a in scenario.domain.actions if a.kind in names]
    specs = check_schemas(scenario, used)
    _check_values(scenario, plans, specs)
    purpose = purpose or f"scenario {scenario.id!r}"
    manager = get_plugin_manager()
    if scenario.world is not None:
        needs = set(world_needs(scenario.world))
        why = dict.fromkeys(needs, "the world")
        for name in names:
            for need in specs[name].needs:
                needs.add(need)
                why.setdefault(need, f"kind {name!r}")
        missing = sorted(n for n in needs if not physics.supports(n))
        if missing:
            fitting = [c.name for c in manager.registry("propagator") if not c.unavailable and c.supports(*needs)]
            reasons = ", ".join(f"{n} (for {why[n]})" for n in missing)
            offers = ", ".join(sorted(physics.capabilities)) or "nothing"
            raise CapabilityError(
                f"{purpose} needs a propagator that offers {reasons}: {physics.label} offers {offers}; "
                + (
                    f"installed propagators that do: {', '.join(fitting)}"
                    if fitting
                    else "no installed propagator does"
                )
            )
    for name in names:
        spec = specs[name]
        if not plays(motion, name, spec):
            fitting = [c.name for c in manager.registry("motion") if not c.unavailable and plays(c, name, spec)]
            solves = ", ".join(sorted(motion.capabilities)) or "no"
            named = f" and plays kinds {', '.join(sorted(motion.kinds))}" if motion.kinds else ""
            raise CapabilityError(
                f"{purpose}: action kind {name!r} poses {spec.family} problems; {motion.label} solves {solves} "
                f"problems{named}; "
                + (f"motion planners that play {name!r}: {', '.join(fitting)}" if fitting else "no installed one does")
            )
        if cost is not None and cost_schema is not None and not prices(cost_schema, spec):
            fitting = _pricing(name, spec)
            measures = ", ".join(f"{t.name} ({t.quantity})" for t in spec.terms) or "no cost terms"
            priced = ", ".join(sorted(cost_schema.quantities())) or "nothing"
            raise CapabilityError(
                f"{purpose}: action kind {name!r} measures {measures}; {cost.label} prices {priced}; "
                + (f"cost models that price {name!r}: {', '.join(fitting)}" if fitting else "no installed one does")
            )


def default_that_plays(
    scenario: Scenario,
    plans: Sequence[TaskPlan],
    kind: Literal["propagator", "motion"],
    chosen: Component[Any],
    *,
    physics: Component[Any] | None = None,
    motion: Component[Any] | None = None,
) -> Component[Any]:
    """``chosen`` (a default component) if it can do what the plans need, else (a scene in space) the one
    :func:`~physplan.plugin.defaults.default_in_space` names, else the first installed one, by name, that can;
    ``chosen`` again when none can (the check then explains why)."""
    names = kinds_of(scenario, plans)
    try:
        specs = check_schemas(scenario, [a for a in scenario.domain.actions if a.kind in names])
    except DomainError:
        return chosen

    def fits(component: Component[Any]) -> bool:
        if component.unavailable:
            return False
        if kind == "propagator":
            needs = set(world_needs(scenario.world)) if scenario.world is not None else set()
            needs |= {need for spec in specs.values() for need in spec.needs}
            return component.supports(*needs)
        return all(plays(component, name, spec) for name, spec in specs.items())

    if fits(chosen):
        return chosen
    registry = get_plugin_manager().registry(kind)
    preferred = default_in_space(kind) if isinstance(scenario.world, Scene) else ""
    if preferred in registry and fits(registry.get(preferred)):
        return registry.get(preferred)
    return next((c for c in registry if fits(c)), chosen)


def _pricing(name: str, spec: KindSpec) -> list[str]:
    """The installed cost models that price kind ``name`` (each built with its defaults to read its schema)."""
    from physplan.errors import PhysplanError

    found = []
    for component in get_plugin_manager().registry("cost"):
        if component.unavailable:
            continue
        try:
            schema = component.create().schema
        except PhysplanError:
            continue
        if isinstance(schema, CostSchema) and prices(schema, spec):
            found.append(component.name)
    return found
