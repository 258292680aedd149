"""Named components by kind: what the registration hooks fill in, and how the core picks one.

Each kind of component (:data:`KINDS`) has a protocol that its instances
implement (:mod:`physplan.plugin.protocols`) and a closed set of capabilities a
component may declare (:class:`Capability`). A plugin's registration hook
hands the :class:`Registry` of that kind a name, a factory, a description, its
capabilities and, optionally, a pydantic model of its options::

    registry.add("pymunk", PymunkPropagator, capabilities={"planar", "freeze"},
                 options=PymunkOptions, description="pymunk 2-D physics")

The core looks components up through :func:`physplan.select` (by name, with
the capabilities the request needs checked first); :meth:`Component.create`
validates the options against the component's options model and checks that
the object it builds implements the kind's protocol, so a broken component
fails with one line naming it instead of deep inside the pipeline.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any, Generic, TypeVar, cast

import pydantic

from physplan.errors import CapabilityError, ComponentNotFound, NotAvailableError, PluginError
from physplan.models.components import KINDS, ComponentKind

__all__ = [
    "BUNDLED_DISTRIBUTION",
    "KINDS",
    "Capability",
    "Component",
    "ComponentKind",
    "ComponentOption",
    "Registry",
    "capability_of",
]


BUNDLED_DISTRIBUTION = "physplan"
"""The distribution of physplan's own plugins: their components win name clashes."""

T = TypeVar("T")


class Capability(StrEnum):
    """Everything a component may declare, by kind (see :data:`Capability.for_kind`).

    Knowledge sources: ``domain-problem`` (reads a domain file and a problem
    file, :class:`~physplan.plugin.protocols.PairLoader`), ``overrides`` (applies
    what-if overrides before validation), ``task-files`` (reads a scene file
    with a PDDL domain and problem and a folder of meshes given apart,
    :class:`~physplan.plugin.protocols.TaskFileLoader`). Task planners: the PDDL features
    they take (``typing``, ``negative-preconditions``, ``disjunctive-goals``),
    what they return (``all-plans``: every plan; ``shortest``: the plans they
    return are shortest, not merely valid), ``graph`` (they draw a planning
    graph, :class:`~physplan.plugin.protocols.GraphPlanner`) and ``count`` (they count
    their plans without listing them, :class:`~physplan.plugin.protocols.CountingPlanner`).
    Propagators: what they simulate, matched against what worlds and action
    kinds need: ``planar`` (the planar model of the state vector; ``2d`` is
    read as it), ``3d`` (bodies in space), ``articulated`` (arms from URDF
    files), ``attach`` (joints between the robot and an object,
    :class:`~physplan.plugin.protocols.Attaching`), ``grasp`` (a gripper that
    holds objects); and ``freeze`` (they can hold objects still),
    ``exact-state`` (a step depends only on the state vector, which
    sampling-based motion planners need), ``reference`` (the engine the
    conformance kit compares others with). Motion planners: the families of
    motion problem they solve (``control``, ``manipulation``); the action kinds
    they play out by name are given apart (``kinds=``). Executors:
    ``processes`` (work runs in other processes of this machine),
    ``distributed`` (work may run on other machines). Cost models and action
    kinds declare none: pricing is matched through cost-term quantities.
    """

    DOMAIN_PROBLEM = "domain-problem"
    OVERRIDES = "overrides"
    TASK_FILES = "task-files"
    TYPING = "typing"
    NEGATIVE_PRECONDITIONS = "negative-preconditions"
    DISJUNCTIVE_GOALS = "disjunctive-goals"
    ALL_PLANS = "all-plans"
    SHORTEST = "shortest"
    GRAPH = "graph"
    COUNT = "count"
    PLANAR = "planar"
    SPATIAL = "3d"
    ARTICULATED = "articulated"
    ATTACH = "attach"
    GRASP = "grasp"
    FREEZE = "freeze"
    EXACT_STATE = "exact-state"
    REFERENCE = "reference"
    CONTROL = "control"
    MANIPULATION = "manipulation"
    PROCESSES = "processes"
    DISTRIBUTED = "distributed"

    @staticmethod
    def for_kind(kind: ComponentKind) -> frozenset[Capability]:
        """The capabilities a component of ``kind`` may declare."""
        return _KIND_CAPABILITIES[kind]


