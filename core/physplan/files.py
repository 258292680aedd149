"""The user's files, safely: inputs checked before they are read, outputs written whole, never through a link.

Every scenario or PDDL file physplan reads goes through :func:`check_input`
first: only an existing regular file (a FIFO or a device would block or never
end) of at most :data:`MAX_INPUT_BYTES` is read. JSON that physplan reads back
(reports, study records) goes through :func:`load_json`: strict JSON (no
``NaN``), nesting at most :data:`MAX_JSON_DEPTH` deep, integers of at most
:data:`MAX_JSON_INT_DIGITS` digits.

Every file physplan writes (``--json``, ``--plot``, ``--html``, ``--dot``,
``export-pddl``, the benchmark log, study results) goes through
:func:`check_output` (or :func:`check_outputs`, which also refuses one path
given for two outputs) before the long part of a command starts, and is
written by :func:`write_atomically` or :func:`output_file` at the end: the
content goes to a temporary file in the same folder, which then replaces the
target in one rename. A failure (a full disk, a file-size limit, Ctrl-C)
leaves the old file as it was and no new file behind. A file that is appended
to in place (a study's ``runs.jsonl``) or a device (``/dev/null``) is opened
by :func:`open_output`.

**No file outside the outputs is ever written**: an output path that is a
symbolic link (dangling or not) is refused, never followed — by the checks
before any work, and again when the file is opened (``O_NOFOLLOW``) or
replaced (a rename replaces a link, it does not write through it). Name the
file the link points to instead.
"""

from __future__ import annotations

import codecs
import contextlib
import errno
import json
import os
import stat
import tempfile
from collections.abc import Callable, Iterable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from physplan.errors import PhysplanError, ScenarioError

__all__ = [
    "JSON_ESCAPE",
    "MAX_INPUT_BYTES",
    "MAX_JSON_DEPTH",
    "MAX_JSON_INT_DIGITS",
    "OutputError",
    "check_input",
    "check_output",
    "check_outputs",
    "json_bytes",
    "load_json",
    "open_output",
    "output_file",
    "refuse_link",
    "write_atomically",
]

MAX_INPUT_BYTES = 64 * 1024 * 1024
"""The largest input file read, in bytes (the largest IPC problems and bundled scenarios are well under 1 MiB)."""

MAX_JSON_DEPTH = 64
"""The deepest nesting of arrays and objects physplan reads back (a report nests about 8 deep)."""

MAX_JSON_INT_DIGITS = 20
"""The most digits of an integer in JSON physplan reads back: every integer it writes fits in 64 bits."""


def check_input(path: Path, *, what: str, max_bytes: int | None = MAX_INPUT_BYTES) -> None:
    """Refuse ``path`` unless it is an existing regular file of at most ``max_bytes`` (None: any size).

    :param what: what the file should be, for the message (``"scenario file"``).
    :raises ScenarioError: naming the file: no such file, a directory, not a
        regular file (a FIFO, a socket or a device), or too large.
    """
    if not path.exists():
        raise ScenarioError("no such file", source=str(path))
    if path.is_dir():
        raise ScenarioError(f"is a directory, expected a {what}", source=str(path))
    if not path.is_file():
        raise ScenarioError(f"is not a regular file (a FIFO, a socket or a device); give a {what}", source=str(path))
    if max_bytes is not None:
        size = path.stat().st_size
        if size > max_bytes:
            raise ScenarioError(f"is {size} bytes, more than a {what} may be ({max_bytes})", source=str(path))


def load_json(text: str | bytes) -> Any:
    """Strict JSON ``text`` parsed, within :data:`MAX_JSON_DEPTH` and :data:`MAX_JSON_INT_DIGITS`.

    Python's own parser accepts ``NaN`` and ``Infinity``, recurses once per
    nesting level (a deep enough file ends in ``RecursionError``) and spends
    quadratic time on huge integers; this refuses all three.

    :raises ValueError: saying what is wrong and where (line and column for a syntax error).
    """

    def constant(name: str) -> Any:
        raise ValueError(f"{name} is not a JSON number")

    def integer(digits: str) -> int:
        if len(digits.lstrip("-")) > MAX_JSON_INT_DIGITS:
            raise ValueError(f"an integer of {len(digits.lstrip('-'))} digits (at most {MAX_JSON_INT_DIGITS})")
        return int(digits)

    try:
        data = json.loads(text, parse_constant=constant, parse_int=integer)
    except json.JSONDecodeError as exc:
        raise ValueError(f"not JSON: {exc.msg} at line {exc.lineno}, column {exc.colno}") from None
    except RecursionError:
        raise ValueError(f"nested deeper than {MAX_JSON_DEPTH} levels") from None
    except UnicodeDecodeError as exc:
        raise ValueError(f"not UTF-8 text: {exc.reason} at byte {exc.start}") from None
    depth = _depth(data)
    if depth > MAX_JSON_DEPTH:
        raise ValueError(f"nested {depth} levels deep, deeper than {MAX_JSON_DEPTH}")
    return data


