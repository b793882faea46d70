"""Periodic designs as wallpaper: copies of one period over a window, as index data.

A periodic design's strands are closed loops on the torus; unrolled they run on for ever. To
draw a window, each strand is cut where it passes into another period cell (mid-segment, where
it runs straight and nothing crosses, so the pieces' bands meet without a seam), every piece is
moved into the base cell, and the pieces and faces are stamped by the lattice translations that
reach the window.

Everything is index data fixed per structure and window: the *virtual* point table of a
wallpaper is ``(pts[a] + pts[b]) / 2 + off`` over the design's point table (a = b except at the
cuts), so a new τ or θ costs one gather per frame, like the plane.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from freeform.engine.packing.torus import cells, translations
from freeform.engine.records import frozen


@dataclass(frozen=True, eq=False)
class Wallpaper:
    """Virtual point table and strand/face structure of stamped periods.

    a, b : (W,) int64, off : (W,) complex   virtual point w = (pts[a] + pts[b]) / 2 + off
    strand_ptr (S+1,), strand_vid (P,)      strand pieces of all copies (virtual point ids)
    closed (S,), straight (P,)              closed pieces; vertices passed straight through
    over, under (C, 2)                      [piece, k] of every crossing of every copy
    face_ptr (G+1,), face_vid (F,), face_kind (G,), face_parity (G,)
    translations (K,) complex               the copies' lattice translations
    """

    a: np.ndarray
    b: np.ndarray
    off: np.ndarray
    strand_ptr: np.ndarray
    strand_vid: np.ndarray
    closed: np.ndarray
    straight: np.ndarray
    over: np.ndarray
    under: np.ndarray
    face_ptr: np.ndarray
    face_vid: np.ndarray
    face_kind: np.ndarray
    face_parity: np.ndarray
    translations: np.ndarray
    window: tuple

    def points(self, pts: np.ndarray) -> np.ndarray:
        """The virtual point table for a design's point table, (W,) complex."""
        return 0.5 * (pts[self.a] + pts[self.b]) + self.off


def strand_straight(structure) -> np.ndarray:
    """(P,) bool: strand vertices the strands pass straight through.

    Point-table blocks (``motifs.Motifs``): star midpoints ``[0, S)``, star points ``[S, 2S)``,
    star crossings ``[2S, 3S)``, filler midpoints ``[3S, 3S+Q)``, filler apexes ``[3S+Q, ...)``.
    Strands turn at star points and apexes and run straight through midpoints and star
    crossings (except where the filler fallback moved an apex; the renderer checks for that in
    frames that report it).
    """
    mt = structure.motifs
    S, Q = mt.n_star, mt.n_fill
    ids = structure.strands.ids
    return (ids < S) | ((ids >= 2 * S) & (ids < 3 * S + Q))


def _pieces(structure, ref_pts: np.ndarray):
    """Strand pieces of one period as index triples. Returns (a, b, off, ptr, closed,
    straight, where) with where (P, 2) the [piece, k] of each strand vertex."""
    st = structure.strands
    lat = structure.packing.lattice
    w1, w2 = complex(*lat[0]), complex(*lat[1])
    ids, shift = st.ids, st.shift
    z = ref_pts[ids] + shift
    cell = cells(z, w1, w2)
    straight_v = strand_straight(structure)
    A, B, OFF, STR, plen, pclosed = [], [], [], [], [], []
    where = np.empty((len(ids), 2), np.int64)
    for s in range(st.n_strands):
        lo, hi = st.ptr[s], st.ptr[s + 1]
        n = hi - lo
        v = np.arange(lo, hi)
        if st.closed[s]:
            A.append(ids[v]), B.append(ids[v]), OFF.append(shift[v]), STR.append(straight_v[v])
            where[v, 0], where[v, 1] = len(plen), np.arange(n)
            plen.append(n), pclosed.append(True)
            continue
        c = cell[lo:hi]
        cut = np.flatnonzero((c[1:] != c[:-1]).any(axis=1)) + 1
        starts = np.concatenate([[0], cut])
        ends = np.concatenate([cut, [n - 1]])
        first = len(plen)
        period = shift[hi - 1] - shift[lo]  # the last vertex is the first one a period on
        for a0, e0 in zip(starts, ends, strict=True):
            if a0 == n - 1:
                break
            t = c[a0, 0] * w1 + c[a0, 1] * w2
            if a0 > 0:
                ha, hb, ho = (
                    ids[lo + a0 - 1],
                    ids[lo + a0],
                    (shift[lo + a0 - 1] + shift[lo + a0]) / 2,
                )
            else:  # continue from the end of the period's last piece
                ha, hb = ids[hi - 2], ids[hi - 1]
                ho = (shift[hi - 2] + shift[hi - 1]) / 2 - period
            body = v[a0:e0]
            ta, tb = ids[lo + e0 - 1], ids[lo + e0]
            to = (shift[lo + e0 - 1] + shift[lo + e0]) / 2
            A.append(np.concatenate([[ha], ids[body], [ta]]))
            B.append(np.concatenate([[hb], ids[body], [tb]]))
            OFF.append(np.concatenate([[ho], shift[body], [to]]) - t)
            STR.append(np.concatenate([[True], straight_v[body], [True]]))
            where[body, 0], where[body, 1] = len(plen), np.arange(len(body)) + 1
            plen.append(len(body) + 2), pclosed.append(False)
        where[hi - 1] = (first, 1)
    cat = lambda xs, dt: np.concatenate(xs).astype(dt) if xs else np.zeros(0, dt)  # noqa: E731
    return (
        cat(A, np.int64),
        cat(B, np.int64),
        cat(OFF, np.complex128),
        np.concatenate([[0], np.cumsum(plen)]).astype(np.int64),
        np.asarray(pclosed, bool),
        cat(STR, bool),
        where,
    )


