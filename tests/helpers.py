"""Small complexes and geometric checks shared by the tests (not part of the package)."""

from __future__ import annotations

import contextlib
from pathlib import Path

import numpy as np

from freeform.engine.complex.triangulation import make_complex

#: the repository's root (README, docs, examples, freeform/)
REPO = Path(__file__).resolve().parents[1]


def wheel(k: int):
    """A centre vertex 0 with k neighbours on a ring: by symmetry the packing's ring circles are
    equal, so the centre's cyclic polygon is exactly regular (a 2k-gon)."""
    ang = 2 * np.pi * np.arange(k) / k
    verts = np.concatenate([[[0.0, 0.0]], np.stack([np.cos(ang), np.sin(ang)], 1)])
    faces = [[0, 1 + i, 1 + (i + 1) % k] for i in range(k)]
    return make_complex(faces, verts)


def seg_cross(a, b, c, d, eps=1e-12):
    """Whether segments ab and cd (complex endpoints) cross properly (interiors meet)."""

    def cr(p, q, r):
        return ((q - p).conjugate() * (r - p)).imag

    d1, d2 = cr(c, d, a), cr(c, d, b)
    d3, d4 = cr(a, b, c), cr(a, b, d)
    return (d1 * d2 < -eps) & (d3 * d4 < -eps)


def point_in_polygon(p, poly):
    """Crossing-number test; poly is an (n,) complex array, p complex."""
    inside = False
    n = len(poly)
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        if (a.imag > p.imag) != (b.imag > p.imag):
            x = a.real + (p.imag - a.imag) * (b.real - a.real) / (b.imag - a.imag)
            if p.real < x:
                inside = not inside
    return inside


def polygon_area(poly):
    """Signed area of an (n,) complex polygon (positive counter-clockwise)."""
    return 0.5 * float((poly.conjugate() * np.roll(poly, -1)).imag.sum())


def listed(data: dict) -> dict:
    """A design file's derived geometry (``--with-geometry``: one array per column,
    docs/formats.md) as lists of objects, one per item (``{"points": ..., "closed": ...}`` per
    strand, ...), so that a test reads each item by its name. The file's other keys are kept."""
    out = dict(data)

    def split(col: dict, extra: dict) -> list[dict]:
        ptr = col["ptr"]
        return [
            {"points": col["points"][ptr[i] : ptr[i + 1]], **{k: v[i] for k, v in extra.items()}}
            for i in range(len(ptr) - 1)
        ]

    if isinstance(data.get("strands"), dict):
        out["strands"] = split(data["strands"], {"closed": data["strands"]["closed"]})
    if isinstance(data.get("polygons"), dict):
        pg = data["polygons"]
        vertex = [None if v < 0 else v for v in pg["vertex"]]
        out["polygons"] = split(pg, {"kind": pg["kind"], "vertex": vertex})
    for name in ("crossings", "rosettes"):
        col = data.get(name)
        if isinstance(col, dict):
            keys = list(col)
            out[name] = [
                dict(zip(keys, row, strict=True)) for row in zip(*col.values(), strict=True)
            ]
    return out


@contextlib.contextmanager
def plain_pic():
    """Evaluate motifs with θ on every free filler line (no line turning): the construction the
    loop-by-loop reference (tests/engine/reference.py) rebuilds. Turning is tested on its own
    (tests/engine/pattern/test_turn.py)."""
    import sys

    import pytest

    import freeform.engine.pattern.motifs  # noqa: F401  (the evaluation module, by name)

    ev = sys.modules["freeform.engine.pattern.motifs.evaluate"]
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(ev, "turn_lines", lambda mt, pick, theta, pts, ok: ok)
        yield


# ----------------------------------------------------------------------------- symmetry


def _element(n: int, mirror: bool, k: int, w: np.ndarray) -> np.ndarray:
    """Rotation by 2πk/n, after the mirror in the real axis if ``mirror`` (frame points w)."""
    return np.exp(2j * np.pi * k / n) * (np.conj(w) if mirror else w)


