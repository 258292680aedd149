"""Progress of a long command: what stage runs, which action is being simulated, how far, how long.

On a terminal: a rich progress bar on stderr, naming the stage or the running
action, with actions done / total over all plans, the elapsed time and an
estimate of the time left. Elsewhere (a pipe, a file, CI): plain log lines on
stderr, one per stage and one per settled action. ``--quiet`` shows neither.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager

from rich.console import Console

from physplan.cli import _terminal
from physplan.physics.playout import Progress, ProgressEvent

__all__ = ["progress_display"]


_STAGES = {
    "setup": "setup: building the components",
    "knowledge": "reading the scenario",
    "task planning": "task planning: every plan",
    "motion planning": "motion planning",
    "costs": "pricing and ranking the plans",
}


def _search(event: ProgressEvent) -> str:
    """``search: 12/64 plans decided, best plan 4 (0.8934), open bound 0.8712``: the anytime state."""
    text = f"search: {event.done}/{event.total} plans decided"
    if event.best is not None:
        text += f", best plan {event.best}" + (f" ({event.score:.5g})" if event.score is not None else "")
    if event.bound is not None:
        text += f", open bound {event.bound:.5g}"
    return text


def _describe(event: ProgressEvent) -> str:
    if event.stage == "search":
        return _search(event)
    if event.stage != "motion planning" or not event.running:
        return _STAGES.get(event.stage, event.stage)
    more = f" (+{len(event.running) - 1} more)" if len(event.running) > 1 else ""
    return f"simulating {event.running[0]}{more}"


def _eta(done: int, total: int | None, elapsed: float) -> str:
    """`` eta 12 s``: the motion planning left, at the mean pace of the actions settled so far."""
    if not done or total is None or done >= total:
        return ""
    return f", eta {elapsed / done * (total - done):.0f} s"


@contextmanager
def progress_display(*, quiet: bool = False, console: Console | None = None) -> Iterator[Progress | None]:
    """A progress callback for :func:`physplan.run` (``None`` when ``quiet``)."""
    if quiet:
        yield None
        return
    console = console or _terminal.console(err=True)
    if not console.is_terminal:
        yield _log_lines(console)
        return
    from rich.progress import BarColumn, MofNCompleteColumn, TimeElapsedColumn, TimeRemainingColumn
    from rich.progress import Progress as RichProgress

    with RichProgress(
        _terminal.PlainTextColumn("{task.description}", style="progress.description"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        _terminal.PlainTextColumn("eta"),
        TimeRemainingColumn(),
        console=console,
        transient=True,
    ) as bar:
        task = bar.add_task(_STAGES["setup"], total=None)

        def update(event: ProgressEvent) -> None:
            if event.stage == "search":
                bar.update(task, description=_describe(event))
            elif event.stage == "motion planning":
                bar.update(task, completed=event.done, total=event.total, description=_describe(event))
            else:  # stages outside motion planning carry no count: keep the actions' count as it stands
                bar.update(task, description=_describe(event))

        yield update


def _log_lines(console: Console) -> Progress:
    began = time.perf_counter()
    motion: list[float] = []  # when motion planning began
    shown: list[tuple[int | None, bool] | None] = [None]  # (best plan, all decided) last printed

    def log(event: ProgressEvent) -> None:
        now = time.perf_counter()
        elapsed = now - began
        if event.stage == "search":
            # A line when the best plan changes and one when every plan is decided, each once.
            state = (event.best, event.done == event.total)
            if state != shown[0]:
                shown[0] = state
                console.print(f"physplan: {_search(event)} ({elapsed:.1f} s)", highlight=False, soft_wrap=True)
            return
        if event.stage == "motion planning" and not motion:
            motion.append(now)
        if event.finished is not None:
            outcome = event.finished
            eta = _eta(event.done, event.total, now - motion[0]) if motion else ""
            console.print(
                f"physplan: {event.done}/{event.total} {outcome.action} {outcome.status.value} "
                f"({outcome.propagations} propagations; {elapsed:.1f} s{eta})",
                highlight=False,
                soft_wrap=True,
            )
        elif event.stage != "motion planning" or (event.done == 0 and not event.running):
            console.print(f"physplan: {_STAGES.get(event.stage, event.stage)} ({elapsed:.1f} s)", highlight=False)

    return log
