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

import pydantic

from physplan.errors import PhysplanError
from physplan.files import OutputError, json_bytes, load_json, open_output, refuse_link
from physplan.printable import printable
from physplan.study.config import StudyError

__all__ = ["RUNS_FILE", "Journal", "read_records", "record_problem"]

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
    """The records of ``data``, the length of its valid part, and whether an incomplete last line was found.

    :raises StudyError: naming the first complete line that is not a run record (:func:`record_problem`).
    """
    records: list[dict[str, Any]] = []
    offset = 0
    lines = data.split(b"\n")
    complete, last = lines[:-1], lines[-1]
    for number, line in enumerate(complete, start=1):
        try:
            record = load_json(line)
            problem = record_problem(record, source=f"line {number}")
        except ValueError as exc:
            problem = str(exc)
        if problem is not None:
            raise StudyError(
                f"{path}: line {number} is not a study run record ({printable(problem)}); "
                "move the file away to start over, or fix the line"
            )
        records.append(record)
        offset += len(line) + 1
    return records, offset, bool(last)


class _Ranking(pydantic.BaseModel):
    """One of a record's ``rankings``: the verdict at one μ."""

    model_config = pydantic.ConfigDict(extra="forbid")

    mu: float | None
    best: int | None
    order: list[int]
    scores: dict[str, float | None]


class _Record(pydantic.BaseModel):
    """The shape of a run record (:func:`physplan.study.plan.run_task`); ``report`` is checked as a report."""

    model_config = pydantic.ConfigDict(extra="forbid")

    key: str
    group: str = ""
    configuration: dict[str, Any] = {}
    seed: int = 1
    report: dict[str, Any] | None
    rankings: list[_Ranking]
    error: str | None
    execution: dict[str, Any] = {}


def record_problem(record: object, *, source: str = "record") -> str | None:
    """What makes ``record`` no run record, in a few words, or None when it is one.

    A record has a ``key``, a ``report`` that reads back as a report
    (:meth:`physplan.Report.from_dict`, all its checks) and one ranking per μ,
    each a sound verdict over the report's plans; or no report and the
    ``error`` the run ended with.
    """
    from physplan.models import Ranking, Report
    from physplan.models.consistency import ranking_problems

    try:
        shape = _Record.model_validate(record)
    except pydantic.ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(str(part) for part in first["loc"]) or "the record"
        return f"{where}: {first['msg']}"
    if shape.report is None:
        return None if shape.error else "no report and no error"
    if not shape.rankings:
        return "a report but no rankings"
    try:
        report = Report.from_dict(shape.report, source="report")
    except PhysplanError as exc:
        return str(exc)
    for index, ranking in enumerate(shape.rankings):
        try:
            verdict = Ranking(
                order=tuple(ranking.order),
                best=ranking.best,
                scores=tuple((int(plan_id), score) for plan_id, score in ranking.scores.items()),
            )
        except (pydantic.ValidationError, ValueError):
            return f"rankings.{index}: not a ranking"
        problems = ranking_problems(verdict, report.evaluations, scored=report.cost.score is not None)
        if problems:
            return f"rankings.{index}: {problems[0]}"
    return None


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
