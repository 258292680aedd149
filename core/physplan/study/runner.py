"""Running a study: the missing runs on an executor, each recorded as it finishes, then the summary and plots.

:func:`run_study` plans the study (checking everything first), opens the
folder's ``runs.jsonl`` (:class:`~physplan.study.journal.Journal`), submits
the runs whose keys are not recorded yet, appends each one's record the
moment it finishes, and writes ``summary.json`` (atomically) and the plots
from every record of the study. Interrupted (Ctrl-C, SIGTERM, an error, a
worker that died), it records the runs that had finished, stops the workers
and re-raises; running the same study again does only what is missing.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, BrokenExecutor, Future, wait
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from physplan.files import OutputError, refuse_link, write_atomically
from physplan.interrupts import checkpoint
from physplan.models import RunOptions
from physplan.physics.executors import shutdown_now
from physplan.plugin.lookup import select
from physplan.plugin.protocols import Executor, SizedExecutor
from physplan.study.config import Study, StudyError
from physplan.study.journal import RUNS_FILE, Journal, read_records
from physplan.study.plan import StudyPlan, StudyTask, plan_study, run_task
from physplan.study.plots import plot_study
from physplan.study.summary import summarise

__all__ = ["SUMMARY_FILE", "StudyOutcome", "StudyProgress", "prepare_folder", "run_study"]

SUMMARY_FILE = "summary.json"
"""The name of a study folder's summary."""


@dataclass(frozen=True)
class StudyProgress:
    """How far a study is: runs recorded of the runs planned, failures among them, the run just recorded."""

    done: int
    total: int
    failed: int
    resumed: int
    last: str = ""


@dataclass(frozen=True)
class StudyOutcome:
    """What :func:`run_study` did and wrote."""

    plan: StudyPlan
    summary: dict[str, Any]
    ran: int
    """Runs done by this call."""
    resumed: int
    """Runs found already recorded in the folder."""
    dropped: bool
    """Whether an incomplete last line (a crash while it was written) was cut off."""
    files: tuple[Path, ...]
    """summary.json and the plots."""


def prepare_folder(out: str | Path) -> Path:
    """The study folder ``out``, created if its parent exists.

    :raises OutputError: if it is a file, cannot be created or written, or
        holds a symbolic link where the study writes a file.
    """
    folder = _folder_name(out)
    if folder.exists() and not folder.is_dir():
        raise OutputError(f"{folder}: is a file; give a folder for the study's results")
    if not folder.exists():
        parent = folder.parent if str(folder.parent) else Path(".")
        if not parent.is_dir():
            raise OutputError(f"{folder}: the folder {parent} does not exist")
        try:
            folder.mkdir()
        except OSError as exc:
            raise OutputError(f"{folder}: cannot create the folder: {exc.strerror or exc}") from None
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OutputError(f"{folder}: the folder is not writable")
    # Before any run: the study's files (its runs, summary and plots) are never written through a link.
    for name in sorted({RUNS_FILE, SUMMARY_FILE, *(p.name for p in folder.glob("*.png"))}):
        refuse_link(folder / name, what="study's results", hint="or give another --out folder")
    return folder


def _folder_name(out: str | Path) -> Path:
    """``out`` as a path; an empty name is refused (``Path("")`` is the current folder: a study would fill it)."""
    if not str(out).strip():
        raise OutputError("the study folder name is empty; give --out DIR")
    return Path(out)


def _describe(task: StudyTask) -> str:
    c = task.configuration
    parts = [c.scenario.rsplit("/", 1)[-1], c.physics, *c.grid]
    if c.sample is not None:
        parts.append(f"sample {c.sample}")
    return " ".join([*parts, f"seed {task.seed}"])


def _failed(record: Mapping[str, Any]) -> bool:
    report = record.get("report")
    return bool(record.get("error")) or report is None or report.get("best") is None


def _create_executor(study: Study) -> tuple[Executor, str]:
    component = select("executor", study.executor)
    options: dict[str, Any] = RunOptions(component_options=study.component_options).options_for("executor")
    options["workers"] = study.workers
    if study.address is not None:
        options["address"] = study.address
    return component.create(**options), component.name


