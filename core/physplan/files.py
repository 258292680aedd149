"""The user's files, safely: inputs checked before they are read, outputs written whole or not at all.

Every scenario or PDDL file physplan reads goes through :func:`check_input`
first: only an existing regular file (a FIFO or a device would block or never
end) of at most :data:`MAX_INPUT_BYTES` is read.

Every file physplan writes (``--json``, ``--plot``, ``--dot``, ``export-pddl``,
study results) goes through :func:`check_output` before the long part of a
command starts, and through :func:`write_atomically` at the end: the content
goes to a temporary file in the same folder, which then replaces the target
in one rename. A failure (a full disk, a file-size limit, Ctrl-C) leaves the
old file as it was and no new file behind.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path

from physplan.errors import PhysplanError, ScenarioError

__all__ = ["MAX_INPUT_BYTES", "OutputError", "check_input", "check_output", "output_file", "write_atomically"]

MAX_INPUT_BYTES = 64 * 1024 * 1024
"""The largest input file read, in bytes (the largest IPC problems and bundled scenarios are well under 1 MiB)."""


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


class OutputError(PhysplanError, OSError):
    """An output file cannot be written (its folder is missing, it is a directory, the disk is full...)."""


def check_output(path: str | Path, *, inputs: Iterable[str | Path] = (), what: str = "output") -> Path:
    """``path`` as a :class:`~pathlib.Path`, if a file can be written there.

    :param inputs: files the command reads; writing over one of them is refused.
    :raises OutputError: for a path that is empty, a directory, in a folder that
        does not exist or cannot be written, or one of ``inputs``.
    """
    text = str(path)
    if not text.strip():
        raise OutputError(f"the {what} file name is empty")
    target = Path(text)
    if target.is_dir():
        raise OutputError(f"{target}: is a directory; give a file name for the {what}")
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise OutputError(f"{target}: the folder {folder} does not exist")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OutputError(f"{target}: the folder {folder} is not writable")
    if target.exists() and not target.is_file() and not _is_device(target):
        raise OutputError(f"{target}: not a regular file")
    resolved = target.resolve()
    for source in inputs:
        if Path(source).exists() and Path(source).resolve() == resolved:
            raise OutputError(f"{target}: refusing to overwrite an input file with the {what}")
    return target


def _is_device(path: Path) -> bool:
    """Character devices (``/dev/null``, ``/dev/stdout``) are written in place, not replaced."""
    import stat

    try:
        return stat.S_ISCHR(path.stat().st_mode)
    except OSError:
        return False


@contextmanager
def output_file(path: Path) -> Iterator[Path]:
    """A temporary path beside ``path`` (same suffix) that replaces ``path`` when the block succeeds.

    For writers that want a file name (matplotlib's ``savefig``). A device
    (``/dev/null``) is written directly.

    :raises OutputError: if writing or renaming fails; the temporary file is removed.
    """
    if _is_device(path):
        try:
            yield path
        except OSError as exc:
            raise OutputError(f"{path}: cannot write: {exc.strerror or exc}") from None
        return
    folder = path.parent if str(path.parent) else Path(".")
    handle, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix or ".tmp", dir=folder)
    os.close(handle)
    temporary = Path(name)
    try:
        yield temporary
        _replace(temporary, path)
    except OSError as exc:
        raise OutputError(f"{path}: cannot write: {exc.strerror or exc}") from None
    finally:
        with contextlib.suppress(FileNotFoundError):
            temporary.unlink()


def _replace(temporary: Path, path: Path) -> None:
    mode = path.stat().st_mode & 0o777 if path.exists() else 0o666 & ~_umask()
    os.chmod(temporary, mode)
    os.replace(temporary, path)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_atomically(path: str | Path, content: str | bytes | Callable[[Path], None]) -> None:
    """Write ``content`` (UTF-8 text, bytes, or a function that writes a given path) to ``path``, whole or not at all.

    :raises OutputError: naming the file and the reason (no space, too large, ...).
    """
    with output_file(Path(path)) as temporary:
        if callable(content):
            content(temporary)
            return
        data = content.encode("utf-8") if isinstance(content, str) else content
        with open(temporary, "wb") as stream:
            stream.write(data)
            stream.flush()
            if not _is_device(temporary):
                os.fsync(stream.fileno())
