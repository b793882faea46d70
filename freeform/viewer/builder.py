"""The builder thread: everything expensive about a design, off the render thread.

Two kinds of work, each *latest wins* (a request made while another of its kind waits
replaces it: a slider dragged through ten sizes builds the last one, not ten):

- **builds** (:meth:`Builder.request`): a change of complex (generator, size, seed, file) or of
  ``layers``/``solver`` needs a new :class:`~freeform.engine.model.Model`: load or generate
  the complex, pack its circles, build the patch, motif and strand structure (and, with auto
  τ, optimise τ). That takes from milliseconds to many seconds; the render thread keeps drawing
  the old design meanwhile and shows :attr:`Builder.progress`. The job already running
  finishes, and its result is still handed back (tagged with its request's number, so the
  caller can tell a superseded result from the one it wants). The model of the most recent
  complex is kept, so a change of ``layers`` alone does not re-pack (``Model.rebuilt``);
  nothing else is kept, so memory stays flat over any number of builds.
- **refreshes** (:meth:`Builder.refresh`): the background work a model's frame path asks for
  (``Model.wanted``: a bowtie barrel's X/PIC flip, auto τ for a new start). They are short
  and run before a waiting build, but start at most every :data:`REFRESH_GAP_S` (τ or θ
  animated ask every frame); auto τ's optimiser itself runs in a worker process
  (``solver.py``: off this interpreter's lock, so frames keep their pace). The caller gives
  each result back to its model (``Model.adopt``), which drops it if the model moved on
  meanwhile.

Every failure becomes a result with ``error`` set to a one-line message; the worker never dies.
"""

from __future__ import annotations

import logging
import os
import threading
import time
import traceback
from dataclasses import dataclass, field

from freeform.engine.complex.triangulation import Complex
from freeform.engine.design.planar import Design, Structure
from freeform.engine.errors import FreeformError
from freeform.engine.io.encode import params_from_dict
from freeform.engine.model import Model, Refresh, Refreshed
from freeform.engine.params import Params
from freeform.engine.progress import format_line, listening
from freeform.render.style.look import Look
from freeform.sources import Source, load_any
from freeform.viewer.solver import ProcessSolver

log = logging.getLogger("freeform.viewer")

#: the least time between the starts of two refreshes (seconds)
REFRESH_GAP_S = 0.2


def run_refresh(job: Refresh, look: Look | None = None, minimise=None) -> Refreshed:
    """Run a model's background work (``Refresh.run``) and, when it made a new structure (an
    X/PIC flip) and ``look`` is given, warm that structure's drawing with ``look``
    (``render.plane.live.warm_drawing``: composition, runs, faces, triangles, for the design at the
    job's parameters), so that the render thread adopting it only uploads buffers."""
    done = job.run(minimise)
    if look is not None and done.structure is not job.structure:
        from freeform.engine.design.planar import evaluate
        from freeform.render.plane.live import warm_drawing

        design = evaluate(done.structure, job.params, tau_field=done.tau_field, optimise=False)
        warm_drawing(done.structure, look, design)
    return done


#: (stage name, fraction of the work done when the stage starts)
STAGES = (("reading the complex", 0.0), ("packing circles", 0.1), ("building motifs", 0.55))

#: where the engine's stages (:mod:`freeform.engine.progress`) run on the bar: (start, end)
ENGINE_SPAN = {
    "complex": (0.0, 0.1),
    "radii": (0.1, 0.45),
    "layout": (0.45, 0.55),
    "patch": (0.55, 0.65),
    "motifs": (0.65, 0.75),
    "strands": (0.75, 0.95),
}


@dataclass(frozen=True)
class BuildRequest:
    """What to build. ``complex`` (already loaded) skips reading ``source``; with
    ``file_params`` the parameters stored in a design file replace ``params``' (τ, θ, layers)."""

    source: Source
    params: Params
    complex: Complex | None = None
    file_params: bool = False
    tag: object = None  # the caller's label (e.g. a playlist position), returned unchanged
    make: object = None  # () -> Complex, run on the builder thread (the editor's drags)


@dataclass(frozen=True, eq=False)
class BuildResult:
    """A finished build: ``design`` (at the request's parameters) or ``error``."""

    number: int
    request: BuildRequest
    params: Params
    structure: Structure | None = None
    design: Design | None = None
    error: str | None = None
    seconds: float = 0.0
    model: Model | None = None  # the settled model of the design (what the viewer drives)

    @property
    def ok(self) -> bool:
        return self.error is None


@dataclass(frozen=True, eq=False)
class RefreshResult:
    """A finished :class:`~freeform.engine.model.Refresh`: ``done`` (for ``Model.adopt``) or
    ``error``."""

    job: Refresh
    done: Refreshed | None = None
    error: str | None = None
    seconds: float = 0.0

    @property
    def ok(self) -> bool:
        return self.error is None