_KIND_CAPABILITIES: dict[ComponentKind, frozenset[Capability]] = {
    "knowledge": frozenset({Capability.DOMAIN_PROBLEM, Capability.OVERRIDES, Capability.TASK_FILES}),
    "planner": frozenset(
        {
            Capability.TYPING,
            Capability.NEGATIVE_PRECONDITIONS,
            Capability.DISJUNCTIVE_GOALS,
            Capability.ALL_PLANS,
            Capability.SHORTEST,
            Capability.GRAPH,
            Capability.COUNT,
        }
    ),
    "propagator": frozenset(
        {
            Capability.PLANAR,
            Capability.SPATIAL,
            Capability.ARTICULATED,
            Capability.ATTACH,
            Capability.GRASP,
            Capability.FREEZE,
            Capability.EXACT_STATE,
            Capability.REFERENCE,
        }
    ),
    "motion": frozenset({Capability.CONTROL, Capability.MANIPULATION}),
    "cost": frozenset(),
    "executor": frozenset({Capability.PROCESSES, Capability.DISTRIBUTED}),
    "action": frozenset(),
    "scenario": frozenset(),
    "family": frozenset(),
}

_ALIASES = {"2d": Capability.PLANAR}
"""Capability names of earlier releases, read as today's."""


@dataclass(frozen=True)
class ComponentOption:
    """One option a component's factory takes (``Component.create(**options)``)."""

    name: str
    default: Any
    description: str = ""
    annotation: str = ""

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready form (a default that JSON cannot hold is written as its repr)."""
        default = self.default
        if not isinstance(default, str | int | float | bool | type(None) | list | tuple):
            default = repr(default)
        return {"name": self.name, "default": default, "type": self.annotation, "description": self.description}


@dataclass(frozen=True)
class Component(Generic[T]):
    """A registered component: a factory with a name, what it supports and its options.

    ``T`` is the protocol of its kind; :meth:`create` returns one.
    """

    kind: ComponentKind
    name: str
    factory: Callable[..., T]
    plugin: str
    description: str = ""
    capabilities: frozenset[Capability] = field(default_factory=frozenset)
    version: str = ""
    distribution: str = ""
    options_model: type[pydantic.BaseModel] | None = None
    suffixes: frozenset[str] = field(default_factory=frozenset)
    """For a knowledge source: the file suffixes it reads (lower case, with the dot)."""
    kinds: frozenset[str] = field(default_factory=frozenset)
    """For a motion planner: the action kinds it plays out by name, whatever their problem's family."""
    unavailable: str = ""
    """Why this component cannot be created on this installation ('' when it can)."""

    @property
    def label(self) -> str:
        """How messages name it: ``propagator 'pymunk' (plugin 'pymunk')``."""
        return f"{self.kind} {self.name!r} (plugin {self.plugin!r})"

    def options(self) -> tuple[ComponentOption, ...]:
        """The options :meth:`create` takes: the options model's fields, else the factory's keyword parameters."""
        if self.options_model is not None:
            return tuple(
                ComponentOption(
                    name=name,
                    default=None if info.is_required() else info.get_default(call_default_factory=True),
                    description=info.description or "",
                    annotation=_annotation(info.annotation),
                )
                for name, info in self.options_model.model_fields.items()
            )
        try:
            parameters = inspect.signature(self.factory).parameters.values()
        except (TypeError, ValueError):  # a builtin or C callable without a signature
            return ()
        return tuple(
            ComponentOption(name=p.name, default=p.default, annotation=_annotation(p.annotation))
            for p in parameters
            if p.kind in (p.KEYWORD_ONLY, p.POSITIONAL_OR_KEYWORD) and p.default is not p.empty
        )

    def create(self, **options: Any) -> T:
        """Build a fresh instance, with ``options`` checked against the component's options model.

        :raises NotAvailableError: for a component that cannot be created on this installation.
        :raises PluginError: for an unknown or invalid option, a factory that
            raises, or an object that does not implement the kind's protocol;
            the message names the component.
        """
        if self.unavailable:
            raise NotAvailableError(f"{self.label} is not available on this installation: {self.unavailable}")
        if self.options_model is not None:
            try:
                checked = self.options_model.model_validate(options)
            except pydantic.ValidationError as exc:
                raise PluginError(f"{self.label}: {_option_problem(exc, self.options())}") from None
            options = {name: getattr(checked, name) for name in type(checked).model_fields}
        else:
            known = {option.name for option in self.options()}
            accepts_any = _takes_var_keywords(self.factory)
            unknown = sorted(set(options) - known) if not accepts_any else []
            if unknown:
                listing = ", ".join(sorted(known)) or "none"
                raise PluginError(f"{self.label} has no option {', '.join(map(repr, unknown))}; its options: {listing}")
        from physplan.errors import PhysplanError

        try:
            instance = self.factory(**options)
        except PhysplanError:
            raise
        except Exception as exc:  # a third-party factory's bug, reported as such
            raise PluginError(f"{self.label} could not be created: {type(exc).__name__}: {exc}") from exc
        _check_protocol(self, instance)
        return instance

    def require(self, *needed: str | Capability) -> None:
        """Raise :class:`CapabilityError` unless every capability in ``needed`` is declared."""
        missing = [str(c) for c in needed if capability_of(c) not in self.capabilities]
        if missing:
            have = ", ".join(sorted(self.capabilities)) or "nothing"
            raise CapabilityError(f"{self.label} does not support {', '.join(missing)}; it supports: {have}")

    def supports(self, *needed: str | Capability) -> bool:
        """Whether every capability in ``needed`` is declared."""
        return all(capability_of(c) in self.capabilities for c in needed)


