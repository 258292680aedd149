"""The exceptions physplan raises.

Every error physplan raises on purpose is a :class:`PhysplanError`; the CLI
turns one into a single line on stderr and exit status 2. Outcomes of planning
(no path found, an object too heavy to push) are *not* errors: they are values
of :class:`physplan.ActionStatus`.

The hierarchy::

    PhysplanError
    ├── ScenarioError              a scenario file is missing, malformed or inconsistent
    │   └── ScenarioValidationError    several problems at once (``physplan validate``)
    ├── DomainError                a task-level domain or problem is ill-formed
    ├── PluginError
    │   ├── PluginLoadError        a plugin failed to import or register
    │   ├── ComponentNotFound      (also a LookupError) no component of that kind and name
    │   └── ComponentError         a component raised, returned something invalid, or hung
    ├── CapabilityError            a component cannot do what was asked of it
    ├── PhysicsError               (also a ValueError) a state, control or world the engine cannot take
    ├── PlanningError              a planner was called with an impossible request
    ├── NotAvailableError          a feature that no installed component provides yet
    ├── ReportError                a report file is missing, malformed or of another schema version
    └── WorkLimitError             a request for more work than a documented limit (physplan.work_limits)
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

__all__ = [
    "CapabilityError",
    "ComponentError",
    "ComponentNotFound",
    "DomainError",
    "NotAvailableError",
    "PhysicsError",
    "PhysplanError",
    "PlanningError",
    "PluginError",
    "PluginLoadError",
    "ReportError",
    "ScenarioError",
    "ScenarioValidationError",
    "WorkLimitError",
]


class PhysplanError(Exception):
    """Base class of every error physplan raises on purpose.

    The message is one line a user can act on: what happened, where, and what
    to do about it.
    """


class ScenarioError(PhysplanError):
    """A scenario cannot be read or makes no physical sense.

    :param message: what is wrong.
    :param source: the file (or bundled name) the problem is in.
    :param element: the offending element (an IRI, a name, a line), if known.
    """

    def __init__(self, message: str, *, source: str | None = None, element: str | None = None) -> None:
        self.source = source
        self.element = element
        self.detail = message
        parts = []
        if source:
            parts.append(str(source))
        if element:
            parts.append(str(element))
        prefix = ": ".join(parts)
        super().__init__(f"{prefix}: {message}" if prefix else message)


class ScenarioValidationError(ScenarioError):
    """A scenario has one or more problems; ``problems`` holds one line each."""

    def __init__(self, problems: Sequence[str], *, source: str | None = None) -> None:
        self.problems = tuple(problems)
        count = len(self.problems)
        first = self.problems[0] if self.problems else "invalid scenario"
        plural = "s" if count > 2 else ""
        more = f" (and {count - 1} more problem{plural}; run 'physplan validate')" if count > 1 else ""
        super().__init__(f"{first}{more}", source=source)


class DomainError(PhysplanError):
    """A planning domain or problem is ill-formed (unknown predicate, wrong arity...)."""


class PluginError(PhysplanError):
    """Something is wrong with a plugin or a component it provides."""


class PluginLoadError(PluginError):
    """A plugin failed to import or to register its components.

    :param plugin: the entry-point name of the plugin.
    :param distribution: the distribution that ships it, if known.
    :param reason: why it failed.
    """

    def __init__(self, plugin: str, distribution: str | None, reason: str) -> None:
        self.plugin = plugin
        self.distribution = distribution
        self.reason = reason
        dist = f" from dist {distribution}" if distribution else ""
        super().__init__(f"physplan failed to load plugin {plugin!r}{dist}: {reason}")


class ComponentNotFound(PluginError, LookupError):
    """No component of the requested kind has that name.

    :param kind: the component kind (``"propagator"``, ``"planner"``...).
    :param name: the name that was asked for.
    :param installed: the names that are installed for that kind.
    """

    def __init__(self, kind: str, name: str, installed: Iterable[str]) -> None:
        self.kind = kind
        self.name = name
        self.installed = tuple(sorted(installed))
        listing = ", ".join(self.installed) if self.installed else "none"
        super().__init__(f"unknown {kind} {name!r}; installed: {listing}")

    def __str__(self) -> str:  # LookupError would otherwise quote the message
        return str(self.args[0])


class ComponentError(PluginError):
    """A component misbehaved: it raised, returned something that breaks its protocol, or did not finish.

    The message names the component (kind, name and plugin) and what it did.
    """


class CapabilityError(PhysplanError):
    """A component was asked for something it does not declare it supports."""


class PhysicsError(PhysplanError, ValueError):
    """A state, control, duration or world that a physics engine cannot take."""


class PlanningError(PhysplanError):
    """A planner was called with a request it cannot honour (not an outcome)."""


class NotAvailableError(PhysplanError):
    """The feature exists in the API but no installed component provides it yet."""


class ReportError(PhysplanError):
    """A JSON report cannot be read back: no such file, not JSON, another schema version, or a bad element.

    The message names the file and, where one is at fault, the element (``plans[1].actions[0].status``).
    """


class WorkLimitError(PhysplanError):
    """A request for more work than a documented limit allows (:mod:`physplan.work_limits`).

    The message names the request, the amount, the limit and the environment
    variable that raises it (``PHYSPLAN_LIMIT_GRAPH_LEVELS``). A task planner
    that grounds raises it when it passes :attr:`physplan.PlanLimits.max_ground_actions`.
    """
