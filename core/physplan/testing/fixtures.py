"""Fixtures to register throw-away plugins and to run the CLI."""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence

import pytest
from click.testing import CliRunner, Result

from physplan.plugin.manager import PluginManager, use_plugin_manager

__all__ = ["PluginSandbox", "physplan_cli", "plugin_sandbox"]


class PluginSandbox:
    """A fresh plugin manager made current for one test.

    :param entry_points: also load the installed entry-point plugins.
    """

    def __init__(self, *, entry_points: bool) -> None:
        self.manager = PluginManager(entry_points=entry_points)

    def register(self, plugin: object, name: str | None = None) -> object:
        """Register ``plugin`` (a module, class instance or namespace of hookimpls)."""
        self.manager.register(plugin, name or getattr(plugin, "__name__", None) or repr(plugin))
        return plugin


@pytest.fixture
def plugin_sandbox() -> Iterator[Callable[..., PluginSandbox]]:
    """Factory for a :class:`PluginSandbox`; the previous plugin manager comes back after the test.

    ``sandbox = plugin_sandbox(entry_points=False)`` gives an empty manager.
    """
    stack: list[object] = []

    def make(*, entry_points: bool = False) -> PluginSandbox:
        sandbox = PluginSandbox(entry_points=entry_points)
        context = use_plugin_manager(sandbox.manager)
        context.__enter__()
        stack.append(context)
        return sandbox

    yield make
    while stack:
        stack.pop().__exit__(None, None, None)  # type: ignore[attr-defined]


@pytest.fixture
def physplan_cli() -> Callable[..., Result]:
    """Run the ``physplan`` CLI in-process: ``physplan_cli("plugins", "--json")``.

    stdout and stderr are kept apart (``result.stdout``, ``result.stderr``).
    """
    from physplan.cli import cli

    def invoke(*args: str, input: str | None = None, env: dict[str, str] | None = None) -> Result:
        runner = CliRunner()
        argv: Sequence[str] = [str(a) for a in args]
        return runner.invoke(cli, argv, input=input, env=env, catch_exceptions=True, prog_name="physplan")

    return invoke
