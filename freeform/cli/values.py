"""Values of the command line that need checking against the limits: ``--size`` and
``--window`` (engine/limits.py; refused in one line before anything is allocated)."""

from __future__ import annotations

import numpy as np

from freeform.engine.errors import ParameterError, show
from freeform.engine.limits import check, limit


def parse_window(text: str | None, design, cut: bool = True):
    """--window X0,Y0,X1,Y1 (world units) for a periodic design, else None. Only a cut SVG
    (``cut``) holds every period's circles at once (limit ``periodic_circles``); a painted SVG
    holds one period and a ``<use>`` per period, a PNG draws instances of one period
    (``render.wallpaper.stamped`` checks the primitives it would draw)."""
    if text is None:
        return None
    if not design.periodic:
        raise ParameterError(
            "--window needs a periodic design (a torus complex); a finite "
            "design is always drawn whole"
        )
    try:
        x0, y0, x1, y1 = (float(v) for v in text.split(","))
    except ValueError:
        raise ParameterError(
            f"--window: expected X0,Y0,X1,Y1 in world units (got {show(text)})"
        ) from None
    if not all(map(np.isfinite, (x0, y0, x1, y1))) or not (x1 > x0 and y1 > y0):
        raise ParameterError(
            f"--window: {show(text)} is not a rectangle (need finite X1 > X0, Y1 > Y0)"
        )
    lat = np.asarray(design.structure.packing.lattice).reshape(-1)
    if lat.dtype.kind != "c":
        lat = lat.reshape(-1, 2) @ np.array([1, 1j])
    cell = abs((np.conj(lat[0]) * lat[1]).imag)
    with np.errstate(all="ignore"):
        periods = (x1 - x0) / cell * (y1 - y0) if cell > 0 else np.inf
    check("window_periods", float(periods), "--window: its area in periods")
    if cut:
        n = design.structure.complex.n_vertices
        check("periodic_circles", float(periods) * n, "--window: circles in it")
    return (x0, y0, x1, y1)


def parse_size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise ParameterError(
            f"--size: expected WxH in pixels such as 1600x1200 (got {show(text)})"
        ) from None
    side = int(limit("image_side"))
    if not (1 <= w <= side and 1 <= h <= side):
        raise ParameterError(
            f"--size: {show(w, 40)}x{show(h, 40)} is out of range (1 to {side} pixels a side)"
        )
    check("image_pixels", w * h, f"--size {w}x{h}")
    return w, h
