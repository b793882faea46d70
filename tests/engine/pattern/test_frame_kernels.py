"""The motifs' per-frame kernels (engine/pattern/motifs/kernels.py): compiled, they give what
the numpy passes they replaced give (their fallbacks, run until a kernel is compiled), the
flags exactly and the points to the update tolerance, fallbacks and turned lines included."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from freeform.engine import compiled
from freeform.engine.complex.generators import delaunay, grid_gadgets
from freeform.engine.design.planar import build_structure
from freeform.engine.pattern.motifs import kernels
from freeform.engine.tolerances import UPDATE_TOL

EVALUATE = sys.modules["freeform.engine.pattern.motifs.evaluate"]
KERNELS = ("meet", "star_shaped", "concave", "rays", "star_points")
#: (τ, θ°): the defaults, and corners where fillers fall back and lines turn
FRAMES = [(0.8, 72.0), (0.6, 50.0), (0.9, 85.0), (0.7, 40.0), (0.5, 88.0)]


@pytest.fixture(scope="module", params=["delaunay", "gadgets"])
def structure(request):
    cx = delaunay(300, seed=3) if request.param == "delaunay" else grid_gadgets((8, 8), seed=1)
    return build_structure(cx)


def _frames(structure, monkeypatch, numpy: bool) -> list:
    for name in KERNELS:
        k = getattr(kernels, name)
        monkeypatch.setattr(kernels, name, k.fallback if numpy else k)
    with compiled.compiled():  # the kernels compile at their first call, whatever its size
        return [
            EVALUATE.evaluate(structure.motifs, tau, np.radians(theta), structure.cache)
            for tau, theta in FRAMES
        ]


def test_the_compiled_kernels_give_the_numpy_passes(structure, monkeypatch) -> None:
    fast = _frames(structure, monkeypatch, numpy=False)
    slow = _frames(structure, monkeypatch, numpy=True)
    assert sum(int((~g.apex_ok).sum()) for g in slow) > 0  # fallbacks were exercised
    for a, b in zip(fast, slow, strict=True):
        assert np.array_equal(a.apex_ok, b.apex_ok)
        assert np.array_equal(a.star_ok, b.star_ok)
        assert np.abs(a.points - b.points).max() <= 10 * UPDATE_TOL


def test_every_per_frame_kernel_has_a_numpy_fallback() -> None:
    # a per-frame kernel interpreted as Python loops would cost ~5 ms per thousand elements
    for name in KERNELS:
        assert getattr(kernels, name).fallback is not None
