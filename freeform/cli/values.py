"""Values of the command line read from text and checked: ``--size`` and ``--window`` against
the limits (engine/limits.py; refused in one line before anything is allocated), and the
generator options ``--grid``, ``--gadget-probs`` and ``--gaps``. Every error is one line naming
the flag."""

from __future__ import annotations

from freeform.engine.errors import ParameterError, show
from freeform.engine.limits import check, limit


def parse_window(text: str | None, design, cut: bool = True):
    """--window X0,Y0,X1,Y1 (world units) for a periodic design, else None. Only a cut SVG
    (``cut``) holds every period's circles at once (limit ``periodic_circles``); a painted SVG
    holds one period and a ``<use>`` per period, a PNG draws instances of one period
    (``render.wallpaper.stamped`` checks the primitives it would draw)."""
    import numpy as np  # a design is at hand: numpy is loaded (freeform --help needs none)

    from freeform.engine.geometry import cross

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
    cell = abs(cross(lat[0], lat[1]))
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


def parse_grid(text: str) -> tuple[int, int]:
    """'WxH' → (W, H)."""
    try:
        w, h = text.lower().split("x")
        return int(w), int(h)
    except ValueError:
        raise ParameterError(f"--grid: expected WxH such as 12x8 (got {text!r})") from None


def parse_aspect(text: str) -> float:
    """'W:H' (16:10) or a number (1.6) → the width over the height (checked by the generator).

    >>> parse_aspect("16:10"), parse_aspect("0.5")
    (1.6, 0.5)
    """
    try:
        w, _, h = text.partition(":")
        ratio = float(w) / float(h) if h.strip() else float(w)
    except (ValueError, ZeroDivisionError):
        ratio = float("nan")
    if not ratio == ratio:  # NaN: not W:H
        raise ParameterError(f"--aspect: expected W:H such as 16:10, or a ratio (got {text!r})")
    return ratio


def parse_probs(text: str) -> tuple[float, float, float]:
    """'DIAG,SQUARE,BOWTIE' → three chances (checked by the generator)."""
    try:
        p = tuple(float(x) for x in text.split(","))
    except ValueError:
        p = ()
    if len(p) != 3:
        raise ParameterError(
            f"--gadget-probs: expected three numbers DIAG,SQUARE,BOWTIE such as 0.4,0.3,0.3 "
            f"(got {text!r})"
        )
    return p


def parse_gaps(text: str) -> tuple[int, ...]:
    """'G' or 'G1,G2,...' → plain ring vertices after each bowtie (bowtie-star)."""
    try:
        g = tuple(int(x) for x in text.split(","))
    except ValueError:
        g = ()
    if not g:
        raise ParameterError(f"--gaps: expected G or G1,G2,... such as 1 or 0,2,0 (got {text!r})")
    return g


def parse_tiling(text: str) -> tuple[int, int]:
    """'P,Q' → (P, Q) (checked by the generator)."""
    try:
        p, q = text.split(",")
        return int(p), int(q)
    except ValueError:
        raise ParameterError(f"--tiling: expected P,Q such as 7,3 (got {text!r})") from None