def capability_of(name: str | Capability) -> Capability:
    """``name`` as a :class:`Capability` (aliases of earlier releases included); ``ValueError`` if unknown."""
    return _ALIASES.get(str(name)) or Capability(name)


def _annotation(annotation: Any) -> str:
    if annotation is inspect.Parameter.empty or annotation is None:
        return ""
    if isinstance(annotation, str):
        return annotation
    return getattr(annotation, "__name__", None) or str(annotation).replace("typing.", "")


def _takes_var_keywords(factory: Callable[..., Any]) -> bool:
    try:
        return any(p.kind is p.VAR_KEYWORD for p in inspect.signature(factory).parameters.values())
    except (TypeError, ValueError):
        return True


def _option_problem(exc: pydantic.ValidationError, known: Iterable[ComponentOption]) -> str:
    first = exc.errors()[0]
    where = ".".join(str(part) for part in first["loc"]) or "options"
    if first["type"] == "extra_forbidden":
        listing = ", ".join(option.name for option in known) or "none"
        return f"no option {where!r}; its options: {listing}"
    return f"option {where}: {first['msg']} (got {first.get('input')!r})"


def _check_protocol(component: Component[Any], instance: object) -> None:
    from physplan.plugin.protocols import protocol_for

    protocol = protocol_for(component.kind)
    if not isinstance(instance, protocol):
        members = {name for name in vars(protocol) if not name.startswith("_")}
        members |= set(getattr(protocol, "__annotations__", {}))
        missing = sorted(name for name in members if not hasattr(instance, name))
        lacks = f"; it lacks {', '.join(missing)}" if missing else ""
        raise PluginError(
            f"{component.label} built a {type(instance).__name__}, which is not a {protocol.__name__}{lacks}"
        )


