"""What long work shows while it runs: a progress bar, and the engine's one-time compile.

A run, sweep, calibration or parasitic experiment can take minutes; the first run of a
new line topology also compiles its engine (numba, once, then cached on disk). The
displays here tell the user which of the two is happening and how far it got:

- :class:`RunDisplay`: one run's stage (``"compiling"``, ``"loading"``, ``"running"``:
  the ``on_stage`` callback of :func:`webline.simulate`) and its simulated time (the
  ``progress`` callback); when the engine was compiled, one line saying how long it
  took (:meth:`RunDisplay.compiled`). Pass ``display.on_stage`` and ``display.progress``
  to ``simulate``.
- :class:`CountDisplay`: work counted in items (scenarios of a sweep, runs of a
  calibration or an experiment): ``display.advance()`` after each.

Both write to stderr only, so that ``--json`` output on stdout stays machine-readable,
show nothing for work shorter than :data:`DELAY` (no flicker for a quick run; the
compile message shows at once, since a compile is never quick), and show nothing at
all when quiet (``--quiet``; :func:`set_quiet`). They are context managers; the bar
is removed when the work ends. Safe to call from the engine's helper thread
(rich's progress takes a lock).
"""

from __future__ import annotations

import math
import threading
import time
from contextlib import contextmanager
from typing import Callable, Iterator

#: Seconds of work before a progress bar appears.
DELAY = 2.0

_settings = {"quiet": False}


def set_quiet(quiet: bool) -> None:
    """Turn every display off (``--quiet``) or back on.

    Parameters
    ----------
    quiet : bool
        True: the displays show nothing.
    """
    _settings["quiet"] = bool(quiet)


def is_quiet() -> bool:
    """Whether the displays are off (:func:`set_quiet`)."""
    return _settings["quiet"]


def _stderr_console():
    from rich.console import Console

    return Console(stderr=True, soft_wrap=True)


class _Bar:
    """A rich progress bar on stderr, started on first need and only after ``delay``."""

    def __init__(self, description: str, unit: str, quiet: bool | None, delay: float, console=None):
        self.quiet = is_quiet() if quiet is None else quiet
        self.description = description
        self.unit = unit
        self.delay = delay
        self.console = console
        self.started = time.monotonic()
        self.lock = threading.Lock()
        self.progress = None
        self.task = None
        self.shown = False  # ever shown (for tests and the final message)

    def _start(self) -> None:
        from rich.progress import BarColumn, Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

        if self.console is None:
            self.console = _stderr_console()
        self.progress = Progress(SpinnerColumn(), TextColumn("{task.description}"), BarColumn(),
                                 TextColumn("{task.fields[done]}"), TimeElapsedColumn(),
                                 console=self.console, transient=True)
        self.task = self.progress.add_task(self.description, total=None, done="")
        self.progress.start()
        self.shown = True

    def update(self, completed: float | None, total: float | None, *, description: str | None = None,
               now: bool = False) -> None:
        if self.quiet:
            return
        with self.lock:
            if self.progress is None:
                if not now and time.monotonic() - self.started < self.delay:
                    return
                self._start()
            fields = {}
            if completed is not None and total is not None:
                fields = dict(completed=completed, total=total, done=self.unit.format(done=completed, total=total))
            if description is not None:
                self.description = description
            self.progress.update(self.task, description=self.description, **fields)

    def print(self, text: str) -> None:
        if self.quiet:
            return
        with self.lock:
            if self.console is None:
                self.console = _stderr_console()
            (self.progress.console if self.progress is not None else self.console).print(text, highlight=False)

    def stop(self) -> None:
        with self.lock:
            if self.progress is not None:
                self.progress.stop()
                self.progress = None


class RunDisplay:
    """The stage and simulated time of one run (:func:`webline.simulate`'s callbacks).

    Parameters
    ----------
    name : str
        The run's label (the scenario's name).
    duration : float
        Simulated time the run covers [s].
    quiet : bool, optional
        Show nothing; default :func:`is_quiet`.
    delay : float
        Seconds before the bar appears (:data:`DELAY`).
    console : rich.console.Console, optional
        Where to write (default: stderr).
    """

    def __init__(self, name: str, duration: float, *, quiet: bool | None = None, delay: float = DELAY,
                 console=None):
        self.name = name
        self.duration = duration
        self.bar = _Bar(f"simulating {name}", "{done:.4g} of {total:.4g} s", quiet, delay, console)
        self.compile_started: float | None = None

    def __enter__(self) -> "RunDisplay":
        return self

    def __exit__(self, *exc) -> None:
        self.bar.stop()

    def on_stage(self, stage: str) -> None:
        """``simulate``'s ``on_stage``: say when the engine compiles (at once), or loads.

        Parameters
        ----------
        stage : str
            ``"compiling"``, ``"loading"``, ``"compiling or loading"`` or ``"running"``.
        """
        now = time.monotonic()
        if stage == "compiling" and self.compile_started is None:
            self.compile_started = now
            self.bar.print("compiling the engine for this line topology: once, then it is cached on disk "
                           "(a minute or two)")
            self.bar.update(None, None, now=True, description=f"compiling the engine: {self.name}")
        elif stage in ("loading", "compiling or loading"):
            self.bar.update(None, None, description=f"{stage} the compiled engine: {self.name}")
        elif stage == "running":  # how long the compile took is in the run's statistics (compile_time)
            self.bar.update(0.0, self.duration, description=f"simulating {self.name}")

    def compiled(self, seconds: float) -> None:
        """Say how long the engine's compile took (a run's ``statistics.compile_time``), if it compiled.

        Parameters
        ----------
        seconds : float
            The compile time [s]; 0: nothing is said.
        """
        if seconds > 0:
            self.bar.print(f"compiled the engine in {seconds:.3g} s (cached for the next runs)")

    def progress(self, simulated: float, duration: float) -> None:
        """``simulate``'s ``progress``: the simulated time so far.

        Parameters
        ----------
        simulated : float
            Simulated time reached [s].
        duration : float
            Simulated time of the whole run [s].
        """
        self.bar.update(simulated, duration, description=f"simulating {self.name}")