def _depth(data: Any) -> int:
    """How deep arrays and objects nest in ``data`` (a scalar is 0), walked without recursion.

    Stops counting once past :data:`MAX_JSON_DEPTH`.
    """
    if not isinstance(data, list | dict):
        return 0
    deepest = 0
    stack: list[tuple[Any, int]] = [(data, 1)]
    while stack:
        node, depth = stack.pop()
        deepest = max(deepest, depth)
        if deepest > MAX_JSON_DEPTH:
            break
        for child in node.values() if isinstance(node, dict) else node:
            if isinstance(child, list | dict):
                stack.append((child, depth + 1))
    return deepest


def _json_escape(error: UnicodeError) -> tuple[str, int]:
    """Codec error handler: a character the encoding cannot hold as its JSON escape (``\\u03b1``)."""
    if not isinstance(error, UnicodeEncodeError):
        raise error
    escaped = []
    for char in error.object[error.start : error.end]:
        code = ord(char)
        if code > 0xFFFF:  # a surrogate pair, as JSON writes characters beyond the BMP
            code -= 0x10000
            escaped.append(f"\\u{0xD800 + (code >> 10):04x}\\u{0xDC00 + (code & 0x3FF):04x}")
        else:
            escaped.append(f"\\u{code:04x}")
    return "".join(escaped), error.end


JSON_ESCAPE = "physplan.json-escape"
"""The codec error handler that writes a character an encoding cannot hold as its JSON ``\\uXXXX`` escape."""

codecs.register_error(JSON_ESCAPE, _json_escape)


def json_bytes(text: str, encoding: str = "utf-8") -> bytes:
    """JSON ``text`` encoded, any character the encoding cannot hold written as its ``\\u`` escape.

    In JSON made by :func:`json.dumps` every non-ASCII character is inside a
    string, where the escape means the same character: the result is the same
    JSON. It is how a lone surrogate (an undecodable byte of a file name) or an
    α on an ASCII terminal is written, instead of failing.
    """
    return text.encode(encoding, JSON_ESCAPE)


class OutputError(PhysplanError, OSError):
    """An output file cannot be written (its folder is missing, it is a directory, a link, the disk is full...)."""


def refuse_link(path: str | Path, *, what: str = "output", hint: str = "or name the file it points to") -> None:
    """Refuse ``path`` if it is a symbolic link (dangling or not): physplan writes no file through a link.

    :param hint: what else the user can do, after "remove the link".
    :raises OutputError: naming the file and what to do.
    """
    if os.path.islink(path):
        raise OutputError(
            f"{path}: is a symbolic link; physplan does not write the {what} through a link (remove the link, {hint})"
        )


def open_output(
    path: str | Path, *, append: bool = False, read: bool = False, hint: str = "or name the file it points to"
) -> int:
    """Open (creating it if missing) the output file ``path`` for writing, never following a link.

    The one way physplan opens an output in place (a journal appended to, a
    device); other outputs are written through :func:`output_file`.

    :param append: every write goes to the end of the file.
    :param read: open it for reading too.
    :param hint: for a link, what else the user can do (:func:`refuse_link`).
    :returns: the file descriptor (close it).
    :raises OutputError: for a symbolic link, or a file that cannot be opened, naming it.
    """
    flags = (os.O_RDWR if read else os.O_WRONLY) | os.O_CREAT | getattr(os, "O_CLOEXEC", 0)
    flags |= os.O_APPEND if append else 0
    flags |= getattr(os, "O_NOFOLLOW", 0)
    if not hasattr(os, "O_NOFOLLOW"):  # no such flag here: check just before instead
        refuse_link(path, hint=hint)
    try:
        return os.open(path, flags, 0o666)
    except OSError as exc:
        if exc.errno == errno.ELOOP or os.path.islink(path):
            refuse_link(path, hint=hint)
        raise OutputError(f"{path}: cannot open: {exc.strerror or exc}") from None


