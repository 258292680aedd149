"""Named components by kind: what the registration hooks fill in."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from typing import Any, Literal, get_args

from physplan.errors import CapabilityError, ComponentNotFound, PluginError

__all__ = ["KINDS", "Component", "ComponentKind", "Registry"]

ComponentKind = Literal["knowledge", "planner", "propagator", "motion", "cost"]
KINDS: tuple[ComponentKind, ...] = get_args(ComponentKind)
"""Every component kind, in pipeline order."""


@dataclass(frozen=True)
class Component:
    """A registered component: a factory with a name and what it supports."""

    kind: ComponentKind
    name: str
    factory: Callable[..., Any]
    plugin: str
    description: str = ""
    capabilities: frozenset[str] = field(default_factory=frozenset)
    version: str = ""

    def create(self, **options: Any) -> Any:
        """Build a fresh instance of the component."""
        return self.factory(**options)

    def require(self, *needed: str) -> None:
        """Raise :class:`CapabilityError` unless every capability in ``needed`` is declared."""
        missing = [c for c in needed if c not in self.capabilities]
        if missing:
            have = ", ".join(sorted(self.capabilities)) or "nothing"
            raise CapabilityError(
                f"{self.kind} {self.name!r} (plugin {self.plugin!r}) does not support {', '.join(missing)}; "
                f"it supports: {have}"
            )


class Registry:
    """The components of one kind. Plugins call :meth:`add`; the core looks up."""

    def __init__(self, kind: ComponentKind) -> None:
        if kind not in KINDS:
            raise ValueError(f"unknown component kind {kind!r}; kinds: {', '.join(KINDS)}")
        self.kind: ComponentKind = kind
        self._components: dict[str, Component] = {}
        self._plugin = ""
        self._version = ""

    def _bind(self, plugin: str, version: str) -> None:
        """Attribute the following :meth:`add` calls to ``plugin``."""
        self._plugin = plugin
        self._version = version

    def add(
        self,
        name: str,
        factory: Callable[..., Any],
        *,
        description: str = "",
        capabilities: Iterable[str] = (),
    ) -> None:
        """Register ``factory`` under ``name``.

        :param name: how users select it (``--physics NAME``); lower case, no spaces.
        :param factory: a class or callable returning the component.
        :param description: one line for ``physplan plugins``.
        :param capabilities: what the component supports.
        :raises PluginError: if the name is taken by another plugin.
        """
        if not name or name != name.strip() or " " in name:
            raise PluginError(f"plugin {self._plugin!r}: invalid {self.kind} name {name!r}")
        if not callable(factory):
            raise PluginError(f"plugin {self._plugin!r}: {self.kind} {name!r} factory is not callable")
        if name in self._components:
            other = self._components[name].plugin
            raise PluginError(f"{self.kind} {name!r} is registered by both plugin {other!r} and {self._plugin!r}")
        self._components[name] = Component(
            kind=self.kind,
            name=name,
            factory=factory,
            plugin=self._plugin,
            description=description,
            capabilities=frozenset(capabilities),
            version=self._version,
        )

    def get(self, name: str) -> Component:
        """The component called ``name``.

        :raises ComponentNotFound: listing the installed names of this kind.
        """
        try:
            return self._components[name]
        except KeyError:
            raise ComponentNotFound(self.kind, name, self._components) from None

    def names(self) -> list[str]:
        """Installed names, sorted."""
        return sorted(self._components)

    def __iter__(self) -> Iterator[Component]:
        return iter(self._components[name] for name in self.names())

    def __contains__(self, name: object) -> bool:
        return name in self._components

    def __len__(self) -> int:
        return len(self._components)
