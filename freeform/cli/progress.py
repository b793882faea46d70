"""Progress on stderr for the engine's long stages (:mod:`freeform.engine.progress`).

One line per stage, rewritten in place: ``radii: 3 Newton steps, 0.4/s`` or
``strands: 2/3 passes, 1.1/s, ETA 1 s``. A stage is shown only once it has run for
``min_seconds`` (about a second), so quick commands print nothing. Off when stderr is not a
terminal unless forced on (``--progress``), and off with ``--quiet``. Some steps report
seldom (one GPU tile of an 8000-pixel render takes seconds, and a draw call cannot report
from inside): with ``tick`` (the command line's printer: every second) a thread rewrites the
current line when no report has come for that long, so its clock runs on and the line never
goes quiet for longer.

The CLI wraps a command in ``with listening(Printer.for_flags(quiet, progress)): ...``.
"""

from __future__ import annotations

import os
import sys
import threading
import time
from collections.abc import Callable
from typing import TextIO

from freeform.engine.progress import format_line


class Printer:
    """A listener for :func:`freeform.engine.progress.listening` that writes to ``stream``."""

    def __init__(
        self,
        stream: TextIO | None = None,
        enabled: bool | None = None,
        min_seconds: float = 1.0,
        clock: Callable[[], float] = time.monotonic,
        tick: float | None = None,
    ):
        self.stream = stream if stream is not None else sys.stderr
        if enabled is None:
            enabled = bool(getattr(self.stream, "isatty", lambda: False)())
        self.enabled = enabled
        self.min_seconds = min_seconds
        self.clock = clock
        self._stage: str | None = None
        self._start = 0.0
        self._shown = False
        self._last: tuple | None = None  # the last report: (stage, done, total, unit)
        self._written = 0.0  # when the line was last written
        self.tick = tick
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    @classmethod
    def for_flags(cls, quiet: bool = False, progress: bool = False) -> Printer | None:
        """The printer the command-line flags ask for: None with --quiet, forced on with
        --progress, else on when stderr is a terminal."""
        if quiet:
            return None
        p = cls(enabled=True if progress else None, tick=1.0)
        return p if p.enabled else None

    def __call__(self, stage: str, done: int, total: int | None, unit: str) -> None:
        if not self.enabled:
            return
        with self._lock:
            now = self.clock()
            if stage != self._stage:
                self._end_line()
                self._stage, self._start, self._shown = stage, now, False
            self._last = (stage, done, total, unit)
            self._write(now)
        if self.tick and self._thread is None:
            self._thread = threading.Thread(target=self._ticking, daemon=True)
            self._thread.start()

    def _write(self, now: float) -> None:
        stage, done, total, unit = self._last
        elapsed = now - self._start
        if elapsed < self.min_seconds:
            return
        self.stream.write("\r" + format_line(stage, done, total, unit, elapsed) + "\x1b[K")
        self.stream.flush()
        self._shown, self._written = True, now

    def _ticking(self) -> None:
        while not self._stop.wait(self.tick / 4):
            with self._lock:
                now = self.clock()
                if self._stage is not None and now - self._written >= self.tick:
                    self._write(now)

    def close(self) -> None:
        """End the last line (call when the work is done)."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
            self._thread = None
        with self._lock:
            self._end_line()
            self._stage = None

    def _end_line(self) -> None:
        if self._shown:
            self.stream.write("\n")
            self.stream.flush()
            self._shown = False


def add_progress_flags(parser) -> None:
    """``--quiet`` and ``--progress`` on a command's (argparse) parser."""
    g = parser.add_argument_group("progress (on stderr, for stages of about a second or more)")
    g.add_argument("--quiet", action="store_true", help="no progress lines")
    g.add_argument(
        "--progress", action="store_true", help="progress lines even when stderr is no terminal"
    )


def run_reporting(a) -> int:
    """Run the parsed command ``a.func(a)`` with the printer its flags ask for."""
    from freeform.engine.progress import listening

    if getattr(a, "quiet", False):  # nor the one line of freeform.engine.compiled
        os.environ["FREEFORM_QUIET"] = "1"
    printer = Printer.for_flags(getattr(a, "quiet", False), getattr(a, "progress", False))
    try:
        with listening(printer):
            return a.func(a)
    finally:
        if printer is not None:
            printer.close()
