"""The plugin manager: discovery, containment of broken plugins, component lookup.

Plugins are found through one entry-point group, ``physplan``; the bundled ones
are published there like any third-party plugin, and nothing in the core names
them. Loading is lazy: importing :mod:`physplan` loads no plugin; the first
lookup of a component does.

Containment. A plugin cannot take the others (or physplan) down:

- its import runs with a time limit (``PHYSPLAN_PLUGIN_TIMEOUT`` seconds,
  default 30); an exception, ``SystemExit`` or ``KeyboardInterrupt`` raised by
  the import, and anything it prints (to Python's or the C library's stdout
  and stderr) are caught and reported as that plugin's error by
  ``physplan plugins``, so ``physplan run --json -`` stays clean JSON;
- each of its hook implementations runs through a thin wrapper that tells the
  registry who is registering and records an exception as that plugin's
  error; pluggy itself calls the implementations, so ``tryfirst``,
  ``trylast`` and ``wrapper=True`` hook implementations work as in pluggy;
- a name it registers that physplan's own distribution also registers stays
  physplan's (see :class:`~physplan.plugin.registry.Registry`).

Environment switches:

``PHYSPLAN_PLUGINS``
    Comma-separated allow-list of entry-point names. When set (even empty),
    only those plugins are loaded.
``PHYSPLAN_DISABLE_PLUGINS``
    Comma-separated block-list of entry-point names.
``PHYSPLAN_PLUGIN_TIMEOUT``
    Seconds a plugin's import may take (default 30; 0 for no limit).
"""

from __future__ import annotations

import functools
import importlib.metadata
import inspect
import io
import os
import sys
import tempfile
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager, redirect_stderr, redirect_stdout
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal, overload

import pluggy

from physplan.errors import PluginError, PluginLoadError
from physplan.plugin import hookspecs
from physplan.plugin.registry import KINDS, Component, ComponentKind, Registry

if TYPE_CHECKING:
    from physplan.plugin.protocols import (
        ActionKind,
        CostModel,
        Executor,
        KnowledgeSource,
        MotionPlanner,
        Propagator,
        ScenarioFamily,
        ScenarioFile,
        TaskPlanner,
    )

__all__ = [
    "ALLOW_ENV",
    "BLOCK_ENV",
    "TIMEOUT_ENV",
    "PluginInfo",
    "PluginManager",
    "get_plugin_manager",
    "use_plugin_manager",
]

ALLOW_ENV = "PHYSPLAN_PLUGINS"
BLOCK_ENV = "PHYSPLAN_DISABLE_PLUGINS"
TIMEOUT_ENV = "PHYSPLAN_PLUGIN_TIMEOUT"
_DEFAULT_TIMEOUT = 30.0


@dataclass
class PluginInfo:
    """What ``physplan plugins`` shows about one plugin."""

    name: str
    distribution: str = ""
    version: str = ""
    hooks: list[str] = field(default_factory=list)
    components: dict[str, list[str]] = field(default_factory=dict)
    errors: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {
            "name": self.name,
            "distribution": self.distribution,
            "version": self.version,
            "hooks": sorted(self.hooks),
            "components": {kind: sorted(names) for kind, names in sorted(self.components.items())},
            "errors": list(self.errors),
            "warnings": list(self.warnings),
        }


def _names(value: str | None) -> set[str] | None:
    if value is None:
        return None
    return {part.strip() for part in value.split(",") if part.strip()}


def _timeout() -> float | None:
    text = os.environ.get(TIMEOUT_ENV, "").strip()
    if not text:
        return _DEFAULT_TIMEOUT
    try:
        value = float(text)
    except ValueError:
        raise PluginError(f"{TIMEOUT_ENV} must be a number of seconds, got {text!r}") from None
    return None if value <= 0 else value