@dataclass
class Progress:
    """The running job, for the progress indicator (read from the render thread).

    ``stage`` is what the indicator says: the builder's step (:data:`STAGES`) and, once the
    engine reports within it, the engine's stage with its count, rate and ETA in the words
    of the command line's progress line (``packing circles: radii: 3 Newton steps, 2.1/s
    (1 s)``); ``fraction`` moves on with the engine's counts (:data:`ENGINE_SPAN`) and never
    goes back. ``engine`` is the engine stage reporting now ("" before the step's first)."""

    running: bool = False
    stage: str = ""
    fraction: float = 0.0
    started: float = field(default_factory=time.perf_counter)
    label: str = ""
    step: str = ""
    engine: str = ""
    engine_started: float = 0.0

    @property
    def elapsed(self) -> float:
        return time.perf_counter() - self.started

    def begin_step(self, name: str, fraction: float) -> None:
        self.step, self.engine = name, ""
        self.stage, self.fraction = name, max(self.fraction, fraction)

    def heard(self, stage: str, done: int, total: int | None, unit: str) -> None:
        """An engine report (a :func:`freeform.engine.progress.listening` listener)."""
        now = time.perf_counter()
        if stage != self.engine:
            self.engine, self.engine_started = stage, now
        line = format_line(stage, done, total, unit, now - self.engine_started)
        self.stage = f"{self.step}: {line}" if self.step else line
        lo, hi = ENGINE_SPAN.get(stage, (self.fraction, self.fraction))
        # no total (Newton steps): creep toward the end of the span, never reaching it
        part = min(done / total, 1.0) if total else done / (done + 4.0)
        self.fraction = max(self.fraction, lo + (hi - lo) * part)


def _complex_key(req: BuildRequest, cx: Complex) -> tuple:
    """When two requests are of the same complex (so one model serves both): the same complex
    object, generator options, or file (path, size and modification time, so an edited file is
    packed again)."""
    if req.complex is not None or req.make is not None:
        return ("object", id(cx))
    if req.source.is_file:
        st = os.stat(req.source.complex)
        return (
            "file",
            os.path.abspath(req.source.complex),
            st.st_size,
            st.st_mtime_ns,
        )
    return ("generator", req.source)


