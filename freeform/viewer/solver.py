"""auto τ's optimiser in a worker process, so that it does not slow the viewer's frames down.

The optimiser (``engine.quality.autotau.lbfgsb``) is a Python loop over a numpy objective. On the
builder thread it holds the interpreter lock most of the time, and the render thread's frame
(itself many short numpy calls, each a chance to lose the lock for a switch interval) takes
many times as long while it runs (measured: 8 ms frames became 30–170 ms). In another process
it shares no lock: the builder thread only waits on a pipe.

:class:`ProcessSolver` starts ``python -c "...; serve()"`` (a fresh interpreter that imports
only the engine: no GL, no window, and no re-run of the caller's main script, which is what
``multiprocessing``'s spawn would do to a script without a ``__main__`` guard) and talks to it
in pickles over its stdin and stdout: ``(objective, x0, options)`` in, ``lbfgsb``'s result out.
If the worker cannot start or dies, the optimisation runs in the calling thread instead
(logged once): the result is the same either way, the same function on the same arrays.
"""

from __future__ import annotations

import logging
import os
import pickle
import subprocess
import sys
import threading

log = logging.getLogger("freeform.viewer")

#: what the worker runs
WORKER = "from freeform.viewer.solver import serve; serve()"
READY = b"ready"


def serve(stdin=None, stdout=None) -> None:
    """The worker's loop: answer every pickled ``(objective, x0, options)`` with ``lbfgsb``'s
    pickled result, until stdin closes."""
    from freeform.engine.quality.autotau import lbfgsb

    src = stdin or sys.stdin.buffer
    out = stdout or sys.stdout.buffer
    pickle.dump(READY, out)
    out.flush()
    while True:
        try:
            objective, x0, opts = pickle.load(src)
        except EOFError:
            return
        pickle.dump(lbfgsb(objective, x0, opts), out, protocol=pickle.HIGHEST_PROTOCOL)
        out.flush()


class ProcessSolver:
    """``minimise`` for ``engine.quality.autotau.optimise_tau``: see the module docstring."""

    def __init__(self) -> None:
        self._proc: subprocess.Popen | None = None
        self._ready = False
        self._failed = False
        self._lock = threading.Lock()  # one job at a time (the builder has one thread anyway)

    def start(self) -> bool:
        """Start the worker now, if it is not running (it takes about a second: a new
        interpreter importing numpy and scipy); False if it cannot be started."""
        with self._lock:
            return self._start()

    def _start(self) -> bool:
        if self._failed:
            return False
        if self._proc is not None:
            return True
        # the worker imports freeform from wherever this process did ("" is the cwd)
        path = os.pathsep.join(p or os.getcwd() for p in sys.path)
        env = dict(os.environ, PYTHONPATH=path)
        try:
            self._proc = subprocess.Popen(
                [sys.executable, "-c", WORKER],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                env=env,
            )
        except OSError as e:
            self._fail(e)
            return False
        return True

    def wait_ready(self) -> bool:
        """Block until the worker has started (its imports done); False if it failed."""
        with self._lock:
            return self._start() and self._await_ready()

    def _await_ready(self) -> bool:
        if self._ready:
            return True
        try:
            if pickle.load(self._proc.stdout) != READY:
                raise OSError("the worker said something else than ready")
        except Exception as e:  # noqa: BLE001
            self._fail(e)
            return False
        self._ready = True
        return True

    def __call__(self, objective, x0, opts):
        from freeform.engine.quality.autotau import lbfgsb

        with self._lock:
            if self._start() and self._await_ready():
                try:
                    pickle.dump((objective, x0, opts), self._proc.stdin, pickle.HIGHEST_PROTOCOL)
                    self._proc.stdin.flush()
                    return pickle.load(self._proc.stdout)
                except Exception as e:  # noqa: BLE001 - a dead worker must not stop auto τ
                    self._fail(e)
        return lbfgsb(objective, x0, opts)

    def _fail(self, error: Exception) -> None:
        log.warning("auto τ worker process unavailable (%s); optimising in-thread", error)
        self._failed = True
        self._stop()

    def _stop(self) -> None:
        proc, self._proc, self._ready = self._proc, None, False
        if proc is None:
            return
        try:
            proc.stdin.close()  # the worker's loop ends at end of input
            proc.wait(timeout=2)
        except Exception:  # noqa: BLE001
            proc.kill()
            proc.wait()
        finally:
            proc.stdout.close()

    def close(self) -> None:
        """Stop the worker and start no other (a job in progress then finishes here)."""
        self._failed = True
        self._stop()