class _Printed:
    """Everything written to stdout/stderr (Python's and the C library's) inside the block."""

    def __init__(self) -> None:
        self.text = ""

    @contextmanager
    def capture(self) -> Iterator[None]:
        python = io.StringIO()
        saved: list[tuple[int, int]] = []
        with tempfile.TemporaryFile(mode="w+b") as sink:
            for fd in (1, 2):
                try:
                    sys.stdout.flush() if fd == 1 else sys.stderr.flush()
                    saved.append((fd, os.dup(fd)))
                    os.dup2(sink.fileno(), fd)
                except (OSError, ValueError, AttributeError):  # no such descriptor (embedded interpreters)
                    continue
            try:
                with redirect_stdout(python), redirect_stderr(python):
                    yield
            finally:
                for fd, copy in saved:
                    os.dup2(copy, fd)
                    os.close(copy)
                sink.seek(0)
                raw = sink.read().decode("utf-8", errors="replace")
                self.text = (python.getvalue() + raw).strip()


class PluginManager:
    """A typed facade over :class:`pluggy.PluginManager` for physplan's hooks.

    :param entry_points: discover plugins in the ``physplan`` entry-point group.
    """

    def __init__(self, *, entry_points: bool = True) -> None:
        self._pm = pluggy.PluginManager(hookspecs.PROJECT)
        self._pm.add_hookspecs(hookspecs)
        self._hooks = hookspecs.registration_hooks()
        self._use_entry_points = entry_points
        self._loaded = False
        self._registries: dict[ComponentKind, Registry[Any]] = {}
        self._errors: dict[str, list[PluginLoadError]] = {}
        self._warnings: dict[str, list[str]] = {}
        self._distributions: dict[str, tuple[str, str]] = {}
        self._current: Registry[Any] | None = None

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
        contained = self._contain(plugin, name)
        try:
            self._pm.register(contained, name=name)
        except (pluggy.PluginValidationError, ValueError) as exc:
            raise PluginLoadError(name, distribution, " ".join(str(exc).split())) from exc
        try:
            self._pm.check_pending()
        except pluggy.PluginValidationError as exc:
            self._pm.unregister(contained, name=name)
            raise PluginLoadError(name, distribution, " ".join(str(exc).split())) from exc

    def _contain(self, plugin: object, name: str) -> object:
        """A stand-in for ``plugin`` whose hook implementations bind the registry and contain errors.

        Only attributes marked with :data:`~physplan.hookimpl` are wrapped (with
        their markers, so pluggy orders and validates them as the originals).
        Unmarked ``physplan_*`` attributes are kept, so pluggy's check for
        misspelt hooks still sees them.
        """
        marker = hookspecs.PROJECT + "_impl"
        members: dict[str, Any] = {}
        for attr in dir(plugin):
            try:
                value = inspect.getattr_static(plugin, attr)
            except AttributeError:
                continue
            if isinstance(value, staticmethod | classmethod):
                value = getattr(plugin, attr)
            elif inspect.isfunction(value) and not inspect.ismodule(plugin) and not isinstance(plugin, type):
                value = getattr(plugin, attr)  # bound method of an instance plugin
            if not callable(value):
                continue
            if getattr(value, marker, None) is not None:
                members[attr] = self._isolated(value, name)
            elif attr.startswith("physplan_"):
                members[attr] = value
        return _ContainedPlugin(name, plugin, members)

    def _isolated(self, function: Callable[..., Any], plugin: str) -> Callable[..., Any]:
        opts = getattr(function, hookspecs.PROJECT + "_impl", {}) or {}
        manager = self

        def bind() -> None:
            if manager._current is not None:
                dist, version = manager._distributions.get(plugin, ("", ""))
                manager._current.bind(plugin, version=version, distribution=dist)

        if opts.get("wrapper") or opts.get("hookwrapper"):

            @functools.wraps(function)
            def wrapper(*args: Any, **kwargs: Any) -> Any:
                # Re-bind whenever the wrapper's own code runs: before its yield and after it resumes.
                inner = function(*args, **kwargs)
                bind()
                first = next(inner)
                try:
                    sent = yield first
                except BaseException as exc:
                    bind()
                    try:
                        inner.throw(exc)
                    except StopIteration as stop:
                        return stop.value
                    raise RuntimeError(f"hook wrapper of plugin {plugin!r} yielded twice") from None
                bind()
                try:
                    inner.send(sent)
                except StopIteration as stop:
                    return stop.value
                raise RuntimeError(f"hook wrapper of plugin {plugin!r} yielded twice")

            return wrapper

        @functools.wraps(function)
        def contained(*args: Any, **kwargs: Any) -> Any:
            bind()
            try:
                return function(*args, **kwargs)
            except Exception as exc:  # a plugin's bug must not take the others down
                hook = getattr(function, "__name__", "hook")
                dist = manager._distributions.get(plugin, ("", ""))[0] or None
                manager._record(PluginLoadError(plugin, dist, f"{hook} raised {type(exc).__name__}: {exc}"))
                return None

        return contained

    def load(self) -> None:
        """Discover and register the entry-point plugins (once)."""
        if self._loaded:
            return
        self._loaded = True
        if not self._use_entry_points:
            return
        allow = _names(os.environ.get(ALLOW_ENV))
        block = _names(os.environ.get(BLOCK_ENV)) or set()
        limit = _timeout()
        entry_points = sorted(importlib.metadata.entry_points(group=hookspecs.PROJECT), key=lambda ep: ep.name)
        identities: dict[int, tuple[str, str]] = {}
        for ep in entry_points:
            if ep.name in block or (allow is not None and ep.name not in allow):
                continue
            if self._pm.get_plugin(ep.name) is not None:
                continue
            dist = None
            if ep.dist is not None:
                self._distributions[ep.name] = _identity(ep.dist, identities)
                dist = self._distributions[ep.name][0]
            try:
                plugin, printed = _import(ep, dist, limit)
                if printed:
                    first = printed.splitlines()[0][:160]
                    self._warnings.setdefault(ep.name, []).append(f"printed at import (contained): {first!r}")
                self._register(plugin, ep.name, dist)
            except PluginLoadError as exc:
                self._record(PluginLoadError(ep.name, dist, exc.reason))

    def _record(self, error: PluginLoadError) -> None:
        self._errors.setdefault(error.plugin, []).append(error)

    # -- components ---------------------------------------------------------

    @overload
    def registry(self, kind: Literal["knowledge"]) -> Registry[KnowledgeSource]: ...
    @overload
    def registry(self, kind: Literal["planner"]) -> Registry[TaskPlanner]: ...
    @overload
    def registry(self, kind: Literal["propagator"]) -> Registry[Propagator]: ...
    @overload
    def registry(self, kind: Literal["motion"]) -> Registry[MotionPlanner]: ...
    @overload
    def registry(self, kind: Literal["cost"]) -> Registry[CostModel]: ...
    @overload
    def registry(self, kind: Literal["executor"]) -> Registry[Executor]: ...
    @overload
    def registry(self, kind: Literal["action"]) -> Registry[ActionKind]: ...
    @overload
    def registry(self, kind: Literal["scenario"]) -> Registry[ScenarioFile]: ...
    @overload
    def registry(self, kind: Literal["family"]) -> Registry[ScenarioFamily]: ...
    @overload
    def registry(self, kind: ComponentKind) -> Registry[Any]: ...
    def registry(self, kind: ComponentKind) -> Registry[Any]:
        """Every component of ``kind``, registered by every loaded plugin (through pluggy's hook call)."""
        self.load()
        if kind in self._registries:
            return self._registries[kind]
        registry: Registry[Any] = Registry(kind)
        hook = getattr(self._pm.hook, self._hooks[kind])
        self._current = registry
        try:
            hook(registry=registry)
        except Exception as exc:  # only a hook *wrapper* can get here: plain implementations are contained
            plugins = sorted({impl.plugin_name for impl in hook.get_hookimpls() if impl.wrapper or impl.hookwrapper})
            for plugin in plugins:
                dist = self._distributions.get(plugin, ("", ""))[0] or None
                reason = f"{self._hooks[kind]} wrapper raised {type(exc).__name__}: {exc}"
                self._record(PluginLoadError(plugin, dist, reason))
        finally:
            self._current = None
        for plugin, problem in registry.problems:
            self._record(PluginLoadError(plugin, self._distributions.get(plugin, ("", ""))[0] or None, problem))
        self._registries[kind] = registry
        return registry

    @overload
    def component(self, kind: Literal["knowledge"], name: str) -> Component[KnowledgeSource]: ...
    @overload
    def component(self, kind: Literal["planner"], name: str) -> Component[TaskPlanner]: ...
    @overload
    def component(self, kind: Literal["propagator"], name: str) -> Component[Propagator]: ...
    @overload
    def component(self, kind: Literal["motion"], name: str) -> Component[MotionPlanner]: ...
    @overload
    def component(self, kind: Literal["cost"], name: str) -> Component[CostModel]: ...
    @overload
    def component(self, kind: Literal["executor"], name: str) -> Component[Executor]: ...
    @overload
    def component(self, kind: Literal["action"], name: str) -> Component[ActionKind]: ...
    @overload
    def component(self, kind: Literal["scenario"], name: str) -> Component[ScenarioFile]: ...
    @overload
    def component(self, kind: Literal["family"], name: str) -> Component[ScenarioFamily]: ...
    @overload
    def component(self, kind: ComponentKind, name: str) -> Component[Any]: ...
    def component(self, kind: ComponentKind, name: str) -> Component[Any]:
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
            for caller in self._pm.get_hookcallers(plugin) or []:
                info.hooks.append(caller.name)
            infos[name] = info
        for kind in KINDS:
            for component in self._registries[kind]:
                info = infos.setdefault(component.plugin, PluginInfo(name=component.plugin))
                info.components.setdefault(kind, []).append(component.name)
        for failed, errors in self._errors.items():
            if failed not in infos:
                dist, version = self._distributions.get(failed, (errors[0].distribution or "", ""))
                infos[failed] = PluginInfo(name=failed, distribution=dist, version=version)
            infos[failed].errors.extend(e.reason for e in errors)
        for name, warnings in self._warnings.items():
            infos.setdefault(name, PluginInfo(name=name)).warnings.extend(warnings)
        return [infos[name] for name in sorted(infos)]