class Builder:
    """One worker thread that turns :class:`BuildRequest` s into :class:`BuildResult` s."""

    def __init__(self) -> None:
        self._cv = threading.Condition()
        self._pending: tuple[int, BuildRequest] | None = None
        self._pending_refresh: Refresh | None = None
        self._refresh_look: Look | None = None  # the look of the latest refresh asked for
        self._refreshing = False
        self._done: list[BuildResult | RefreshResult] = []
        self._number = 0
        self._closed = False
        self._last: tuple[tuple, Model] | None = None  # the latest complex's model, by key
        self._refresh_at = 0.0  # when the next auto-τ re-optimisation may start
        self._solver = ProcessSolver()
        self.refresh_gap_s = REFRESH_GAP_S
        self.progress = Progress()
        self._thread = threading.Thread(target=self._run, name="freeform-builder", daemon=True)
        self._thread.start()

    # -- render thread ---------------------------------------------------------------------

    def request(self, req: BuildRequest) -> int:
        """Queue ``req`` (replacing a request still waiting); returns its number."""
        with self._cv:
            self._number += 1
            self._pending = (self._number, req)
            self._cv.notify()
            return self._number

    def start_solver(self, wait: bool = False) -> bool:
        """Start auto τ's worker process now (``solver.ProcessSolver``), so that the first
        re-optimisation does not wait for it; with ``wait``, until it is up. False if it
        cannot start (auto τ then optimises on this thread)."""
        return self._solver.wait_ready() if wait else self._solver.start()

    def refresh(self, job: Refresh, look: Look | None = None) -> None:
        """Queue a model's background work (replacing a refresh still waiting); ``look``: the
        look the new structure of an X/PIC flip will be drawn with (see :func:`run_refresh`)."""
        with self._cv:
            self._pending_refresh, self._refresh_look = job, look
            self._cv.notify()

    def poll(self) -> list[BuildResult | RefreshResult]:
        """The results finished since the last call (never blocks)."""
        with self._cv:
            done, self._done = self._done, []
            return done

    def _working(self) -> bool:
        return (
            self.progress.running
            or self._refreshing
            or self._pending is not None
            or self._pending_refresh is not None
        )

    @property
    def busy(self) -> bool:
        """Whether a job is running or waiting."""
        with self._cv:
            return self._working()

    def wait(self, timeout: float | None = None) -> bool:
        """Block until idle (tests and scripted start-up); False on timeout."""
        end = None if timeout is None else time.perf_counter() + timeout
        with self._cv:
            while self._working():
                left = None if end is None else end - time.perf_counter()
                if left is not None and left <= 0:
                    return False
                self._cv.wait(left)
            return True

    def close(self) -> None:
        """Stop the worker (a running job finishes in the background; the thread is a daemon)."""
        with self._cv:
            self._closed = True
            self._pending = self._pending_refresh = None
            self._cv.notify_all()
        self._thread.join(timeout=0.5)
        self._solver.close()

    # -- worker thread ---------------------------------------------------------------------

    def _stage(self, i: int) -> None:
        self.progress.begin_step(*STAGES[i])

    def _heard(self, stage: str, done: int, total: int | None, unit: str) -> None:
        """The engine's reports from this thread's build (they update the indicator)."""
        self.progress.heard(stage, done, total, unit)

    def _model_stage(self, name: str) -> None:
        self._stage({"pack": 1, "structure": 2}[name])

    def _next(self) -> tuple[str, object] | None:
        """Under the lock: wait for the next job, ("refresh", job) or ("build", (n, req));
        None once closed. A refresh starts at least :attr:`refresh_gap_s` after the last one
        started: τ or θ animated ask every frame (auto τ for the new start, a bowtie barrel's
        X/PIC flip), and the work then runs a few times a second instead of back to back beside
        the frames (each flip also makes the render thread draw a new structure). A build
        waiting meanwhile goes first."""
        while not self._closed:
            job, wait = self._pending_refresh, None
            if job is not None:
                wait = self._refresh_at - time.perf_counter()
                if wait <= 0:
                    self._pending_refresh, self._refreshing = None, True
                    self._refresh_at = time.perf_counter() + self.refresh_gap_s
                    return "refresh", job
            if self._pending is not None:
                pending, self._pending = self._pending, None
                return "build", pending
            self._cv.wait(wait)
        return None

    def _run(self) -> None:
        while True:
            with self._cv:
                got = self._next()
                if got is None:
                    return
                kind, what = got
                if kind == "build":
                    number, req = what  # type: ignore[misc]
                    self.progress = Progress(
                        True, "", 0.0, time.perf_counter(), req.source.describe()
                    )
            if kind == "refresh":
                result = self._refresh(what)  # type: ignore[arg-type]
                with self._cv:
                    self._done.append(result)
                    self._refreshing = False
                    self._cv.notify_all()
                continue
            with listening(self._heard):  # this thread's engine reports: the indicator
                result = self._build(number, req)
            with self._cv:
                self._done.append(result)
                self.progress = Progress()
                self._cv.notify_all()

    def _build(self, number: int, req: BuildRequest) -> BuildResult:
        t0 = time.perf_counter()
        params = req.params
        try:
            self._stage(0)
            cx = req.complex
            if cx is None and req.make is not None:
                cx = req.make()
            if cx is None:
                cx, stored = load_any(req.source)  # a sphere too (a globe)
                if req.file_params and stored:
                    params = params_from_dict(stored, params)
            self._stage(1)
            key = _complex_key(req, cx)
            last = self._last
            same = last is not None and last[0] == key
            if same and (req.complex is None and req.make is None or last[1].complex is cx):
                self._stage(2)
                model = last[1].rebuilt(params)  # the packing (or more) is reused
            else:
                self._last = None  # drop the old model before packing the new complex
                model = Model(cx, params, settle=False)
                model.settle(on_stage=self._model_stage)
            self._last = (key, model)
            structure, design = model.structure, model.design
            if not structure.kept.any():
                raise FreeformError(
                    f"{req.source.describe()}: no rosette is left with layers = {params.layers}"
                )
        except FreeformError as e:
            return BuildResult(number, req, params, error=str(e), seconds=time.perf_counter() - t0)
        except (FileNotFoundError, MemoryError) as e:
            return BuildResult(number, req, params, error=str(e), seconds=time.perf_counter() - t0)
        except Exception as e:  # noqa: BLE001 - an engine bug must not kill the viewer
            log.error("build of %s failed:\n%s", req.source.describe(), traceback.format_exc())
            msg = f"{req.source.describe()}: internal error {type(e).__name__}: {e}"
            return BuildResult(number, req, params, error=msg, seconds=time.perf_counter() - t0)
        seconds = time.perf_counter() - t0
        return BuildResult(number, req, params, structure, design, None, seconds, model)

    def _refresh(self, job: Refresh) -> RefreshResult:
        t0 = time.perf_counter()
        try:
            done = run_refresh(job, self._refresh_look, self._solver)
        except Exception as e:  # noqa: BLE001 - the old design stays; the message says why
            log.error("background update failed:\n%s", traceback.format_exc())
            msg = f"background update failed: {type(e).__name__}: {e}"
            return RefreshResult(job, error=msg, seconds=time.perf_counter() - t0)
        return RefreshResult(job, done, seconds=time.perf_counter() - t0)
