"""Runs of whole polygons for the per-frame passes, with the indices local to each run.

The evaluation runs over chunks of about :data:`CHUNK` edges so that their temporaries stay in
cache (at 10^4 rosettes that halves the time); a chunk never splits a polygon.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from freeform.engine.records import frozen

#: Edges per evaluation chunk: small enough that a chunk's temporaries stay in L2 cache.
CHUNK = 8192


@dataclass(frozen=True, eq=False)
class StarChunk:
    """Star edges lo:hi (whole polygons); nxt: each edge's next edge, local to the chunk."""

    lo: int
    hi: int
    nxt: np.ndarray


@dataclass(frozen=True, eq=False)
class FillChunk:
    """Filler edges lo:hi (whole fillers), with local indices for the per-frame pass.

    nxt, prv (n,): next / previous edge in the filler; theta (a,): edges whose rays use θ;
    star (b,): edges across from a star, twin/twin_next/twin_prev (b,): that star edge and its
    neighbours (global star-edge indices); kernel: rows of the other edges of each apex's filler.
    """

    lo: int
    hi: int
    nxt: np.ndarray
    prv: np.ndarray
    theta: np.ndarray
    star: np.ndarray
    twin: np.ndarray
    twin_next: np.ndarray
    twin_prev: np.ndarray
    kernel: tuple
    starts: np.ndarray  # first edge of each filler in the chunk (local)
    owner: np.ndarray  # (n,) filler of each edge (local)
    inv_size: np.ndarray  # 1 / edges of each filler
    uniform: int  # the fillers' common size (all pentagons, say), or 0 for a mix
    xr_plus: np.ndarray  # (r,) local edges whose toward-end ray follows an X line
    xr_plus_h: np.ndarray  # (r,) the X (index into XCross.h) and
    xr_plus_away: np.ndarray  # (r,) bool: the ray runs away from the crossing (the pentagon)
    xr_minus: np.ndarray  # the same for toward-start rays
    xr_minus_h: np.ndarray
    xr_minus_away: np.ndarray
    xa: np.ndarray  # local edges whose apex is an X's crossing, and
    xa_h: np.ndarray  # which X
    xb_o: np.ndarray  # (b,) local edges 5 and 2 (apexes near o, o') of barrels drawn with PIC
    xb_p: np.ndarray
    #: the design has an exact symmetry (``MotifTables.symmetric``): a fallen-back corner then
    #: picks its ray by a rule a mirror keeps (motifs/evaluate.py, ``_along``)
    symmetric: bool = False


def as_given_lines(c: FillChunk) -> FillChunk:
    """The chunk with every edge's two rays given as lines, for a pass that solves each filler
    in its own chart (the sphere's gnomonic charts, the hyperbolic plane's Klein charts): no
    ray takes θ itself, and edge k of the chunk's n edges is "across a star" whose lines are
    handed to the pass, its toward-end ray through point k and its toward-start ray through
    point n + k of the star points."""
    from dataclasses import replace

    n = c.hi - c.lo
    k = frozen(np.arange(n))
    return replace(
        c,
        theta=frozen(np.zeros(0, np.int64)),
        star=k,
        twin=k,
        twin_next=k,
        twin_prev=frozen(n + np.arange(n)),
    )


def _runs(sizes: np.ndarray):
    """Split consecutive polygons of the given sizes into runs of about CHUNK edges."""
    ends = np.cumsum(sizes)
    out, lo = [], 0
    while lo < (ends[-1] if len(ends) else 0):
        k = int(np.searchsorted(ends, lo + CHUNK, side="right"))
        hi = int(ends[max(k - 1, 0)]) if k > 0 else int(ends[0])
        hi = max(hi, int(ends[np.searchsorted(ends, lo, side="right")]))
        out.append((lo, hi))
        lo = hi
    return out


def star_chunks(sizes, s_next) -> tuple:
    return tuple(StarChunk(lo, hi, frozen(s_next[lo:hi] - lo)) for lo, hi in _runs(sizes))


