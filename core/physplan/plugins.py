"""The plugin manager: discovery, isolation of broken plugins, component lookup.

Plugins are found through one entry-point group, ``physplan``; the bundled ones
are published there like any third-party plugin, and nothing in the core names
them. Loading is lazy: importing :mod:`physplan` loads no plugin; the first
lookup of a component does.

Environment switches:

``PHYSPLAN_PLUGINS``
    Comma-separated allow-list of entry-point names. When set (even empty),
    only those plugins are loaded.
``PHYSPLAN_DISABLE_PLUGINS``
    Comma-separated block-list of entry-point names.
"""

from __future__ import annotations

import importlib.metadata
import os
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

import pluggy

from physplan import hookspecs
from physplan.errors import PluginLoadError
from physplan.registry import KINDS, Component, ComponentKind, Registry

__all__ = [
    "ALLOW_ENV",
    "BLOCK_ENV",
    "PluginInfo",
    "PluginManager",
    "get_plugin_manager",
    "use_plugin_manager",
]

ALLOW_ENV = "PHYSPLAN_PLUGINS"
BLOCK_ENV = "PHYSPLAN_DISABLE_PLUGINS"

_HOOKS: dict[ComponentKind, str] = {
    "knowledge": "physplan_register_knowledge_sources",
    "planner": "physplan_register_task_planners",
    "propagator": "physplan_register_propagators",
    "motion": "physplan_register_motion_planners",
    "cost": "physplan_register_cost_models",
}


@dataclass
class PluginInfo:
    """What ``physplan plugins`` shows about one plugin."""

    name: str
    distribution: str = ""
    version: str = ""
    hooks: list[str] = field(default_factory=list)
    components: dict[str, list[str]] = field(default_factory=dict)
    errors: list[str] = field(default_factory=list)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {
            "name": self.name,
            "distribution": self.distribution,
            "version": self.version,
            "hooks": sorted(self.hooks),
            "components": {kind: sorted(names) for kind, names in sorted(self.components.items())},
            "errors": list(self.errors),
        }


def _names(value: str | None) -> set[str] | None:
    if value is None:
        return None
    return {part.strip() for part in value.split(",") if part.strip()}


