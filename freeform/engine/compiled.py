"""Compiled kernels that compile only where it pays: :func:`kernel`, the engine's ``@njit``.

The engine's sequential passes (strand and face walks, motif rows, the sphere's rays, the
rosette finish) are written once as plain Python loops over numpy arrays and compiled by numba.
Compiling all of them takes some 20 s of CPU, once per machine (the machine code is cached);
interpreting the same loops costs about 5 ms per thousand elements. So a kernel compiles only
when its work is large enough, or it has been interpreted long enough, for the compile to pay:

- called with arrays of at most :data:`SMALL` elements (a design of up to about two thousand
  points), it runs as Python, unless it is already compiled in this process or its machine code
  is in the cache, which then loads in milliseconds;
- called with larger arrays, or once this process has spent :data:`INTERPRETED_BUDGET_S`
  interpreting it (a viewer evaluating the same small design every frame), it compiles, with
  one line on stderr the first time a process compiles anything (unless ``FREEFORM_QUIET`` is
  set, as ``--quiet`` does);
- a per-frame kernel given a ``fallback`` (the same pass vectorised in numpy) runs that instead
  of the interpreted loops, and compiles once the fallback has run that long.

A kernel called from a compiled kernel is compiled with it (numba), and one called from an
interpreted kernel is interpreted with it, so a walk runs one way throughout.

The cache lives outside the installed package, in ``$FREEFORM_CACHE_DIR``, else
``$XDG_CACHE_HOME/freeform``, else ``~/.cache/freeform``: numba is told before it is imported
(``NUMBA_CACHE_DIR``, unless set already), so nothing is written into site-packages.
"""

from __future__ import annotations

import contextlib
import contextvars
import os
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path


def cache_dir() -> Path:
    """Where compiled kernels are cached: ``$FREEFORM_CACHE_DIR``, else
    ``$XDG_CACHE_HOME/freeform``, else ``~/.cache/freeform``."""
    if os.environ.get("FREEFORM_CACHE_DIR"):
        return Path(os.environ["FREEFORM_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "freeform"


if "numba" not in sys.modules:  # numba reads its cache directory once, when it is imported
    os.environ.setdefault("NUMBA_CACHE_DIR", str(cache_dir() / "numba"))

from numba.core.registry import CPUDispatcher  # noqa: E402 (after NUMBA_CACHE_DIR)

#: the largest array (elements) a kernel that is not compiled yet is interpreted for
SMALL = 100_000
#: seconds a process interprets one kernel before compiling it pays
INTERPRETED_BUDGET_S = 2.0

#: set while an interpreted kernel runs: the kernels it calls are interpreted too
_interpreting: contextvars.ContextVar[bool] = contextvars.ContextVar(
    "freeform_interpreting", default=False
)
_announced = False


class Kernel(CPUDispatcher):
    """A numba dispatcher (compiled code calls it as any ``@njit`` function) whose calls from
    Python interpret it while that is cheaper than compiling (the module docstring)."""

    #: a vectorised numpy function computing the same (``@kernel(fallback=...)``): called instead
    #: of interpreting the loops, so that a per-frame kernel costs what numpy does until it is
    #: compiled; None: the loops are interpreted
    fallback: Callable | None = None

    def __call__(self, *args):
        if getattr(self, "_ready", False) and not _interpreting.get():
            # compiled already: straight to numba (asking ``signatures`` hashes every type,
            # ~0.1 ms a call, more than a per-frame kernel's work)
            return super().__call__(*args)
        if self._interpreted(args) and self.fallback is not None and not _interpreting.get():
            start = time.perf_counter()
            try:
                return self.fallback(*args)
            finally:
                self._spent = getattr(self, "_spent", 0.0) + time.perf_counter() - start
        if self._interpreted(args):
            import numpy as np

            start = time.perf_counter()
            token = _interpreting.set(True)
            try:
                with np.errstate(all="ignore"):  # as compiled: inf and nan, no warning
                    return self.py_func(*args)
            finally:
                _interpreting.reset(token)
                self._spent = getattr(self, "_spent", 0.0) + time.perf_counter() - start
        if not self.signatures and not self._cached():
            _announce()
        self._ready = True
        return super().__call__(*args)

    def _interpreted(self, args: tuple) -> bool:
        if _interpreting.get():
            return True
        if self.signatures or self._cached():
            return False  # compiled here already, or loads from the cache
        if getattr(self, "_spent", 0.0) > INTERPRETED_BUDGET_S:
            return False
        return max((len(a) for a in args if hasattr(a, "__len__")), default=0) <= SMALL

    def _cached(self) -> bool:
        """Whether numba's cache holds machine code of this kernel for its present source (an
        index written for another version of the file counts as none); asked once."""
        found = getattr(self, "_found", None)
        if found is None:
            try:
                found = bool(self._cache._cache_file._load_index())
            except (AttributeError, OSError, EOFError, ValueError):  # another numba's layout
                found = False
            self._found = found
        return found


def kernel(
    fn: Callable | None = None,
    *,
    error_model: str | None = None,
    fallback: Callable | None = None,
):
    """``@kernel`` (or ``@kernel(error_model="numpy")``): ``fn`` as a :class:`Kernel`, compiled
    in nopython mode and cached, as ``@njit(cache=True)`` would make it. ``fallback``: a numpy
    function of the same arguments and result, run where the loops would be interpreted (a
    per-frame pass: numpy's speed until it compiles, never the interpreter's)."""

    def wrap(f: Callable) -> Kernel:
        options: dict = {"nopython": True, "boundscheck": None}
        if error_model is not None:
            options["error_model"] = error_model
        k = Kernel(py_func=f, locals={}, targetoptions=options)
        k.fallback = fallback
        k.enable_caching()
        return k

    return wrap(fn) if fn is not None else wrap


@contextlib.contextmanager
def compiled() -> Iterator[None]:
    """Inside the block kernels compile at their first call, whatever its size (the
    benchmarks: their timings then measure machine code, the compile done in the warm-up)."""
    global SMALL
    old, SMALL = SMALL, -1
    try:
        yield
    finally:
        SMALL = old


def _announce() -> None:
    global _announced
    if _announced or os.environ.get("FREEFORM_QUIET"):
        return
    _announced = True
    print(
        f"freeform: compiling the kernels for large designs, once on this machine (about 20 s; "
        f"cached in {cache_dir()})",
        file=sys.stderr,
        flush=True,
    )


#: the modules' warm-ups (:func:`warm_up`), for :func:`compile_ahead`
_WARM_UPS: list[Callable[[], None]] = []


def warm_up(fn: Callable[[], None]) -> Callable[[], None]:
    """``@warm_up``: a module's calls of its kernels with tiny arrays of the types the engine
    passes, run once now (at import: each kernel in the cache loads, the others stay Python) and
    again by :func:`compile_ahead`."""
    _WARM_UPS.append(fn)
    fn()
    return fn


def compile_ahead() -> None:
    """Compile (or load) every kernel imported so far for the types the engine passes, now (the
    benchmarks, before they time anything)."""
    with compiled():
        for fn in _WARM_UPS:
            fn()