def period_box(structure, ref_pts: np.ndarray, pieces=None) -> tuple[float, ...]:
    """Bounds (xmin, ymin, xmax, ymax) of one period's strand pieces and faces, moved into the
    base cell (``pieces``: ``_pieces``' result, computed here if not given)."""
    st = structure.strands
    a1, b1, off1 = (pieces or _pieces(structure, ref_pts))[:3]
    fz = ref_pts[st.face_ids] + st.face_shift
    pz = 0.5 * (ref_pts[a1] + ref_pts[b1]) + off1
    allz = np.concatenate([pz, fz])
    return (allz.real.min(), allz.imag.min(), allz.real.max(), allz.imag.max())


def window_translations(lattice, window, cell) -> np.ndarray:
    """(K,) complex lattice translations of the copies of a period with bounds ``cell`` that
    reach ``window``, with a margin of a quarter period (τ and θ move things a little)."""
    pad = 0.25 * max(np.hypot(*lattice[0]), np.hypot(*lattice[1]))
    grown = (window[0] - pad, window[1] - pad, window[2] + pad, window[3] + pad)
    return translations(lattice, grown, cell)


def build_wallpaper(structure, window, ref_pts: np.ndarray, copies=None) -> Wallpaper:
    """Stamped copies of a periodic structure reaching ``window`` (xmin, ymin, xmax, ymax).

    ``ref_pts`` is one evaluated point table (the structure's reference parameters): it decides
    which period cell each strand vertex is in, once; the copies are chosen with a margin of a
    period, so the motion of τ and θ never uncovers the window's edge. ``copies``: the lattice
    translations to stamp instead ((K,) complex; ``[0]`` gives one period, which
    ``render.wallpaper.stamped`` draws as GL instances).
    """
    st = structure.strands
    lat = structure.packing.lattice
    if lat is None:
        raise ValueError("build_wallpaper: the design is planar (its packing has no lattice)")
    pieces = _pieces(structure, ref_pts)
    a1, b1, off1, pptr, pclosed, straight1, where = pieces
    if copies is None:
        t = window_translations(lat, window, period_box(structure, ref_pts, pieces))
    else:
        t = np.asarray(copies, dtype=np.complex128).reshape(-1)
    k = len(t)
    npv, nfv = len(a1), len(st.face_ids)
    # virtual points: strand vertices of every copy, then face vertices of every copy
    a = np.concatenate([np.tile(a1, k), np.tile(st.face_ids, k)])
    b = np.concatenate([np.tile(b1, k), np.tile(st.face_ids, k)])
    off = np.concatenate(
        [(off1[None, :] + t[:, None]).ravel(), (st.face_shift[None, :] + t[:, None]).ravel()]
    )
    npieces = len(pclosed)
    over1 = where[st.ptr[st.over[:, 0]] + st.over[:, 1]]
    under1 = where[st.ptr[st.under[:, 0]] + st.under[:, 1]]
    copy = np.repeat(np.arange(k), len(over1)) * npieces
    over, under = np.tile(over1, (k, 1)), np.tile(under1, (k, 1))
    over[:, 0] += copy
    under[:, 0] += copy
    plen = np.diff(pptr)
    flen = np.diff(st.face_ptr)
    return Wallpaper(
        a=frozen(a),
        b=frozen(b),
        off=frozen(off),
        strand_ptr=frozen(np.concatenate([[0], np.cumsum(np.tile(plen, k))])),
        strand_vid=frozen(np.arange(npv * k)),
        closed=frozen(np.tile(pclosed, k)),
        straight=frozen(np.tile(straight1, k)),
        over=frozen(over),
        under=frozen(under),
        face_ptr=frozen(np.concatenate([[0], np.cumsum(np.tile(flen, k))])),
        face_vid=frozen(npv * k + np.arange(nfv * k)),
        face_kind=frozen(np.tile(st.face_kind, k)),
        face_parity=frozen(np.tile(st.face_parity, k)),
        translations=frozen(t),
        window=tuple(float(x) for x in window),
    )