class PluginManager:
    """A typed facade over :class:`pluggy.PluginManager` for physplan's hooks.

    :param entry_points: discover plugins in the ``physplan`` entry-point group.
    """

    def __init__(self, *, entry_points: bool = True) -> None:
        self._pm = pluggy.PluginManager(hookspecs.PROJECT)
        self._pm.add_hookspecs(hookspecs)
        self._use_entry_points = entry_points
        self._loaded = False
        self._registries: dict[ComponentKind, Registry] = {}
        self._errors: dict[str, list[PluginLoadError]] = {}
        self._distributions: dict[str, tuple[str, str]] = {}

    # -- loading ------------------------------------------------------------

    def register(self, plugin: object, name: str, *, distribution: str = "", version: str = "") -> None:
        """Register a plugin object directly (tests, embedding applications).

        :raises PluginLoadError: if its hooks do not match physplan's hookspecs.
        """
        self._register(plugin, name, distribution or None)
        if distribution:
            self._distributions[name] = (distribution, version)
        self._registries.clear()

    def unregister(self, name: str) -> None:
        """Remove the plugin registered under ``name``."""
        plugin = self._pm.get_plugin(name)
        if plugin is not None:
            self._pm.unregister(plugin, name=name)
        self._registries.clear()

    def _register(self, plugin: object, name: str, distribution: str | None) -> None:
        try:
            self._pm.register(plugin, name=name)
        except (pluggy.PluginValidationError, ValueError) as exc:
            raise PluginLoadError(name, distribution, str(exc)) from exc
        try:
            self._pm.check_pending()
        except pluggy.PluginValidationError as exc:
            self._pm.unregister(plugin, name=name)
            raise PluginLoadError(name, distribution, str(exc)) from exc

    def load(self) -> None:
        """Discover and register the entry-point plugins (once)."""
        if self._loaded:
            return
        self._loaded = True
        if not self._use_entry_points:
            return
        allow = _names(os.environ.get(ALLOW_ENV))
        block = _names(os.environ.get(BLOCK_ENV)) or set()
        entry_points = sorted(importlib.metadata.entry_points(group=hookspecs.PROJECT), key=lambda ep: ep.name)
        for ep in entry_points:
            if ep.name in block or (allow is not None and ep.name not in allow):
                continue
            if self._pm.get_plugin(ep.name) is not None:
                continue
            dist = ep.dist.name if ep.dist is not None else None
            try:
                plugin = ep.load()
            except Exception as exc:  # any import-time failure of a third-party module
                self._record(PluginLoadError(ep.name, dist, f"{type(exc).__name__}: {exc}"))
                continue
            try:
                self._register(plugin, ep.name, dist)
            except PluginLoadError as exc:
                self._record(exc)
                continue
            if ep.dist is not None:
                self._distributions[ep.name] = (ep.dist.name, ep.dist.version)

    def _record(self, error: PluginLoadError) -> None:
        self._errors.setdefault(error.plugin, []).append(error)

    # -- components ---------------------------------------------------------

    def registry(self, kind: ComponentKind) -> Registry:
        """Every component of ``kind``, registered by every loaded plugin.

        Each plugin's hook runs on its own: one that raises is reported in
        :attr:`errors` and the others' components stay available.
        """
        self.load()
        if kind in self._registries:
            return self._registries[kind]
        registry = Registry(kind)
        hook = getattr(self._pm.hook, _HOOKS[kind])
        for impl in sorted(hook.get_hookimpls(), key=lambda i: i.plugin_name):
            dist, version = self._distributions.get(impl.plugin_name, ("", ""))
            registry._bind(impl.plugin_name, version)
            try:
                impl.function(*({"registry": registry}[arg] for arg in impl.argnames))
            except Exception as exc:  # a plugin's bug must not take the others down
                reason = f"{_HOOKS[kind]} raised {type(exc).__name__}: {exc}"
                self._record(PluginLoadError(impl.plugin_name, dist or None, reason))
        self._registries[kind] = registry
        return registry

    def component(self, kind: ComponentKind, name: str) -> Component:
        """The component of ``kind`` called ``name``.

        :raises ComponentNotFound: with the installed names of that kind.
        """
        return self.registry(kind).get(name)

    @property
    def errors(self) -> list[PluginLoadError]:
        """Load and registration errors so far."""
        return [error for errors in self._errors.values() for error in errors]

    def plugins(self) -> list[PluginInfo]:
        """Every plugin that loaded or tried to, with its components, sorted by name."""
        for kind in KINDS:
            self.registry(kind)
        infos: dict[str, PluginInfo] = {}
        for name, plugin in self._pm.list_name_plugin():
            dist, version = self._distributions.get(name, ("", ""))
            info = PluginInfo(name=name, distribution=dist, version=version)
            for impl in self._pm.get_hookcallers(plugin) or []:
                info.hooks.append(impl.name)
            infos[name] = info
        for dist_plugin, facade in self._pm.list_plugin_distributions():
            plugin_name = self._pm.get_name(dist_plugin)
            if plugin_name is not None and plugin_name in infos and not infos[plugin_name].distribution:
                infos[plugin_name].distribution = facade.metadata["name"]
                infos[plugin_name].version = facade.version
        for kind in KINDS:
            for component in self._registries[kind]:
                info = infos.setdefault(component.plugin, PluginInfo(name=component.plugin))
                info.components.setdefault(kind, []).append(component.name)
        for failed, errors in self._errors.items():
            if failed not in infos:
                infos[failed] = PluginInfo(name=failed, distribution=errors[0].distribution or "")
            infos[failed].errors.extend(e.reason for e in errors)
        return [infos[name] for name in sorted(infos)]


_current: PluginManager | None = None


def get_plugin_manager() -> PluginManager:
    """The process-wide plugin manager (created on first use, loaded lazily)."""
    global _current
    if _current is None:
        _current = PluginManager()
    return _current


@contextmanager
def use_plugin_manager(manager: PluginManager) -> Iterator[PluginManager]:
    """Make ``manager`` the process-wide one for the duration of the block."""
    global _current
    previous = _current
    _current = manager
    try:
        yield manager
    finally:
        _current = previous