class Registry(Generic[T]):
    """The components of one kind. Plugins call :meth:`add`; the core looks up.

    Name clashes: a component of physplan's own distribution keeps its name
    whatever the other plugin is called (the other registration is reported as
    that plugin's error); between two third-party plugins the name is given to
    neither, and selecting it is an error naming both.
    """

    def __init__(self, kind: ComponentKind) -> None:
        if kind not in KINDS:
            raise ValueError(f"unknown component kind {kind!r}; kinds: {', '.join(KINDS)}")
        self.kind: ComponentKind = kind
        self._components: dict[str, Component[T]] = {}
        self._clashes: dict[str, tuple[str, ...]] = {}
        self._problems: list[tuple[str, str]] = []
        self._plugin = ""
        self._version = ""
        self._distribution = ""

    def bind(self, plugin: str, *, version: str = "", distribution: str = "") -> None:
        """Attribute the following :meth:`add` calls to ``plugin`` (the plugin manager does this)."""
        self._plugin = plugin
        self._version = version
        self._distribution = distribution

    def add(
        self,
        name: str,
        factory: Callable[..., T],
        *,
        description: str = "",
        capabilities: Iterable[str | Capability] = (),
        options: type[pydantic.BaseModel] | None = None,
        suffixes: Iterable[str] = (),
        kinds: Iterable[str] = (),
        unavailable: str = "",
    ) -> None:
        """Register ``factory`` under ``name``.

        :param name: how users select it (``--physics NAME``): no spaces, no upper case.
        :param factory: a class or callable returning the component; it takes the
            component's options as keyword arguments.
        :param description: one line for ``physplan plugins``.
        :param capabilities: what the component supports, from :class:`Capability`
            for this kind (``Capability.for_kind``).
        :param options: a pydantic model of the factory's keyword options: they are
            validated before the factory is called, and documented by ``physplan plugins``.
        :param suffixes: for a knowledge source, the file suffixes it reads (``".ttl"``).
        :param kinds: for a motion planner, the action kinds it plays out by name
            (beyond the kinds whose problem family its capabilities name).
        :param unavailable: why the component cannot be created here (listed, never a default).
        :raises PluginError: for a bad name, a non-callable factory, a capability
            this kind does not have, or suffixes on another kind.
        """
        where = f"plugin {self._plugin!r}" if self._plugin else "a plugin"
        if not isinstance(name, str) or not name or name != name.strip() or " " in name or name != name.lower():
            raise PluginError(f"{where}: invalid {self.kind} name {name!r} (lower case, no spaces)")
        if not callable(factory):
            raise PluginError(f"{where}: {self.kind} {name!r} factory is not callable")
        allowed = Capability.for_kind(self.kind)
        declared: set[Capability] = set()
        for capability in capabilities:
            try:
                value = _ALIASES.get(str(capability)) or Capability(capability)
            except ValueError:
                value = None
            if value is None or value not in allowed:
                listing = ", ".join(sorted(allowed)) or "none"
                raise PluginError(
                    f"{where}: {self.kind} {name!r} declares unknown capability {str(capability)!r}; "
                    f"a {self.kind} may declare: {listing}"
                )
            declared.add(value)
        suffix_set = frozenset(s.lower() for s in suffixes)
        if suffix_set and self.kind != "knowledge":
            raise PluginError(f"{where}: only knowledge sources declare file suffixes ({self.kind} {name!r})")
        kind_set = frozenset(kinds)
        if kind_set and self.kind != "motion":
            raise PluginError(
                f"{where}: only motion planners declare the action kinds they play ({self.kind} {name!r})"
            )
        for kind in kind_set:
            if not isinstance(kind, str) or not kind or kind != kind.lower() or " " in kind:
                raise PluginError(f"{where}: motion planner {name!r} declares an invalid action kind {kind!r}")
        if options is not None and not (isinstance(options, type) and issubclass(options, pydantic.BaseModel)):
            raise PluginError(f"{where}: {self.kind} {name!r} options must be a pydantic model class")
        component: Component[T] = Component(
            kind=self.kind,
            name=name,
            factory=factory,
            plugin=self._plugin,
            description=description,
            capabilities=frozenset(declared),
            version=self._version,
            distribution=self._distribution,
            options_model=options,
            suffixes=suffix_set,
            kinds=kind_set,
            unavailable=unavailable,
        )
        self._settle(component)

    def _settle(self, component: Component[T]) -> None:
        name = component.name
        if name in self._clashes:
            self._clashes[name] = (*self._clashes[name], component.plugin)
            return
        other = self._components.get(name)
        if other is None:
            self._components[name] = component
            return
        mine = component.distribution == BUNDLED_DISTRIBUTION
        theirs = other.distribution == BUNDLED_DISTRIBUTION
        if mine and not theirs:
            self._components[name] = component
            self._problems.append((other.plugin, f"{self.kind} {name!r} is physplan's own; this one is ignored"))
        elif theirs and not mine:
            self._problems.append((component.plugin, f"{self.kind} {name!r} is physplan's own; this one is ignored"))
        else:
            del self._components[name]
            self._clashes[name] = (other.plugin, component.plugin)
            for plugin in (other.plugin, component.plugin):
                self._problems.append((plugin, f"{self.kind} {name!r} is registered by more than one plugin"))

    @property
    def problems(self) -> list[tuple[str, str]]:
        """(plugin, what was wrong) for registrations that were refused (clashes)."""
        return list(self._problems)

    def get(self, name: str) -> Component[T]:
        """The component called ``name``.

        :raises ComponentNotFound: listing the installed names of this kind.
        :raises PluginError: if two third-party plugins registered ``name``.
        """
        try:
            return self._components[name]
        except KeyError:
            pass
        if name in self._clashes:
            plugins = " and ".join(repr(p) for p in sorted(self._clashes[name]))
            raise PluginError(
                f"{self.kind} {name!r} is registered by plugins {plugins}; uninstall one, or block one "
                "with PHYSPLAN_DISABLE_PLUGINS"
            )
        raise ComponentNotFound(self.kind, name, self._components)

    def names(self) -> list[str]:
        """Installed names, sorted."""
        return sorted(self._components)

    def __iter__(self) -> Iterator[Component[T]]:
        return iter(self._components[name] for name in self.names())

    def __contains__(self, name: object) -> bool:
        return name in self._components

    def __len__(self) -> int:
        return len(self._components)

    def describe(self) -> Mapping[str, Component[T]]:
        """Name → component, sorted by name."""
        return {name: self._components[name] for name in self.names()}


def as_component(component: Component[Any], protocol: type[T]) -> Component[T]:
    """``component`` typed as a factory of ``protocol`` (no runtime change)."""
    return cast(Component[T], component)
