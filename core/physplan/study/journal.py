"""``runs.jsonl``: one JSON line per finished run, appended as runs finish, readable after any crash.

Each record is written with a single ``write`` of the whole line on a file
opened for appending, then flushed to the disk (``fsync``) before the next
one, with Ctrl-C and SIGTERM held back while it is written. So a study that
is interrupted, or whose process is killed, leaves every finished run on
disk; at worst a crash in the middle of a write leaves an incomplete last
line, which the next run of the study detects and drops before appending;
a malformed line that ends in a newline is never dropped (it was written
whole, by something else): it is an error naming the line. The file is
never written through a symbolic link (:func:`physplan.files.open_output`).
A folder is written by one study at a time (an exclusive lock on the file,
which forked worker processes do not keep).
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import threading
from collections.abc import Iterator
from pathlib import Path
from types import TracebackType
from typing import Any

from physplan.files import OutputError, json_bytes, open_output, refuse_link
from physplan.study.config import StudyError

__all__ = ["RUNS_FILE", "Journal", "read_records"]

RUNS_FILE = "runs.jsonl"
"""The name of a study folder's run records."""

_ELSEWHERE = "or give another --out folder"

try:
    import fcntl
except ImportError:  # not on Windows: the lock is then advisory only through the docs
    fcntl = None  # type: ignore[assignment]

_OPEN: set[int] = set()
"""Descriptors of the open journals: a forked worker closes them, so it never holds a folder's lock."""


def _close_in_child() -> None:
    for fd in _OPEN:
        with contextlib.suppress(OSError):
            os.close(fd)
    _OPEN.clear()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_close_in_child)


def _parse(path: Path, data: bytes) -> tuple[list[dict[str, Any]], int, bool]:
    """The records of ``data``, the length of its valid part, and whether an incomplete last line was found."""
    records: list[dict[str, Any]] = []
    offset = 0
    lines = data.split(b"\n")
    complete, last = lines[:-1], lines[-1]
    for number, line in enumerate(complete, start=1):
        try:
            record = json.loads(line)
            if not isinstance(record, dict) or not isinstance(record.get("key"), str):
                raise ValueError("not a run record")
        except ValueError as exc:
            raise StudyError(
                f"{path}: line {number} is not a study run record ({exc}); "
                "move the file away to start over, or fix the line"
            ) from None
        records.append(record)
        offset += len(line) + 1
    return records, offset, bool(last)


def reproducible_record(record: dict[str, Any]) -> dict[str, Any]:
    """A run record without what depends on where, when and how fast it ran.

    Drops the record's ``execution`` and the report's non-reproducible parts
    (:data:`physplan.models.report.NOT_REPRODUCIBLE`): two studies of the same
    plan give equal reproducible records, whatever executor ran them.
    """
    from physplan.models.report import NOT_REPRODUCIBLE

    pure: dict[str, Any] = json.loads(json.dumps(record))
    pure.pop("execution", None)
    if isinstance(pure.get("report"), dict):
        for key in NOT_REPRODUCIBLE:
            pure["report"].pop(key, None)
    return pure


def read_records(path: str | Path) -> list[dict[str, Any]]:
    """Every complete record of ``runs.jsonl`` at ``path`` (an incomplete last line is left out).

    :raises StudyError: for a line in the middle that is not a run record.
    """
    path = Path(path)
    try:
        refuse_link(path, what="study's runs", hint=_ELSEWHERE)
        data = path.read_bytes()
    except FileNotFoundError:
        return []
    except OutputError as exc:
        raise StudyError(str(exc)) from None
    except OSError as exc:
        raise StudyError(f"{path}: cannot read the study's runs: {exc.strerror or exc}") from None
    return _parse(path, data)[0]


@contextlib.contextmanager
def _signals_held() -> Iterator[None]:
    """Hold SIGINT and SIGTERM back (in the main thread) until the block ends."""
    held = {signal.SIGINT, signal.SIGTERM}
    if threading.current_thread() is not threading.main_thread() or not hasattr(signal, "pthread_sigmask"):
        yield
        return
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, held)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


class Journal:
    """The run records of a study folder, open for appending (a context manager).

    Opening it locks the folder's ``runs.jsonl``, reads every record and cuts
    off an incomplete last line, if there is one (:attr:`dropped`).

    :raises StudyError: if another study holds the lock, or the file cannot be
        read or written, or holds a malformed line before its last.
    """

    def __init__(self, folder: str | Path) -> None:
        self.path = Path(folder) / RUNS_FILE
        try:
            self._fd = open_output(self.path, append=True, read=True, hint=_ELSEWHERE)
        except OutputError as exc:
            raise StudyError(str(exc)) from None
        _OPEN.add(self._fd)
        try:
            self._lock()
            data = self._read_all()
            self.records, valid, self.dropped = _parse(self.path, data)
            if valid < len(data):
                os.ftruncate(self._fd, valid)
                os.fsync(self._fd)
        except OSError as exc:
            self.close()
            raise StudyError(f"{self.path}: cannot read the study's runs: {exc.strerror or exc}") from None
        except BaseException:
            self.close()
            raise

    def _lock(self) -> None:
        if fcntl is None:
            return
        try:
            fcntl.flock(self._fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise StudyError(
                f"{self.path}: another physplan study is writing to this folder; wait for it or use another --out"
            ) from None

    def _read_all(self) -> bytes:
        size = os.fstat(self._fd).st_size
        chunks = []
        position = 0
        while position < size:
            chunk = os.pread(self._fd, size - position, position)
            if not chunk:
                break
            chunks.append(chunk)
            position += len(chunk)
        return b"".join(chunks)

    def keys(self) -> set[str]:
        """The keys of the records read when the journal was opened and appended since."""
        return {record["key"] for record in self.records}

    def append(self, record: dict[str, Any]) -> None:
        """Write ``record`` as one line and flush it to the disk.

        :raises StudyError: if it cannot be written (a full disk...): the file keeps every earlier record.
        """
        line = json_bytes(json.dumps(record, sort_keys=True, ensure_ascii=False, allow_nan=False) + "\n")
        with _signals_held():
            end = os.lseek(self._fd, 0, os.SEEK_END)
            try:
                view = memoryview(line)
                while view:
                    written = os.write(self._fd, view)
                    view = view[written:]
                os.fsync(self._fd)
            except OSError as exc:
                with contextlib.suppress(OSError):  # leave no incomplete line for the next record to follow
                    os.ftruncate(self._fd, end)
                raise StudyError(f"{self.path}: cannot append a run: {exc.strerror or exc}") from None
        self.records.append(record)

    def close(self) -> None:
        """Release the lock and the file."""
        if self._fd >= 0:
            _OPEN.discard(self._fd)
            os.close(self._fd)
            self._fd = -1

    def __enter__(self) -> Journal:
        return self

    def __exit__(
        self, kind: type[BaseException] | None, value: BaseException | None, traceback: TracebackType | None
    ) -> None:
        self.close()
