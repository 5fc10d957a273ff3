"""SIGINT and SIGTERM: stop a command cleanly and say what was kept.

Every ``webline`` command runs inside :func:`interrupts` (through
``cli.reported_errors``): Ctrl-C (SIGINT) or ``kill`` (SIGTERM) raises
:class:`Interrupted` in the main thread; the command's clean-up runs (a sweep stops its
workers, a half-written output set is removed), and the command prints one line with
what the disk holds, kept current by :func:`note` as the command goes ("nothing
written", "1,200 of 2,000 scenarios stored; continue with --resume"), then exits with
128 + the signal number (130 for SIGINT, 143 for SIGTERM), as a shell reports a
process ended by that signal.

The few renames that put a finished output set in place run under :func:`deferred`:
a signal arriving then is acted on once the set is whole, so it never splits one.

Python handles signals between bytecodes, in the main thread. The compiled engine's
run is one call that can last minutes, so :func:`interruptible` makes it in a helper
thread (the kernels release the GIL: ``nogil``) while the main thread waits in short
joins: a signal then acts at once, and since a run writes nothing until it has
returned, the command can stop with "nothing written" while the abandoned engine
thread ends with the process. A sweep chunk inside a worker is stopped by its parent,
which only waits, so it reacts at once and stops its workers itself.
"""

from __future__ import annotations

import signal
import threading
import time
from contextlib import contextmanager
from typing import Iterator

#: The signals a command handles.
HANDLED = (signal.SIGINT, signal.SIGTERM)

_state: dict = {"defer": 0, "pending": None, "note": "nothing written", "started": None, "stopping": False}


class Interrupted(KeyboardInterrupt):
    """The command received SIGINT or SIGTERM (a KeyboardInterrupt, so ``except Exception`` lets it pass)."""

    def __init__(self, signum: int):
        self.signum = int(signum)
        super().__init__(self.name)

    @property
    def name(self) -> str:
        return signal.Signals(self.signum).name

    @property
    def exit_status(self) -> int:
        """128 + the signal number: 130 for SIGINT, 143 for SIGTERM."""
        return 128 + self.signum


def note(text: str) -> None:
    """Say what the disk holds now, for the line printed if the command is interrupted.

    Parameters
    ----------
    text : str
        E.g. ``"1,200 of 2,000 scenarios stored; continue with --resume"``.
    """
    _state["note"] = text


def kept() -> str:
    """The current :func:`note`."""
    return _state["note"]


def elapsed() -> float:
    """Seconds since :func:`interrupts` was entered."""
    started = _state["started"]
    return 0.0 if started is None else time.monotonic() - started


def _handler(signum, frame) -> None:
    if _state["defer"]:
        _state["pending"] = _state["pending"] or signum
        return
    if _state.get("stopping"):
        return  # already stopping: a second Ctrl-C must not cut the clean-up short
    _state["stopping"] = True
    raise Interrupted(signum)


@contextmanager
def interrupts(first_note: str = "nothing written") -> Iterator[None]:
    """Turn SIGINT and SIGTERM into :class:`Interrupted` for the duration (main thread only).

    Parameters
    ----------
    first_note : str
        What the disk holds at the start (:func:`note`).
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.getsignal(s) for s in HANDLED}
    saved = dict(_state)
    _state.update(defer=0, pending=None, note=first_note, started=time.monotonic(), stopping=False)
    for s in HANDLED:
        signal.signal(s, _handler)
    try:
        yield
    except Interrupted as error:
        error.message = message(error)  # while the note is still this command's
        raise
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
        _state.update(saved)


@contextmanager
def deferred() -> Iterator[None]:
    """Hold SIGINT and SIGTERM during a short critical section; raise the held one after it."""
    _state["defer"] += 1
    try:
        yield
    finally:
        _state["defer"] -= 1
        pending = _state["pending"]
        if not _state["defer"] and pending is not None:
            _state["pending"] = None
            _state["stopping"] = True
            raise Interrupted(pending)


#: How often the waiting main thread wakes to let a pending signal act [s].
WAIT_SLICE = 0.1


def interruptible(function, *args, **kwargs):
    """``function(*args, **kwargs)``, made in a daemon thread so that SIGINT and SIGTERM
    act while it runs (in the main thread, inside :func:`interrupts`; elsewhere it is
    a plain call). Its result or exception is passed on; on an interrupt the thread is
    abandoned, which is safe only for work that writes nothing (a run's integration).

    Parameters
    ----------
    function : callable
        The work.
    *args, **kwargs
        Its arguments.
    """
    if threading.current_thread() is not threading.main_thread() or _state["started"] is None:
        return function(*args, **kwargs)
    return polled(function, args, None, **kwargs)


def polled(function, args: tuple, poll, **kwargs):
    """``function(*args, **kwargs)`` in a daemon thread while the calling thread calls
    ``poll()`` every :data:`WAIT_SLICE` (a progress display reading what the work has
    written so far; None: only wait). Signals act as in :func:`interruptible` when the
    caller is the main thread. The result or exception is passed on.

    Parameters
    ----------
    function : callable
        The work.
    args : tuple
        Its positional arguments.
    poll : callable or None
        Called with no arguments while the work runs.
    **kwargs
        Its keyword arguments.
    """
    outcome: dict = {}

    def work() -> None:
        try:
            outcome["value"] = function(*args, **kwargs)
        except BaseException as error:  # passed on to the caller's thread
            outcome["error"] = error

    thread = threading.Thread(target=work, name="webline engine", daemon=True)
    thread.start()
    while thread.is_alive():
        thread.join(WAIT_SLICE)
        if poll is not None and thread.is_alive():
            poll()
    if "error" in outcome:
        raise outcome["error"]
    return outcome["value"]


def message(error: Interrupted) -> str:
    """The one line an interrupted command prints.

    Parameters
    ----------
    error : Interrupted
        The interrupt.
    """
    return f"interrupted by {error.name} after {elapsed():.1f} s: {kept()}"


__all__ = ["HANDLED", "Interrupted", "deferred", "elapsed", "interrupts", "interruptible", "kept", "message", "note", "polled"]