def check_output(path: str | Path, *, inputs: Iterable[str | Path] = (), what: str = "output") -> Path:
    """``path`` as a :class:`~pathlib.Path`, if a file can be written there.

    :param inputs: files the command reads; writing over one of them is refused.
    :raises OutputError: for a path that is empty, a symbolic link, a directory,
        in a folder that does not exist or cannot be written, or one of ``inputs``.
    """
    text = str(path)
    if not text.strip():
        raise OutputError(f"the {what} file name is empty")
    target = Path(text)
    refuse_link(target, what=what)
    if target.is_dir():
        raise OutputError(f"{target}: is a directory; give a file name for the {what}")
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise OutputError(f"{target}: the folder {folder} does not exist")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OutputError(f"{target}: the folder {folder} is not writable")
    if target.exists() and not target.is_file() and not _is_device(target):
        raise OutputError(f"{target}: not a regular file")
    for source in inputs:
        if _same_file(Path(source), target):
            raise OutputError(f"{target}: refusing to overwrite an input file with the {what}")
    return target


def check_outputs(
    outputs: Sequence[tuple[str | Path | None, str]], *, inputs: Iterable[str | Path] = ()
) -> list[Path | None]:
    """:func:`check_output` for every ``(path, what)`` asked for (``None``: not asked for), and no two the same file.

    Two outputs named by one path (``--json same.html --html same.html``), or by
    two paths to one file (``./r.json`` and ``r.json``), would silently
    overwrite each other; devices (``/dev/null``) may take several.

    :returns: the checked paths, ``None`` where none was asked for, in order.
    :raises OutputError: naming the path and the two outputs.
    """
    sources = list(inputs)
    checked: list[Path | None] = []
    seen: list[tuple[Path, str]] = []
    for path, what in outputs:
        if path is None:
            checked.append(None)
            continue
        target = check_output(path, inputs=sources, what=what)
        for earlier, earlier_what in seen:
            if _same_file(earlier, target) and not _is_device(target):
                raise OutputError(
                    f"{target}: given for both the {earlier_what} and the {what}; give each output its own file"
                )
        seen.append((target, what))
        checked.append(target)
    return checked


def _same_file(one: Path, other: Path) -> bool:
    """Whether two paths name one file: equal once resolved, or the same inode if both exist."""
    try:
        if one.resolve() == other.resolve():
            return True
        return one.exists() and other.exists() and os.path.samefile(one, other)
    except OSError:
        return False


def _is_device(path: Path) -> bool:
    """Character devices (``/dev/null``) are written in place, not replaced; a link to one is not one."""
    try:
        return stat.S_ISCHR(os.lstat(path).st_mode)
    except OSError:
        return False


@contextmanager
def output_file(path: Path) -> Iterator[Path]:
    """A temporary path beside ``path`` (same suffix) that replaces ``path`` when the block succeeds.

    For writers that want a file name (matplotlib's ``savefig``). A device
    (``/dev/null``) is written directly; a symbolic link is refused.

    :raises OutputError: if ``path`` is a link, or writing or renaming fails; the temporary file is removed.
    """
    refuse_link(path)
    if _is_device(path):
        try:
            yield path
        except OSError as exc:
            raise OutputError(f"{path}: cannot write: {exc.strerror or exc}") from None
        return
    folder = path.parent if str(path.parent) else Path(".")
    try:
        handle, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix or ".tmp", dir=folder)
    except OSError as exc:
        raise OutputError(f"{path}: cannot write: {exc.strerror or exc}") from None
    os.close(handle)
    temporary = Path(name)
    try:
        yield temporary
        refuse_link(path)  # made while the content was written: still never written through
        _replace(temporary, path)
    except OSError as exc:
        if isinstance(exc, OutputError):
            raise
        raise OutputError(f"{path}: cannot write: {exc.strerror or exc}") from None
    finally:
        with contextlib.suppress(FileNotFoundError):
            temporary.unlink()


def _replace(temporary: Path, path: Path) -> None:
    try:
        mode = os.lstat(path).st_mode & 0o777
    except FileNotFoundError:
        mode = 0o666 & ~_umask()
    os.chmod(temporary, mode)
    os.replace(temporary, path)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_atomically(path: str | Path, content: str | bytes | Callable[[Path], None]) -> None:
    """Write ``content`` (UTF-8 text, bytes, or a function that writes a given path) to ``path``, whole or not at all.

    Text is encoded by :func:`json_bytes`: a lone surrogate (from an undecodable file name) is written as its escape.

    :raises OutputError: naming the file and the reason (a link, no space, too large, ...).
    """
    target = Path(path)
    with output_file(target) as temporary:
        if callable(content):
            content(temporary)
            return
        data = json_bytes(content) if isinstance(content, str) else content
        device = _is_device(temporary)
        descriptor = open_output(temporary) if device else os.open(temporary, os.O_WRONLY | os.O_TRUNC)
        with os.fdopen(descriptor, "wb") as stream:
            stream.write(data)
            stream.flush()
            if not device:
                os.fsync(stream.fileno())
