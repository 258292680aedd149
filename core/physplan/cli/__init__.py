"""The ``physplan`` command line: thin click commands over the library.

Each command group lives in its own module and attaches itself to :data:`cli`.

Exit status, for every command:

``0``   success (for ``run``: a feasible plan was chosen)
``1``   the input was read but nothing feasible was found (``run``: no task plan,
        or every plan infeasible; the report is still written)
``2``   bad input or usage: one line on stderr naming the file and the element
``3``   an internal error (a bug in physplan or in a plugin): one line naming what
        failed; ``physplan --debug ...`` (or ``PHYSPLAN_DEBUG=1``) shows the traceback
``130`` interrupted (Ctrl-C); ``143`` terminated (SIGTERM)
``141`` standard output is a pipe that was closed (``physplan plans X | head -1``): quietly

Every command writes its files first and prints afterwards, and nothing it
prints is read as markup or terminal control (``physplan.cli._terminal``).
"""

from __future__ import annotations

import contextlib
import importlib
import os
import sys
import traceback
from typing import Any, NoReturn

import click

from physplan import interrupts
from physplan.cli import _terminal
from physplan.cli._terminal import PIPE_CLOSED
from physplan.errors import PhysplanError
from physplan.printable import printable

__all__ = [
    "INTERNAL_ERROR",
    "INTERRUPTED",
    "NOTHING_FEASIBLE",
    "PIPE_CLOSED",
    "TERMINATED",
    "cli",
    "main",
    "nothing_feasible",
]

NOTHING_FEASIBLE = 1
INTERNAL_ERROR = 3
INTERRUPTED = 130
TERMINATED = 143


class HandledError(click.ClickException):
    """A :class:`PhysplanError` as the CLI reports it: one line, exit status 2."""

    exit_code = 2

    def show(self, file: Any = None) -> None:
        _terminal.echo(f"physplan: error: {_flat(self.format_message())}", err=True)


class InternalError(HandledError):
    """An unexpected exception: one line, exit status 3 (the traceback with ``--debug``)."""

    exit_code = INTERNAL_ERROR

    def show(self, file: Any = None) -> None:
        _terminal.echo(f"physplan: internal error: {_flat(self.format_message())}", err=True)


class Interrupted(HandledError):
    """Ctrl-C: one line, exit status 130."""

    exit_code = INTERRUPTED

    def show(self, file: Any = None) -> None:
        _terminal.echo(f"physplan: {_flat(self.format_message())}", err=True)


class Terminated(Interrupted):
    """SIGTERM: one line, exit status 143."""

    exit_code = TERMINATED


def _one_line(exc: click.UsageError) -> HandledError:
    where = exc.ctx.command_path if exc.ctx is not None else "physplan"
    return HandledError(f"{where}: {exc.format_message()} (see '{where} --help')")


def _flat(text: str) -> str:
    """One line: a line break (a file name may hold one) and every other control character as its escape."""
    return printable(text)


_HELP_ERRORS = tuple(
    getattr(click.exceptions, name) for name in ("NoArgsIsHelpError",) if hasattr(click.exceptions, name)
)


def _debugging(ctx: click.Context) -> bool:
    root = ctx.find_root()
    return bool(root.params.get("debug")) or os.environ.get("PHYSPLAN_DEBUG", "") not in ("", "0")


# Command name → the module that defines it. Modules are imported when their command
# is used (or when every command is listed), so ``physplan plans`` does not load the
# physics engines, the plotting stack or the OWL reader that other commands need.
_COMMAND_MODULES = {
    "bench": "_bench",
    "execute": "_execute",
    "export-pddl": "_knowledge",
    "generate": "_generate",
    "graph": "_plans",
    "plans": "_plans",
    "plugins": "_info",
    "run": "_run",
    "scenarios": "_info",
    "show": "_knowledge",
    "show-report": "_report",
    "sim": "_sim",
    "study": "_study",
    "validate": "_knowledge",
}