def fill_chunks(fsz, f_next, f_prev, twin_star, s_next, s_prev, xc) -> tuple:
    """The :class:`FillChunk` runs of the fillers (sizes ``fsz``, edges linked by ``f_next`` and
    ``f_prev``, ``twin_star`` the star edge across each, -1 for none), with the perfect X's
    edges (``xc``, :class:`XCross`) bucketed into the chunks that hold them."""
    runs = _runs(fsz)
    los = np.array([lo for lo, _ in runs], np.int64)
    plus, minus, xa, xb = _x_buckets(xc, los)
    size_all = np.repeat(fsz, fsz)
    ends = np.cumsum(fsz)
    chunks = []
    for i, (lo, hi) in enumerate(runs):
        nxt, prv = f_next[lo:hi] - lo, f_prev[lo:hi] - lo
        tw = twin_star[lo:hi]
        star = np.flatnonzero(tw >= 0)
        # the fillers ending in (lo, hi]: those of the chunk (a chunk holds whole fillers)
        sizes = fsz[np.searchsorted(ends, lo, "right") : np.searchsorted(ends, hi, "right")]
        starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
        (pe, ph, pa), (me, mh, ma) = plus[i], minus[i]
        (ae, ah), (bo, bp) = xa[i], xb[i]
        chunks.append(
            FillChunk(
                lo=lo,
                hi=hi,
                nxt=frozen(nxt),
                prv=frozen(prv),
                theta=frozen(np.flatnonzero(tw < 0)),
                star=frozen(star),
                twin=frozen(tw[star]),
                twin_next=frozen(s_next[tw[star]]),
                twin_prev=frozen(s_prev[tw[star]]),
                kernel=_kernel_rows(nxt, size_all[lo:hi]),
                starts=frozen(starts),
                owner=frozen(np.repeat(np.arange(len(sizes)), sizes)),
                inv_size=frozen(1.0 / sizes),
                uniform=int(sizes[0]) if len(sizes) and (sizes == sizes[0]).all() else 0,
                xr_plus=frozen(pe - lo),
                xr_plus_h=frozen(ph),
                xr_plus_away=frozen(pa),
                xr_minus=frozen(me - lo),
                xr_minus_h=frozen(mh),
                xr_minus_away=frozen(ma),
                xa=frozen(ae - lo),
                xa_h=frozen(ah),
                xb_o=frozen(bo - lo),
                xb_p=frozen(bp - lo),
            )
        )
    return tuple(chunks)


def _kernel_rows(nxt: np.ndarray, size: np.ndarray) -> tuple:
    """For each k ≥ 2, the edge k steps after each edge in its filler (the edge itself where
    the filler has no such edge): the edges of each apex's filler but its own two."""
    rows, cur, own = [], nxt[nxt], np.arange(len(nxt))
    for k in range(2, int(size.max())):
        rows.append(frozen(np.where(k < size, cur, own)))
        cur = nxt[cur]
    return tuple(rows)


def _x_buckets(xc, los: np.ndarray):
    """The perfect X's filler edges, per chunk (first edges ``los``): rays toward the end
    (edge, X, away), rays toward the start (the same), apexes at an X's crossing (edge, X),
    and the barrels drawn with PIC (edge 5, edge 2).

    The hexagon's rays toward o and o' point at the crossing; across those edges the
    pentagons' rays continue the X's lines away from it (mid and twin columns are edges 0, 3,
    5, 2: toward o is the end of edge 5 and the start of edge 0, toward o' the end of edge 2
    and the start of edge 3. A line straight through a midpoint that leans toward the edge's
    end on one side leans toward the other end on the other side, which is the end of the
    twin edge: plus rays continue as plus rays)."""
    plus_e = np.concatenate([xc.own[:, 2], xc.own[:, 3], xc.twin[:, 2], xc.twin[:, 3]])
    minus_e = np.concatenate([xc.own[:, 0], xc.own[:, 1], xc.twin[:, 0], xc.twin[:, 1]])
    hh = np.arange(len(xc.poly))
    plus_h, minus_h = np.tile(hh, 4), np.tile(hh, 4)
    away = np.repeat([False, False, True, True], len(hh))
    keep_p, keep_m = plus_e >= 0, minus_e >= 0
    plus_e, plus_h, plus_away = plus_e[keep_p], plus_h[keep_p], away[keep_p]
    minus_e, minus_h, minus_away = minus_e[keep_m], minus_h[keep_m], away[keep_m]
    xa_e = np.concatenate([xc.own[:, 2], xc.own[:, 3]])  # apexes at o (edge 5), o' (edge 2)
    xa_h = np.tile(hh, 2)
    xa_h, xa_e = xa_h[xa_e >= 0], xa_e[xa_e >= 0]
    pic = xc.drawn_edges[~xc.drawn_x]
    pic_o, pic_p = pic[:, 5], pic[:, 2]  # a barrel's edges lie in one chunk (whole fillers)
    # every per-chunk selection is one bucketing of the whole array (stable: each chunk keeps
    # the elements in their order), not a mask over it per chunk (quadratic)
    return (
        _buckets(plus_e, los, plus_e, plus_h, plus_away),
        _buckets(minus_e, los, minus_e, minus_h, minus_away),
        _buckets(xa_e, los, xa_e, xa_h),
        _buckets(pic_o, los, pic_o, pic_p),
    )


def _buckets(edge: np.ndarray, los: np.ndarray, *arrays) -> list[tuple]:
    """Per chunk (first edges ``los``), the entries of ``arrays`` whose ``edge`` lies in it,
    in their original order: one stable argsort by chunk instead of a mask per chunk."""
    which = np.searchsorted(los, edge, "right") - 1
    order = np.argsort(which, kind="stable")
    cuts = np.searchsorted(which[order], np.arange(len(los) + 1))
    sorted_ = [np.asarray(a)[order] for a in arrays]
    return [tuple(a[cuts[i] : cuts[i + 1]] for a in sorted_) for i in range(len(los))]