def _rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(K, 4) rows (x0, y0, x1, y1) of segments from a to b."""
    return np.stack([a.real, a.imag, b.real, b.imag], 1)


def symmetry_mismatch(m) -> float:
    """A symmetric design's (a settled ``engine.model.Model``) largest distance, over its
    group's elements, from a mapped segment to the nearest segment, over the pattern's size
    (about the centre circle, along the packing's mirror). The elements are written out here
    (rotations e^{2πik/N}, then the mirror in the real axis), not taken from the engine."""
    from scipy.spatial import cKDTree

    from freeform.engine.packing.symmetry import packing_axis

    sym = m.complex.symmetry
    z = m.packing.centers[:, 0] + 1j * m.packing.centers[:, 1]
    c = z[sym.centre_vertex]
    phi = packing_axis(sym, z)
    seg = np.asarray(m.design.segments).reshape(-1, 4)
    a = np.exp(-1j * phi) * (seg[:, 0] + 1j * seg[:, 1] - c)
    b = np.exp(-1j * phi) * (seg[:, 2] + 1j * seg[:, 3] - c)
    size = float(np.abs(np.concatenate([a, b])).max())
    tree = cKDTree(np.concatenate([_rows(a, b), _rows(b, a)]) / size)  # either way round
    n, kinds = sym.group.n, (False, True) if sym.group.kind == "d" else (False,)
    worst = 0.0
    for mirror in kinds:
        for k in range(n):
            ga, gb = _element(n, mirror, k, a), _element(n, mirror, k, b)
            d, _ = tree.query(_rows(ga, gb) / size)
            worst = max(worst, float(d.max()))
    return worst


#: a wallpaper group's elements in the packing's frame (origin at vertex 0, the first lattice
#: vector along +x): rotation order N, mirror-type elements' w ↦ ε^k (μ w̄ + t), t in lattice
#: coordinates; written out here from the groups' definitions, not taken from the engine
WALLPAPER = {
    "p1": (1, None, (0, 0)),
    "p2": (2, None, (0, 0)),
    "p3": (3, None, (0, 0)),
    "p4": (4, None, (0, 0)),
    "p6": (6, None, (0, 0)),
    "p31m": (3, 1, (0, 0)),
    "p3m1": (3, -1, (0, 0)),
    "p4m": (4, 1, (0, 0)),
    "p4g": (4, 1, (0.5, 0.5)),
    "p6m": (6, 1, (0, 0)),
}


def wallpaper_mismatch(m, group: str) -> float:
    """A torus design's (a settled Model) largest distance, over the group's elements taken
    modulo the lattice, from a mapped segment of one period to the nearest segment of the
    pattern, over the period's size |w1|."""
    from scipy.spatial import cKDTree

    w1, w2 = (complex(*v) for v in np.asarray(m.packing.lattice))
    c = complex(*m.packing.centers[0])
    det = (np.conj(w1) * w2).imag

    def home(a, b):  # both ends moved by the lattice vector that puts a's midpoint in the cell
        mid = (a + b) / 2 - c
        i = np.floor((np.conj(mid) * w2).imag / det)
        j = np.floor((np.conj(w1) * mid).imag / det)
        return a - i * w1 - j * w2, b - i * w1 - j * w2

    seg = np.asarray(m.design.segments).reshape(-1, 4)
    a, b = home(seg[:, 0] + 1j * seg[:, 1], seg[:, 2] + 1j * seg[:, 3])
    size = abs(w1)
    shifts = [i * w1 + j * w2 for i in (-1, 0, 1) for j in (-1, 0, 1)]
    rows = [_rows(a + s, b + s) for s in shifts] + [_rows(b + s, a + s) for s in shifts]
    tree = cKDTree(np.concatenate(rows) / size)
    n, mu, t = WALLPAPER[group]
    glide = t[0] * w1 + t[1] * w2
    worst = 0.0
    for mirror in (False, True) if mu else (False,):
        for k in range(n):
            eps = np.exp(2j * np.pi * k / n)

            def f(z, eps=eps, mirror=mirror):
                w = z - c
                return c + (eps * (mu * np.conj(w) + glide) if mirror else eps * w)

            ga, gb = home(f(a), f(b))
            d, _ = tree.query(_rows(ga, gb) / size)
            worst = max(worst, float(d.max()))
    return worst