class _ContainedPlugin:
    """What pluggy registers in a plugin's place: its hook implementations, contained."""

    def __init__(self, name: str, plugin: object, members: dict[str, Any]) -> None:
        self.__dict__.update(members)
        self._physplan_name = name
        self._physplan_plugin = plugin

    def __repr__(self) -> str:
        return f"<physplan plugin {self._physplan_name!r}: {self._physplan_plugin!r}>"


def _identity(dist: importlib.metadata.Distribution, seen: dict[int, tuple[str, str]]) -> tuple[str, str]:
    """A distribution's (name, version), read once per distribution.

    ``Distribution.name`` and ``.version`` each parse the whole metadata file
    again, and they were read for every entry point (the ten bundled plugins are
    one distribution): reading it once per distribution took the scan from 31 to 20 ms.
    """
    key = id(dist)
    if key not in seen:
        metadata = dist.metadata
        seen[key] = (str(metadata["Name"] or ""), str(metadata["Version"] or ""))
    return seen[key]


def _import(ep: importlib.metadata.EntryPoint, dist: str | None, limit: float | None) -> tuple[object, str]:
    """``ep.load()`` with its exceptions, exits, interrupts and output contained, within ``limit`` seconds.

    :param dist: the distribution's name, for the error.
    :returns: the plugin object and what its import printed.
    :raises PluginLoadError: for an import that raised, exited or did not finish in time.
    """
    result: dict[str, Any] = {}
    printed = _Printed()

    def target() -> None:
        try:
            result["plugin"] = ep.load()
        except BaseException as exc:  # SystemExit and KeyboardInterrupt from a plugin are its failure, not ours
            result["error"] = exc

    with printed.capture():
        if limit is None:
            target()
        else:
            thread = threading.Thread(target=target, name=f"physplan-import-{ep.name}", daemon=True)
            thread.start()
            thread.join(limit)
            if thread.is_alive():
                result["error"] = TimeoutError(f"its import did not finish within {limit:g} s ({TIMEOUT_ENV})")
    error = result.get("error")
    if error is not None:
        kind = type(error).__name__
        detail = str(error) if not isinstance(error, SystemExit) else f"exit status {error.code!r}"
        reason = f"{kind}: {detail}" if not isinstance(error, TimeoutError) else detail
        raise PluginLoadError(ep.name, dist, reason)
    return result["plugin"], printed.text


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
