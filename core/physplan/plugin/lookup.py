"""Choosing a component: the one function ``run``, ``execute``, ``plans``, ``graph`` and ``study`` use.

:func:`select` looks a component up by name (or the configured default,
:mod:`physplan.plugin.defaults`), refuses one that cannot be created on this
installation, and checks the capabilities the request needs *before* anything
is called, with an error that states the request and lists what is installed
with what it supports.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING, Any, Literal, overload

from physplan.errors import CapabilityError, NotAvailableError
from physplan.plugin.defaults import default_component
from physplan.plugin.manager import get_plugin_manager
from physplan.plugin.registry import Component, ComponentKind, capability_of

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

__all__ = ["select"]


@overload
def select(
    kind: Literal["knowledge"], name: str | None = None, *, needs: Iterable[str] = (), purpose: str = ""
) -> Component[KnowledgeSource]: ...
@overload
def select(
    kind: Literal["planner"], name: str | None = None, *, needs: Iterable[str] = (), purpose: str = ""
) -> Component[TaskPlanner]: ...
@overload
def select(
    kind: Literal["propagator"], name: str | None = None, *, needs: Iterable[str] = (), purpose: str = ""
) -> Component[Propagator]: ...
@overload
def select(
    kind: Literal["motion"], name: str | None = None, *, needs: Iterable[str] = (), purpose: str = ""
) -> Component[MotionPlanner]: ...
@overload
def select(
    kind: Literal["cost"], name: str | None = None, *, needs: Iterable[str] = (), purpose: str = ""
) -> Component[CostModel]: ...
@overload
def select(
    kind: Literal["executor"], name: str | None = None, *, needs: Iterable[str] = (), purpose: str = ""
) -> Component[Executor]: ...
@overload
def select(
    kind: Literal["action"], name: str | None = None, *, needs: Iterable[str] = (), purpose: str = ""
) -> Component[ActionKind]: ...
@overload
def select(
    kind: Literal["scenario"], name: str | None = None, *, needs: Iterable[str] = (), purpose: str = ""
) -> Component[ScenarioFile]: ...
@overload
def select(
    kind: Literal["family"], name: str | None = None, *, needs: Iterable[str] = (), purpose: str = ""
) -> Component[ScenarioFamily]: ...
def select(
    kind: ComponentKind, name: str | None = None, *, needs: Iterable[str] = (), purpose: str = ""
) -> Component[Any]:
    """The component of ``kind`` called ``name`` (default: the configured one), checked for ``needs``.

    :param needs: capabilities the request needs (:class:`~physplan.plugin.registry.Capability` values).
    :param purpose: what they are needed for, for the error message ("scenario 'two-rooms'").
    :raises ComponentNotFound: for an unknown name, listing the installed ones.
    :raises NotAvailableError: for a component that is not available on this installation.
    :raises CapabilityError: when it lacks a needed capability; the message lists
        the installed components of the kind that have them.
    """
    registry = get_plugin_manager().registry(kind)
    component = registry.get(default_component(kind) if name is None else name)
    if component.unavailable:
        working = ", ".join(c.name for c in registry if not c.unavailable) or "none"
        raise NotAvailableError(
            f"{component.label} is not available here: {component.unavailable}; available: {working}"
        )
    wanted = sorted({capability_of(c) for c in needs})
    missing = [c for c in wanted if c not in component.capabilities]
    if missing:
        fitting = [c.name for c in registry if not c.unavailable and all(w in c.capabilities for w in wanted)]
        request = f"{purpose} needs" if purpose else "the request needs"
        instead = f"; installed {kind}s that do: {', '.join(fitting)}" if fitting else f"; no installed {kind} does"
        have = ", ".join(sorted(component.capabilities)) or "nothing"
        raise CapabilityError(
            f"{request} {', '.join(wanted)}: {component.label} does not support {', '.join(missing)} "
            f"(it supports {have}){instead}"
        )
    return component
