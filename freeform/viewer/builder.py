"""Building designs off the render thread.

A change of complex (generator, size, seed, file) or of ``layers``/``solver`` needs the whole
pipeline: load or generate the complex, pack its circles, build the patch, motif and strand
structure. That takes from milliseconds to many seconds, so it runs on one worker thread while
the render thread keeps drawing the old design and shows :attr:`Builder.progress`.

Requests are *latest wins*: a request made while another waits replaces it (a slider dragged
through ten sizes builds the last one, not ten). The job already running finishes, and its
result is still handed back (it is tagged with its request's number, so the caller can tell a
superseded result from the one it wants). The packing of the most recent complex is kept, so a
change of ``layers`` alone does not re-pack; nothing else is cached, so memory stays flat over
any number of builds.

Every failure becomes a :class:`BuildResult` with ``error`` set to a one-line message; the
worker never dies.
"""

from __future__ import annotations

import logging
import os
import threading
import time
import traceback
from dataclasses import dataclass, field

from freeform.engine.complex import Complex
from freeform.engine.design import Design, Structure, build_structure, evaluate
from freeform.engine.designfile import params_from_dict
from freeform.engine.errors import FreeformError
from freeform.engine.packing import Packing, pack
from freeform.engine.params import Params
from freeform.sources import Source, load

log = logging.getLogger("freeform.viewer")

#: (stage name, fraction of the work done when the stage starts)
STAGES = (("reading the complex", 0.0), ("packing circles", 0.1), ("building motifs", 0.55))


@dataclass(frozen=True)
class BuildRequest:
    """What to build. ``complex`` (already loaded) skips reading ``source``; with
    ``file_params`` the parameters stored in a design file replace ``params``' (τ, θ, layers)."""

    source: Source
    params: Params
    complex: Complex | None = None
    file_params: bool = False
    tag: object = None  # the caller's label (e.g. a playlist position), returned unchanged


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

    @property
    def ok(self) -> bool:
        return self.error is None


@dataclass
class Progress:
    """The running job, for the progress indicator (read from the render thread)."""

    running: bool = False
    stage: str = ""
    fraction: float = 0.0
    started: float = field(default_factory=time.perf_counter)
    label: str = ""

    @property
    def elapsed(self) -> float:
        return time.perf_counter() - self.started


def _packing_key(req: BuildRequest, cx: Complex, params: Params) -> tuple:
    """When two requests share a packing: the same complex object, generator options, or file
    (path, size and modification time, so an edited file is packed again)."""
    if req.complex is not None:
        return ("object", id(cx), params.solver)
    if req.source.is_file:
        st = os.stat(req.source.complex)
        return (
            "file",
            os.path.abspath(req.source.complex),
            st.st_size,
            st.st_mtime_ns,
            params.solver,
        )
    return ("generator", req.source, params.solver)


class Builder:
    """One worker thread that turns :class:`BuildRequest` s into :class:`BuildResult` s."""

    def __init__(self) -> None:
        self._cv = threading.Condition()
        self._pending: tuple[int, BuildRequest] | None = None
        self._done: list[BuildResult] = []
        self._number = 0
        self._closed = False
        self._packing_key: tuple | None = None
        self._packing: tuple[Complex, Packing] | None = None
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

    def poll(self) -> list[BuildResult]:
        """The results finished since the last call (never blocks)."""
        with self._cv:
            done, self._done = self._done, []
            return done

    @property
    def busy(self) -> bool:
        """Whether a job is running or waiting."""
        with self._cv:
            return self.progress.running or self._pending is not None

    def wait(self, timeout: float | None = None) -> bool:
        """Block until idle (tests and scripted start-up); False on timeout."""
        end = None if timeout is None else time.perf_counter() + timeout
        with self._cv:
            while self.progress.running or self._pending is not None:
                left = None if end is None else end - time.perf_counter()
                if left is not None and left <= 0:
                    return False
                self._cv.wait(left)
            return True

    def close(self) -> None:
        """Stop the worker (a running job finishes in the background; the thread is a daemon)."""
        with self._cv:
            self._closed = True
            self._pending = None
            self._cv.notify_all()
        self._thread.join(timeout=0.5)

    # -- worker thread ---------------------------------------------------------------------

    def _stage(self, i: int) -> None:
        name, frac = STAGES[i]
        self.progress.stage, self.progress.fraction = name, frac

    def _run(self) -> None:
        while True:
            with self._cv:
                while self._pending is None and not self._closed:
                    self._cv.wait()
                if self._closed:
                    return
                number, req = self._pending  # type: ignore[misc]
                self._pending = None
                self.progress = Progress(True, "", 0.0, time.perf_counter(), req.source.describe())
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
            if cx is None:
                cx, stored = load(req.source)
                if req.file_params and stored:
                    params = params_from_dict(stored, params)
            self._stage(1)
            key = _packing_key(req, cx, params)
            if self._packing is not None and self._packing_key == key:
                cx, pk = self._packing
            else:
                self._packing = None  # drop the old one before packing the new complex
                pk = pack(cx, params.solver)
                self._packing_key, self._packing = key, (cx, pk)
            self._stage(2)
            structure = build_structure(cx, params.layers, params.solver, packing=pk)
            design = evaluate(structure, params)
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
        return BuildResult(number, req, params, structure, design, None, time.perf_counter() - t0)
