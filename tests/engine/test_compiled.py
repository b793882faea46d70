"""Kernels compile only where it pays (freeform/engine/compiled.py): small calls run as Python,
large ones compile, a kernel called from an interpreted one is interpreted with it, and the
compile is announced once on stderr."""

from __future__ import annotations

import numpy as np

from freeform.engine import compiled
from freeform.engine.compiled import SMALL, Kernel


def _uncached(f) -> Kernel:
    """A kernel as ``@kernel`` makes it, but with no cache on disk (the test leaves none)."""
    return Kernel(py_func=f, locals={}, targetoptions={"nopython": True, "boundscheck": None})


def _inner(x):
    return x * 2


inner = _uncached(_inner)


def _outer(a):
    s = 0
    for v in a:
        s += inner(v)
    return s


outer = _uncached(_outer)


def test_a_small_call_is_interpreted_and_a_large_one_compiled(monkeypatch, capsys):
    monkeypatch.delenv("FREEFORM_QUIET", raising=False)
    monkeypatch.setattr(compiled, "_announced", False)
    small = np.arange(10, dtype=np.int64)
    assert outer(small) == 90
    assert not outer.signatures and not inner.signatures  # nothing compiled: both ran as Python
    assert capsys.readouterr().err == ""
    large = np.ones(SMALL + 1, np.int64)
    assert outer(large) == 2 * (SMALL + 1)
    assert outer.signatures  # compiled, with inner inside it
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith("freeform: compiling")
    assert outer(small) == 90  # compiled now: small calls use the machine code
    assert capsys.readouterr().err == ""  # announced once per process


def test_the_cache_is_outside_the_package(monkeypatch, tmp_path):
    monkeypatch.setenv("FREEFORM_CACHE_DIR", str(tmp_path))
    assert compiled.cache_dir() == tmp_path
    monkeypatch.delenv("FREEFORM_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert compiled.cache_dir() == tmp_path / "freeform"


def _total(a):
    s = 0
    for v in a:
        s += v
    return s


def test_a_per_frame_kernel_runs_its_numpy_fallback_until_it_compiles(monkeypatch):
    calls = []

    def fallback(a):
        calls.append(len(a))
        return int(np.sum(a))

    total = _uncached(_total)
    total.fallback = fallback
    small = np.arange(10, dtype=np.int64)
    assert total(small) == 45 and calls == [10]  # numpy, not the interpreted loop
    assert not total.signatures
    monkeypatch.setattr(total, "_spent", compiled.INTERPRETED_BUDGET_S + 1.0, raising=False)
    assert total(small) == 45 and calls == [10]  # the fallback has run long enough: compiled
    assert total.signatures
    assert total(small) == 45 and calls == [10]  # and machine code from then on