class CountDisplay:
    """Work counted in items: scenarios of a sweep, runs of a calibration or experiment.

    Parameters
    ----------
    what : str
        What is counted, plural ("scenarios", "runs").
    total : int, optional
        How many there are (None: unknown, a spinner without a bar).
    quiet : bool, optional
        Show nothing; default :func:`is_quiet`.
    delay : float
        Seconds before the bar appears (:data:`DELAY`).
    console : rich.console.Console, optional
        Where to write (default: stderr).
    """

    def __init__(self, what: str, total: int | None = None, *, quiet: bool | None = None, delay: float = DELAY,
                 console=None):
        self.what = what
        self.total = total
        self.done = 0
        self.said_compiling = False
        unit = "{done:.0f} of {total:.0f} " + what if total is not None else "{done:.0f} " + what
        self.bar = _Bar(what, unit, quiet, delay, console)

    def __enter__(self) -> "CountDisplay":
        return self

    def __exit__(self, *exc) -> None:
        self.bar.stop()

    def advance(self, count: int = 1) -> None:
        """``count`` more items done.

        Parameters
        ----------
        count : int
            Items finished since the last call.
        """
        self.done += count
        self.bar.update(self.done, self.total if self.total is not None else self.done)

    def callback(self) -> Callable[[int, int | None], None]:
        """A ``callback(done, total)`` for code that reports its own count."""
        def report(done: int, total: int | None = None) -> None:
            self.done = done
            if total is not None:
                self.total = total
            self.bar.update(done, self.total if self.total is not None else done)
        return report


#: Seconds between two reports of work that reports its own progress as it goes (the
#: adaptive driver, after each accepted step): a display refreshes about this often, and a
#: run of many short steps does not call it thousands of times a second.
REPORT_INTERVAL = 0.1


def throttled(report: Callable[[float, float], None], interval: float | None = None,
              clock: Callable[[], float] = time.monotonic) -> Callable[[float, float], None]:
    """``report(done, total)`` passed on at most once per ``interval`` seconds: the first
    call at once, later ones when the interval has passed since the last one passed on;
    the others are dropped (the next carries the news).

    Parameters
    ----------
    report : callable
        ``report(done, total)``, a display's progress callback.
    interval : float, optional
        Seconds between two reports passed on; default :data:`REPORT_INTERVAL` (read at
        each call).
    clock : callable
        Seconds now (monotonic); for tests.

    Returns
    -------
    callable
        ``maybe(done, total)``, which calls ``report`` or drops the call.
    """
    last = [-math.inf]

    def maybe(done: float, total: float) -> None:
        now = clock()
        if now - last[0] >= (REPORT_INTERVAL if interval is None else interval):
            last[0] = now
            report(done, total)
    return maybe


#: Displays told of every run made in this process (:func:`counting_runs`).
_observers: list["CountDisplay"] = []


@contextmanager
def counting_runs(what: str = "runs", total: int | None = None, *, quiet: bool | None = None,
                  delay: float = DELAY, console=None) -> Iterator["CountDisplay"]:
    """Count the runs that code inside the block makes (a calibration, an experiment),
    without that code passing callbacks: :func:`webline.simulate` reports each run it
    finishes (:func:`run_finished`) and each compile it starts (:func:`stage`).

    Parameters
    ----------
    what : str
        What is counted, plural.
    total : int, optional
        How many runs there will be, if known.
    quiet : bool, optional
        Show nothing; default :func:`is_quiet`.
    delay : float
        Seconds before the bar appears (:data:`DELAY`).
    console : rich.console.Console, optional
        Where to write (default: stderr).
    """
    display = CountDisplay(what, total, quiet=quiet, delay=delay, console=console)
    _observers.append(display)
    try:
        with display:
            yield display
    finally:
        _observers.remove(display)


def run_finished() -> None:
    """One run finished (called by :func:`webline.simulate`): the counting displays advance."""
    for display in list(_observers):
        display.advance()


def stage(name: str) -> None:
    """A run's stage (called by :func:`webline.simulate`): a compile is said once.

    Parameters
    ----------
    name : str
        As ``simulate``'s ``on_stage``: ``"compiling"``, ``"loading"``, ... .
    """
    for display in list(_observers):
        if name == "compiling" and not display.said_compiling:
            display.said_compiling = True
            display.bar.print("compiling the engine for this line topology: once, then it is cached on disk "
                              "(a minute or two)")


__all__ = ["DELAY", "REPORT_INTERVAL", "CountDisplay", "RunDisplay", "counting_runs", "is_quiet", "run_finished",
           "set_quiet", "stage", "throttled"]
