"""Signals and guards that are never lost: a flag, checked between propagations, raised in plain Python code.

Python runs a signal handler between two bytecodes of the main thread,
wherever that happens to be. When that is inside a callback from C — pymunk
frees its bodies through cffi's garbage-collection callbacks, and an
exception raised there is printed as "Exception ignored from callback for
ffi.gc" and swallowed — the SIGTERM is gone and the run goes on (a
``timeout 600 physplan run`` of a 512-plan world ran to 638 s).

So physplan's command line (:func:`install`) turns SIGINT and SIGTERM into
:func:`interrupt`, which records the exception to raise and:

- while physics runs (:func:`between_propagations`, around every motion
  planner's search and every push of ``physplan sim``) does nothing else: the
  next propagation's :func:`checkpoint` raises it (every ``step`` goes
  through a checkpointed view of the propagator), in ordinary code that
  nothing swallows, or the end of the search does;
- elsewhere (task planning, reading files, waiting for worker processes)
  raises it at once, as Python's own handler would, and keeps it recorded, so
  that if it was swallowed all the same the next checkpoint (the next
  propagation, the next action, the next stage of a run, the next run of a
  study) raises it again;
- a second signal while physics runs raises at once: a component that never
  steps can still be stopped.

The per-action wall-clock guard (``--action-timeout``) is delivered the same
way. SIGINT is left alone when physplan starts with it ignored (a background
job of a shell script). Worker processes of the ``local`` executor ignore
both signals: physplan stops them when it is interrupted itself.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator, Sequence
from types import FrameType
from typing import TYPE_CHECKING, Any, cast

if TYPE_CHECKING:  # the command line imports this module first: it loads nothing else
    from physplan.models import StepLog
    from physplan.plugin.protocols import Propagator

__all__ = ["Terminated", "between_propagations", "checkpoint", "install", "interrupt", "settle"]


class Terminated(BaseException):
    """SIGTERM, raised like Ctrl-C's ``KeyboardInterrupt`` so the same cleanup runs (workers stopped)."""


_pending: BaseException | None = None
"""The interruption to raise at the next checkpoint (None: none)."""

_simulating = 0
"""How many :func:`between_propagations` blocks are running (they nest)."""


def interrupt(error: BaseException, *, keep: bool = False) -> None:
    """Deliver ``error`` (a ``KeyboardInterrupt``, :class:`Terminated`, a guard's error) where it cannot be lost.

    Called from a signal handler. While physics runs, it is raised by the next
    :func:`checkpoint` (or at once, if one is already waiting); elsewhere it is
    raised now.

    :param keep: also keep an error raised at once for the next checkpoint, in
        case it was swallowed (for SIGINT and SIGTERM, which end the command).
    """
    global _pending
    waiting = _pending is not None
    _pending = error
    if not _simulating or waiting:
        if not keep:
            _pending = None
        raise error


def checkpoint() -> None:
    """Raise the recorded interruption, if any (between propagations, actions, stages and runs)."""
    global _pending
    if _pending is not None:
        error, _pending = _pending, None
        raise error


def settle(error: BaseException) -> None:
    """The caller handles ``error`` itself (a search reports what it finished, then raises it again).

    An interruption raised at once is also kept for the next checkpoint, in case
    it was swallowed; one that was caught on purpose must not fire again before
    the caller's report is written.
    """
    global _pending
    if _pending is error:
        _pending = None


def _handler(signum: int, _frame: FrameType | None) -> None:
    interrupt(KeyboardInterrupt() if signum == signal.SIGINT else Terminated(), keep=True)


def install() -> None:
    """Handle SIGINT (unless it is ignored) and SIGTERM with :func:`interrupt` (main thread only)."""
    if threading.current_thread() is not threading.main_thread():
        return
    if signal.getsignal(signal.SIGINT) is not signal.SIG_IGN:
        signal.signal(signal.SIGINT, _handler)
    if hasattr(signal, "SIGTERM"):
        signal.signal(signal.SIGTERM, _handler)


class _Checkpointed:
    """A propagator whose every ``step`` first passes a :func:`checkpoint`; everything else is the propagator's.

    The proxy is transparent: attributes are the propagator's, and so is its
    class for :func:`isinstance` (a planner may ask for a capability, such as
    :class:`~physplan.plugin.protocols.Grasping`, or for its own engine's class).
    """

    __slots__ = ("_inner",)
    _inner: Propagator

    def __init__(self, inner: Propagator) -> None:
        object.__setattr__(self, "_inner", inner)

    @property  # type: ignore[misc]
    def __class__(self) -> type:
        return type(self._inner)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._inner, name)

    def __setattr__(self, name: str, value: Any) -> None:
        setattr(self._inner, name, value)

    def step(self, control: Sequence[float], duration: float) -> StepLog:
        checkpoint()
        return self._inner.step(control, duration)


@contextlib.contextmanager
def between_propagations(propagator: Propagator) -> Iterator[Propagator]:
    """Physics runs in the block: signals wait for the next propagation of the propagator handed out.

    :returns: ``propagator`` seen through a checkpoint before every ``step``; hand it to the motion planner.
    :raises KeyboardInterrupt, Terminated: (or a guard's error) recorded during the block, at the latest
        when it ends.
    """
    global _simulating
    checkpoint()
    _simulating += 1
    try:
        yield cast("Propagator", _Checkpointed(propagator))
    finally:
        _simulating -= 1
    checkpoint()
