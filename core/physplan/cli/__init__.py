"""The ``physplan`` command line: thin click commands over the library.

Each command group lives in its own module and attaches itself to :data:`cli`.
A :class:`~physplan.PhysplanError` anywhere becomes one line on stderr and
exit status 2.
"""

from __future__ import annotations

import importlib
import os
import sys
from typing import Any

import click

from physplan.errors import PhysplanError

__all__ = ["cli", "main"]


class HandledError(click.ClickException):
    """A :class:`PhysplanError` as the CLI reports it: one line, exit status 2."""

    exit_code = 2

    def show(self, file: Any = None) -> None:
        click.echo(f"physplan: error: {self.format_message()}", err=True)


def _one_line(exc: click.UsageError) -> HandledError:
    where = exc.ctx.command_path if exc.ctx is not None else "physplan"
    return HandledError(f"{where}: {exc.format_message()} (see '{where} --help')")


_HELP_ERRORS = tuple(
    getattr(click.exceptions, name) for name in ("NoArgsIsHelpError",) if hasattr(click.exceptions, name)
)


# Command name → the module that defines it. Modules are imported when their command
# is used (or when every command is listed), so ``physplan plans`` does not load the
# physics engines, the plotting stack or the OWL reader that other commands need.
_COMMAND_MODULES = {
    "execute": "_execute",
    "export-pddl": "_knowledge",
    "graph": "_plans",
    "plans": "_plans",
    "plugins": "_info",
    "run": "_run",
    "scenarios": "_info",
    "show": "_knowledge",
    "sim": "_sim",
    "validate": "_knowledge",
}


class PhysplanGroup(click.Group):
    """A click group that reports physplan errors and usage errors as one line, exit 2.

    Its commands are imported on first use (see ``_COMMAND_MODULES``); reading
    ``commands`` imports all of them.
    """

    @property  # type: ignore[override]
    def commands(self) -> dict[str, click.Command]:
        for module in dict.fromkeys(_COMMAND_MODULES.values()):
            importlib.import_module(f"physplan.cli.{module}")
        return self._commands

    @commands.setter
    def commands(self, value: dict[str, click.Command]) -> None:
        self._commands = value

    def add_command(self, cmd: click.Command, name: str | None = None) -> None:
        name = name or cmd.name
        if name is None:
            raise TypeError("Command has no name.")
        self._commands[name] = cmd

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        module = _COMMAND_MODULES.get(cmd_name)
        if module is not None and cmd_name not in self._commands:
            importlib.import_module(f"physplan.cli.{module}")
        return self._commands.get(cmd_name)

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(self.commands)

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        try:
            return super().parse_args(ctx, args)
        except _HELP_ERRORS:
            raise
        except click.UsageError as exc:
            raise _one_line(exc) from exc

    def invoke(self, ctx: click.Context) -> Any:
        try:
            return super().invoke(ctx)
        except PhysplanError as exc:
            raise HandledError(" ".join(str(exc).split("\n"))) from exc
        except _HELP_ERRORS:
            raise
        except click.UsageError as exc:
            raise _one_line(exc) from exc


def _version() -> str:
    from physplan import __version__

    return __version__


@click.group(cls=PhysplanGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(version=_version(), prog_name="physplan", message="%(prog)s %(version)s")
def cli() -> None:
    """Physics-based task and motion planning: every task plan, played out in physics, ranked."""


def main() -> None:
    """Console entry point."""
    try:
        cli.main(prog_name="physplan")
        code: int = 0
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    sys.stdout.flush()
    sys.stderr.flush()
    if "ompl" in sys.modules:
        # nanobind reports "leaked" OMPL objects at interpreter exit; they are
        # harmless (see NOTES.md) but alarm users, so skip that teardown.
        os._exit(code)
    sys.exit(code)