class PhysplanGroup(click.Group):
    """A click group that turns every failure into one line and a documented exit status.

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
            with _terminal.holding():  # files first: what the command prints is written once it returns
                return super().invoke(ctx)
        except PhysplanError as exc:
            if _debugging(ctx):
                traceback.print_exc()
            raise HandledError(_flat(str(exc))) from exc
        except _HELP_ERRORS:
            raise
        except click.UsageError as exc:
            raise _one_line(exc) from exc
        except (click.ClickException, click.exceptions.Exit, click.Abort):
            raise  # click reports these itself
        except (_terminal.PipeClosed, BrokenPipeError):  # 'physplan plans X | head': quietly
            raise click.exceptions.Exit(PIPE_CLOSED) from None
        except KeyboardInterrupt as exc:
            raise Interrupted("interrupted") from exc
        except interrupts.Terminated as exc:
            raise Terminated("terminated") from exc
        except Exception as exc:
            if _debugging(ctx):
                traceback.print_exc()
            where = _origin(exc)
            raise InternalError(
                _flat(f"{type(exc).__name__}: {exc}{where} (run 'physplan --debug ...' for the traceback)")
            ) from exc


def _origin(exc: BaseException) -> str:
    """`` in plugin 'x'`` / `` in physplan.y`` : where the innermost frame of ``exc`` comes from."""
    frames = traceback.extract_tb(exc.__traceback__)
    for frame in reversed(frames):
        module = frame.filename.replace("\\", "/")
        for marker in ("/physplan_", "/physplan/"):
            if marker in module:
                tail = module.rsplit(marker, 1)[1].removesuffix(".py").replace("/", ".")
                name = ("physplan_" if marker == "/physplan_" else "physplan.") + tail
                return f" (in {name}, line {frame.lineno})"
    return ""


def nothing_feasible() -> NoReturn:
    """End the command with exit status 1: read fine, but nothing feasible was found."""
    raise click.exceptions.Exit(NOTHING_FEASIBLE)


@click.group(cls=PhysplanGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="physplan", prog_name="physplan", message="%(prog)s %(version)s")
@click.option("--debug", is_flag=True, help="Show the traceback of an error (also PHYSPLAN_DEBUG=1).")
def cli(debug: bool) -> None:
    """Physics-based task and motion planning: every task plan, played out in physics, ranked.

    \b
    Exit status of every command:
      0    success (run: a feasible plan was chosen)
      1    the input was read but nothing feasible was found (run: no task
           plan, or every plan infeasible; the report is still written)
      2    bad input or usage: one line naming the file and the element
      3    internal error (a bug in physplan or a plugin): one line; --debug
           shows the traceback
      130  interrupted (Ctrl-C); 143 terminated (SIGTERM)
      141  standard output is a pipe that was closed (| head): quietly

    \b
    Files are written before anything is printed. Text an encoding cannot
    show is spelled in ASCII (α as alpha); a closed standard output is
    taken as /dev/null.
    """


def main() -> None:
    """Console entry point: SIGTERM stops the command as Ctrl-C does (workers included).

    The standard streams are made safe first (:func:`~physplan.cli._terminal.prepare_standard_streams`);
    SIGINT and SIGTERM become interruptions that are never lost (:mod:`physplan.interrupts`).
    """
    _terminal.prepare_standard_streams()
    interrupts.install()
    try:
        cli.main(prog_name="physplan")
        code: int = 0
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    except interrupts.Terminated:  # outside a command (while parsing the arguments)
        _terminal.echo("physplan: terminated", err=True)
        code = TERMINATED
    if type(sys.stdout).__name__.endswith("PacifyFlushWrapper"):  # click's own text (--help) met a closed pipe
        code = PIPE_CLOSED
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(OSError, ValueError, AttributeError):  # reported by the command already
            stream.flush()
    if code == PIPE_CLOSED:
        # What could not be written stays in the stream's buffer: give the final flush at exit somewhere to go.
        with contextlib.suppress(OSError):
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, 1)
            os.close(devnull)
    sys.exit(code)
