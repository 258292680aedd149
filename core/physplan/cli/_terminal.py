"""The one place text reaches the terminal: escaped, degraded to what the encoding can show, after the files.

Every command prints through this module: :func:`console` (Rich), :func:`echo`
and :func:`echo_json` on standard output, ``err=True`` for standard error.

- **Nothing user-written is read as markup or as terminal control.** The
  consoles have Rich markup, emoji codes and highlighting off, so a ``[/]`` in
  a comment or a file name is shown as written; every string they render, and
  every line :func:`echo` writes, goes through :func:`physplan.printable.printable`,
  which shows ESC and every other control character as an escape (``\\x1b``),
  a line break inside a string included: each printed string is one line
  (:func:`lines` makes a cell of several).
  Styles come from ``style=`` arguments and :func:`styled`, never from the text.
- **An encoding that cannot show a character degrades it, never fails**: α
  becomes ``alpha``, μ ``mu``, é ``e``, ∞ ``inf``, anything else ``?``
  (``PYTHONIOENCODING=ascii``, ``LC_ALL=C``); JSON keeps every character, as
  its ``\\u`` escape.
- **Files first, then the terminal.** While a command runs, what it prints on
  standard output is held (:func:`holding`, around every command) and written
  once the command has written its files and returned, or failed: a closed
  pipe or a full disk on standard output cannot lose a file. A command that
  writes no file may print as it goes (:func:`stream`).
- **A closed standard output is quiet.** A pipe closed by its reader
  (``| head -1``) ends the command with :data:`PIPE_CLOSED` (141, as a process
  killed by SIGPIPE) and no message; standard output closed before physplan
  started (``>&-``) is taken as ``/dev/null``; one that cannot be written (a
  full disk) is one line and exit status 2. Standard error is for
  diagnostics: a failure to write one never fails the command.
"""

from __future__ import annotations

import codecs
import contextlib
import io
import os
import sys
import unicodedata
from collections.abc import Iterable, Iterator
from typing import IO, TextIO, cast

import click
from rich.console import Console, HighlighterType, JustifyMethod, OverflowMethod
from rich.progress import Task, TextColumn
from rich.style import Style
from rich.text import Text

from physplan.errors import PhysplanError
from physplan.files import json_bytes
from physplan.printable import printable

__all__ = [
    "DEGRADE",
    "PIPE_CLOSED",
    "PipeClosed",
    "PlainTextColumn",
    "TerminalConsole",
    "TerminalError",
    "console",
    "echo",
    "echo_json",
    "echo_text",
    "holding",
    "lines",
    "prepare_standard_streams",
    "stream",
    "styled",
]

PIPE_CLOSED = 141
"""Exit status when standard output is a pipe its reader closed: 128 + SIGPIPE, as a shell reports ``yes | head``."""

DEGRADE = "physplan.degrade"
"""The codec error handler that writes a character an encoding cannot show as ASCII (α → alpha, é → e, else ?)."""

_SPELLED = {
    "∞": "inf",
    "·": ".",
    "×": "x",
    "–": "-",
    "—": "-",
    "…": "...",
    "≈": "~",
    "±": "+/-",
    "∧": "and",
    "∨": "or",
    "≥": ">=",
    "≤": "<=",
    "≠": "!=",
    "→": "->",
    "←": "<-",
    "°": "deg",
    "µ": "mu",
    "‘": "'",
    "’": "'",
    "“": '"',
    "”": '"',
    "•": "*",
}


def _ascii(char: str) -> str:
    """An ASCII spelling of ``char``: a table, a Greek letter's name, its decomposition, else ``?``."""
    if char in _SPELLED:
        return _SPELLED[char]
    name = unicodedata.name(char, "")
    for prefix, case in (("GREEK SMALL LETTER ", str.lower), ("GREEK CAPITAL LETTER ", str.capitalize)):
        if name.startswith(prefix) and " " not in name.removeprefix(prefix):
            return case(name.removeprefix(prefix))
    decomposed = unicodedata.normalize("NFKD", char).encode("ascii", "ignore").decode("ascii")
    return decomposed if decomposed.isprintable() and decomposed else "?"


def _degrade(error: UnicodeError) -> tuple[str, int]:
    if not isinstance(error, UnicodeEncodeError):
        raise error
    return "".join(_ascii(char) for char in error.object[error.start : error.end]), error.end


codecs.register_error(DEGRADE, _degrade)


class TerminalError(PhysplanError, OSError):
    """Standard output cannot be written (a full disk, an I/O error): the files were written already."""


class PipeClosed(Exception):
    """Standard output is a pipe whose reader went away: the command ends quietly with :data:`PIPE_CLOSED`."""


_held: list[str] | None = None
"""What the running command has printed on standard output, not written yet (None: not holding)."""


class _TerminalFile(io.TextIOBase):
    """Standard output or error as the consoles see it: degraded to its encoding, held, failures mapped.

    It looks the real stream up at each write (``sys.stdout`` may be swapped, as
    click's test runner does); a closed stream (``None``) takes everything.
    """

    def __init__(self, *, err: bool) -> None:
        super().__init__()
        self._err = err

    def _target(self) -> TextIO | None:
        return sys.stderr if self._err else sys.stdout

    @property
    def encoding(self) -> str:  # type: ignore[override]  # the real stream's, looked up each time
        target = self._target()
        return getattr(target, "encoding", None) or "utf-8"

    def isatty(self) -> bool:
        target = self._target()
        try:
            return target is not None and target.isatty()
        except (OSError, ValueError):
            return False

    def fileno(self) -> int:
        target = self._target()
        if target is None:
            raise io.UnsupportedOperation("standard stream closed")
        return target.fileno()

    def writable(self) -> bool:
        return True

    def write(self, text: str) -> int:
        if not self._err and _held is not None:
            _held.append(text)
            return len(text)
        self.write_now(text)
        return len(text)

    def write_now(self, text: str, *, errors: str = DEGRADE) -> None:
        """Write ``text`` to the real stream now, each character it cannot encode handled by ``errors``."""
        target = self._target()
        if target is None or not text:
            return
        encoding = self.encoding
        try:
            target.write(text.encode(encoding, errors).decode(encoding))
            target.flush()
        except BrokenPipeError:
            if not self._err:
                raise PipeClosed() from None
        except (OSError, ValueError) as exc:  # ValueError: the stream was closed in this process
            if not self._err:
                reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
                raise TerminalError(f"standard output: cannot write: {reason}") from None

    def flush(self) -> None:
        """Flushed at each write already."""