def run_study(
    study: Study | StudyPlan,
    out: str | Path,
    *,
    executor: Executor | None = None,
    progress: Callable[[StudyProgress], None] | None = None,
    plots: bool = True,
) -> StudyOutcome:
    """Run every run of ``study`` not yet recorded in ``out``, then summarise all of them.

    :param study: the study, or its plan (:func:`~physplan.study.plan.plan_study`).
    :param out: the study folder (created if missing): ``runs.jsonl``, ``summary.json``, the plots.
    :param executor: run the runs on this executor (it is not shut down) instead
        of the study's ``executor`` component with ``workers``.
    :param progress: called with a :class:`StudyProgress` when the runs start and after each run.
    :param plots: draw the plots.
    :raises StudyError: if the folder is in use by another study, holds a malformed
        record, or a worker died (the finished runs are kept).
    :raises PhysplanError: for a bad study (before any run).
    """
    folder = _folder_name(out)
    plan = study if isinstance(study, StudyPlan) else plan_study(study)
    wanted = {task.key for task in plan.tasks}
    recorded = {record["key"] for record in read_records(folder / RUNS_FILE)} if folder.is_dir() else set()
    owned = executor is None
    if executor is None and wanted - recorded:
        # Before the folder is made: an executor that cannot start leaves nothing behind.
        executor, name = _create_executor(plan.study)
    else:
        name = type(executor).__name__ if executor is not None else ""
    try:
        prepare_folder(folder)
        journal = Journal(folder)
    except BaseException:
        if owned and executor is not None:
            shutdown_now(executor)
        raise
    with journal:
        _check_rankings(plan, journal)
        known = journal.keys()
        resumed = len(wanted & known)
        missing = [task for task in plan.tasks if task.key not in known]
        ran = 0
        if missing:
            if executor is None:  # the file changed since it was read: start one now
                executor, name = _create_executor(plan.study)
            slots = executor.max_workers if isinstance(executor, SizedExecutor) else plan.study.workers
            failed = sum(1 for record in journal.records if record["key"] in wanted and _failed(record))
            state = _Progress(progress, len(plan.tasks), resumed, failed)
            execution = {"executor": name, "workers": slots}
            try:
                ran = _run_missing(missing, executor, slots, journal, execution=execution, state=state)
            except BaseException as exc:
                if owned:
                    shutdown_now(executor)
                if isinstance(exc, BrokenExecutor):
                    done = len(wanted & journal.keys())
                    raise StudyError(
                        f"a worker stopped ({type(exc).__name__}: {exc}); {done} of {len(plan.tasks)} runs are "
                        f"recorded in {journal.path}; run the same study again to do the rest"
                    ) from None
                raise
        if owned and executor is not None:
            executor.shutdown(wait=True)
        records = {record["key"]: record for record in journal.records if record["key"] in wanted}
        dropped = journal.dropped
    summary = summarise(plan, records)
    files = [_write_summary(folder, summary)]
    if plots:
        grouped: dict[str, list[Mapping[str, Any]]] = {}
        for task in plan.tasks:
            if task.key in records:
                grouped.setdefault(task.configuration.group, []).append(records[task.key])
        files += plot_study(summary, grouped, folder)
    return StudyOutcome(plan=plan, summary=summary, ran=ran, resumed=resumed, dropped=dropped, files=tuple(files))


def _check_rankings(plan: StudyPlan, journal: Journal) -> None:
    """A recorded run of the study ranks at the μ values of its configuration (one ranking each).

    :raises StudyError: naming the run, for a record with another number of rankings (the summary pairs them by μ).
    """
    by_key = {record["key"]: record for record in journal.records}
    for task in plan.tasks:
        record = by_key.get(task.key)
        if record is None or record["report"] is None:
            continue
        wanted = max(1, len(task.configuration.mu))
        if len(record["rankings"]) != wanted:
            raise StudyError(
                f"{journal.path}: the record of the run {_describe(task)} holds {len(record['rankings'])} "
                f"rankings, its configuration ranks at {wanted} μ value(s); move the file away to start over"
            )


class _Progress:
    def __init__(self, callback: Callable[[StudyProgress], None] | None, total: int, done: int, failed: int) -> None:
        self.callback = callback
        self.total = total
        self.done = done
        self.failed = failed
        self.resumed = done
        self.report("")

    def report(self, last: str) -> None:
        if self.callback is not None:
            self.callback(StudyProgress(self.done, self.total, self.failed, self.resumed, last))

    def finished(self, task: StudyTask, record: Mapping[str, Any]) -> None:
        self.done += 1
        self.failed += _failed(record)
        self.report(_describe(task))


def _run_missing(
    missing: Sequence[StudyTask],
    executor: Executor,
    slots: int,
    journal: Journal,
    *,
    execution: Mapping[str, Any],
    state: _Progress,
) -> int:
    """Keep ``slots + 1`` runs in flight; record each as it finishes. Returns how many were recorded."""
    queue = list(reversed(missing))
    flying: dict[Future[dict[str, Any]], StudyTask] = {}
    recorded = 0

    def record(future: Future[dict[str, Any]]) -> None:
        nonlocal recorded
        task = flying.pop(future)
        result = future.result()
        seconds = result.pop("seconds", None)
        result["execution"] = {**execution, "seconds": seconds}
        journal.append(result)
        recorded += 1
        state.finished(task, result)

    limit = max(1, slots) + 1
    try:
        while queue or flying:
            checkpoint()  # between runs: an interruption swallowed in a C callback is raised here
            while queue and len(flying) < limit:
                task = queue.pop()
                future = executor.submit(run_task, task)
                flying[future] = task
                if future.done():  # an in-process executor ran it inside submit
                    record(future)
            if flying:
                done, _ = wait(list(flying), return_when=FIRST_COMPLETED)
                for future in done:
                    record(future)
    except BaseException:
        # Keep every run that had finished before the interruption or the failure.
        for future in list(flying):
            if future.done() and not future.cancelled() and future.exception() is None:
                record(future)
        raise
    return recorded


def _write_summary(folder: Path, summary: Mapping[str, Any]) -> Path:
    path = folder / SUMMARY_FILE
    # Strict JSON: records are read without NaN (files.load_json), so none can reach the summary.
    write_atomically(path, json.dumps(summary, indent=2, sort_keys=True, ensure_ascii=False, allow_nan=False) + "\n")
    return path
