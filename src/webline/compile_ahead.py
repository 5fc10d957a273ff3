"""Compiling a run's generated loop in a second process while this one compiles the rest
(issue 14: the first run of a line).

numba compiles in the calling thread, one function after another, so a cold run used
one core of two. For a line without slip models the generated kernel is two compiled
parts (:mod:`webline.kernel.specialise`): its loop, which calls no general code and
is most of the compile, and the outputs of the saved rows after it
(:func:`webline.kernel.outputs.fill_outputs`), which call the general right-hand side
the stability estimate compiles anyway. :func:`start_for_run` starts a second Python that
compiles the loop into numba's disk cache while this process compiles the stability
estimate's right-hand side and the outputs; :meth:`AheadCompile.finish` then waits for
it, and the run loads the loop from the cache.

Nothing depends on the second process. If it cannot start, dies, or compiles for other
types, the cache lacks the loop and this process compiles it as it would have; the
numbers are the same either way (the same source, the same types). It exits when this
process does (it watches its parent), and is stopped when the run stops early. Set
``WEBLINE_COMPILE_AHEAD=0`` to compile everything in the one process.
"""

from __future__ import annotations

import os
import pickle
import subprocess
import sys
import threading
import time

#: Environment variable: ``0`` compiles every part in this process.
ENV = "WEBLINE_COMPILE_AHEAD"
#: Longest wait for the second process [s]: beyond it, this process compiles the loop itself
#: (a hung process; a loaded machine has been seen to take minutes for a compile).
MAX_WAIT = 3600.0
#: How often the second process checks that its parent is alive [s].
_WATCH_INTERVAL = 0.25


def wanted() -> bool:
    """True unless ``WEBLINE_COMPILE_AHEAD=0`` or the machine has one core (nothing to gain)."""
    return os.environ.get(ENV, "1") != "0" and (os.cpu_count() or 1) > 1


class AheadCompile:
    """The second process compiling a generated kernel's loop, and the parts left to this one.

    Parameters
    ----------
    process : subprocess.Popen
        The second Python (:func:`child_main`).
    kernel : callable
        The generated kernel whose loop it compiles (its ``run_rk4``).
    rest : list of (dispatcher, arguments)
        The kernel's other compiled parts, for this process to make ready meanwhile.
    """

    def __init__(self, process: subprocess.Popen, kernel, rest: list):
        self.process = process
        self.kernel = kernel
        self.rest = rest

    def finish(self, preparation) -> None:
        """Make the other parts ready here, then wait for the loop's compile. The wait
        counts as compile time (the run waited for a compile); a failed second process
        only means the kernel compiles its loop here, as without it."""
        for dispatcher, arguments in self.rest:
            preparation.make_ready(dispatcher, arguments)
        if preparation.on_stage is not None:
            preparation.on_stage("compiling")
        start = time.perf_counter()
        try:
            self.process.wait(timeout=MAX_WAIT)
        except subprocess.TimeoutExpired:
            self.stop()
        preparation.compile_time += time.perf_counter() - start

    def stop(self) -> None:
        """End the second process if it still runs (the run stopped, or chose another kernel)."""
        if self.process.poll() is None:
            self.process.kill()
            self.process.wait()


def start(kernel, arguments) -> AheadCompile | None:
    """Start compiling ``kernel``'s loop in a second process, where that saves time: a
    generated kernel in two parts (:func:`webline.kernel.generated.kernel_parts`) and its
    loop not in numba's cache yet. Else None."""
    from .kernel import generated, loading

    parts = generated.kernel_parts(kernel, arguments)
    if parts is None:
        return None
    (loop, loop_arguments), rest = parts[0], parts[1:]
    if loading.readiness(loop, loop_arguments) != "to compile":
        return None
    path, module = generated.kernel_source_file(kernel)
    request = {"path": path, "module": module, "function": loop.py_func.__name__,
               "signature": loading.signature(loop, loop_arguments), "parent": os.getpid()}
    try:
        process = subprocess.Popen([sys.executable, "-c", "from webline.compile_ahead import child_main; child_main()"],
                                   stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    except OSError:  # no process to be had (limits, a full disk): compile here
        return None
    ahead = AheadCompile(process, kernel, rest)
    try:
        process.stdin.write(pickle.dumps(request))
        process.stdin.close()
    except OSError:  # it died at once (a broken pipe): compile here
        ahead.stop()
        return None
    return ahead


def start_for_run(compiled, dt: float, n_steps: int, save_every: int) -> tuple[AheadCompile | None, float]:
    """:func:`start` for the kernel a fixed-step run of ``n_steps`` steps of ``dt`` will
    call (:func:`webline.kernel.integrate.rk4_engine`, with output arrays of its types),
    before the stability estimate, unless it is not :func:`wanted`. Returns the second
    process (or None) and the seconds spent generating the kernel's source (part of its
    compile)."""
    if not wanted():
        return None, 0.0
    import numpy as np

    from .kernel import layout as K
    from .kernel.integrate import rk4_engine

    n_r, n_s, n_y = compiled.ri.shape[0], compiled.si.shape[0], compiled.y0.shape[0]
    begun = time.perf_counter()
    kernel, arguments = rk4_engine(
        compiled.y0, 0.0, dt, n_steps, save_every, *compiled.kernel_args(),
        np.zeros(1), np.zeros((1, n_y)), np.zeros((1, n_r, K.N_RO)), np.zeros((1, n_s, K.N_SO)),
        np.zeros((1, 4)), np.zeros(1, dtype=np.int64))
    generating = time.perf_counter() - begun
    return start(kernel, arguments), generating


def _exit_with_parent(parent: int) -> None:
    """End this process when its parent is gone (the parent's thread that started it may
    end long before the parent does, so no parent-death signal: the parent's pid)."""
    while os.getppid() == parent:
        time.sleep(_WATCH_INTERVAL)
    os._exit(1)


def child_main() -> None:
    """The second process: compile the requested function of a generated module into
    numba's cache (the parent's environment, so the same cache folder), then exit."""
    request = pickle.loads(sys.stdin.buffer.read())
    threading.Thread(target=_exit_with_parent, args=(request["parent"],), daemon=True).start()
    from webline.kernel import generated  # webline's import set the cache folders, as in the parent

    module = generated.import_generated(request["path"], request["module"])
    getattr(module, request["function"]).compile(request["signature"])


__all__ = ["AheadCompile", "ENV", "MAX_WAIT", "child_main", "start", "start_for_run", "wanted"]