_STDOUT = _TerminalFile(err=False)
_STDERR = _TerminalFile(err=True)


class TerminalConsole(Console):
    """A Rich console that reads no markup and shows every control character of a string as an escape."""

    def render_str(
        self,
        text: str,
        *,
        style: str | Style = "",
        justify: JustifyMethod | None = None,
        overflow: OverflowMethod | None = None,
        emoji: bool | None = None,
        markup: bool | None = None,
        highlight: bool | None = None,
        highlighter: HighlighterType | None = None,
    ) -> Text:
        """``text`` as plain text on one line: :func:`~physplan.printable.printable`, never markup or emoji."""
        return super().render_str(
            printable(text),
            style=style,
            justify=justify,
            overflow=overflow,
            emoji=False,
            markup=False,
            highlight=highlight,
            highlighter=highlighter,
        )


def console(*, err: bool = False, width: int | None = None) -> TerminalConsole:
    """A console on standard output (``err``: standard error); ``width`` applies when it is not a terminal."""
    stream = cast(IO[str], _STDERR if err else _STDOUT)
    made = TerminalConsole(file=stream, markup=False, emoji=False, highlight=False)
    if width is not None and not made.is_terminal:
        made = TerminalConsole(file=stream, markup=False, emoji=False, highlight=False, width=width)
    return made


def styled(*parts: str | tuple[str, str]) -> Text:
    """A line of plain parts and ``(text, style)`` parts, every text escaped: how a line gets bold words."""
    text = Text()
    for part in parts:
        content, style = (part, "") if isinstance(part, str) else part
        text.append(printable(content), style=Style.parse(style) if style else None)
    return text


def lines(texts: Iterable[str]) -> Text:
    """Several lines in one table cell, each escaped (a line break inside one is shown as ``\\n``)."""
    return Text("\n").join(Text(printable(text)) for text in texts)


def echo(line: str = "", *, err: bool = False) -> None:
    """Write the one line ``line``, escaped (:func:`~physplan.printable.printable`: a line break as ``\\n``)."""
    (_STDERR if err else _STDOUT).write(printable(line) + "\n")


def echo_text(text: str) -> None:
    """Write ``text`` of several lines as its lines (DOT), every other control character escaped."""
    _STDOUT.write(printable(text, newlines=True))


def echo_json(text: str) -> None:
    """Write JSON ``text`` on standard output as it is; a character the encoding cannot show becomes its escape."""
    encoding = _STDOUT.encoding
    _STDOUT.write(json_bytes(text, encoding).decode(encoding))


class PlainTextColumn(TextColumn):
    """A progress column whose text (an action's name) is escaped and never read as markup."""

    def render(self, task: Task) -> Text:
        """The formatted text, through :func:`~physplan.printable.printable`."""
        return Text(printable(self.text_format.format(task=task)), style=self.style, justify=self.justify)


@contextlib.contextmanager
def holding() -> Iterator[None]:
    """Hold what is printed on standard output until the block ends, then write it (files first).

    When the block raises, the held text is still written (a command's tables
    before its error line), unless standard output cannot take it, and the
    exception goes on; a command's own exit status (``click.exceptions.Exit``,
    as for "nothing feasible") is an ending like any other.

    :raises PipeClosed: when the reader of a pipe on standard output went away.
    :raises TerminalError: when standard output cannot be written.
    """
    global _held
    outer, _held = _held, []
    try:
        yield
    except click.exceptions.Exit:  # a command that ends with its own status has ended normally
        held, _held = _held or [], outer
        _STDOUT.write("".join(held))
        raise
    except BaseException:
        held, _held = _held or [], outer
        with contextlib.suppress(PipeClosed, TerminalError):
            _STDOUT.write("".join(held))
        raise
    held, _held = _held or [], outer
    _STDOUT.write("".join(held))


def stream() -> None:
    """From now on, the running command's standard output is written as it comes (it writes no file)."""
    global _held
    held, _held = _held or [], None
    _STDOUT.write("".join(held))


def prepare_standard_streams() -> None:
    """For a physplan process: standard streams that never fail on a character, and none closed.

    A standard descriptor closed before physplan started (``>&-``) is opened on
    ``/dev/null``, so no file physplan opens can get it (a library's
    ``printf`` would write into that file). The real streams degrade what their
    encoding cannot show (:data:`DEGRADE`), for text that reaches them
    without this module (click's ``--help``).
    """
    for descriptor in (0, 1, 2):
        try:
            os.fstat(descriptor)
        except OSError:
            opened = os.open(os.devnull, os.O_RDWR)
            if opened != descriptor:
                os.dup2(opened, descriptor)
                os.close(opened)
    for name in ("stdout", "stderr"):
        real = getattr(sys, name)
        if real is not None and hasattr(real, "reconfigure"):
            with contextlib.suppress(Exception):
                real.reconfigure(errors=DEGRADE)
