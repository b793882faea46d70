"""Instance tables of the pattern layer's strokes: per straight run, the point ids whose
coordinates ``pattern.vert`` needs (``run_gather``) and its flags (``run_flags``); the same tables
with strands split where a frame bends them (``split_rows``); and the tables of a wallpaper's period
drawn once per copy (``render.wallpaper.stamped``: the copy is the GL instance, so a run's rows
become 4 vertex rows, ``per_vertex``, drawn as two indexed triangles,
``quad_indices``, each copy shifted by its offset in pixels, ``copy_offsets_px``). Pure numpy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from freeform.render.plane.runs import CLIP_SLOTS, Runs, StrandNet


def per_vertex(rows: np.ndarray) -> np.ndarray:
    """A run's instance row repeated for the 4 corners of its quad (``pattern.vert`` takes the
    corner from ``gl_VertexID & 3``)."""
    return np.repeat(rows, 4, axis=0)


def quad_indices(runs: int) -> np.ndarray:
    """``(6·runs,) uint32``: run r's quad (vertices 4r … 4r+3, a triangle strip's order) as
    the two triangles (0, 1, 2), (2, 1, 3)."""
    quad = np.array([0, 1, 2, 2, 1, 3], dtype=np.uint32)
    return (4 * np.arange(runs, dtype=np.uint32)[:, None] + quad).reshape(-1)


def copy_offsets_px(copies: np.ndarray, scale: float) -> np.ndarray:
    """``(K, 2) float32`` the copies' lattice translations ``(K,) complex`` in pixels at
    ``scale``, rounded once from float64 (``a_copy_px`` in ``view.glsl``)."""
    t = np.asarray(copies, dtype=np.complex128).reshape(-1) * scale
    return np.stack([t.real, t.imag], axis=1).astype(np.float32)


def run_gather(runs: Runs, bands: bool) -> np.ndarray:
    """``(R, 4 + 2·CLIP_SLOTS)`` (bands) or ``(R, 4)`` point ids whose coordinates each run
    instance needs: a, b, prev, next, then the cut pairs (unused ones repeat a)."""
    a = runs.a
    cols = [
        a,
        runs.b,
        np.where(runs.prev >= 0, runs.prev, a),
        np.where(runs.next >= 0, runs.next, a),
    ]
    if bands:
        for k in range(CLIP_SLOTS):
            on = runs.clips[:, k, 0] >= 0
            cols += [np.where(on, runs.clips[:, k, 0], a), np.where(on, runs.clips[:, k, 1], a)]
    return np.ascontiguousarray(np.stack(cols, axis=1), dtype=np.int64)


#: pattern.vert's a_flags: a / b is an open end; the open end at a / b is a seam
#: (``StrandNet.seams``); the cuts present are bits 2 … 2 + CLIP_SLOTS − 1, the fill index << 8
OPEN_A, OPEN_B, SEAM_A, SEAM_B = 1, 2, 16, 32


def run_flags(runs: Runs, strand_fill: np.ndarray | None, nfill: int) -> np.ndarray:
    """``(R,) int32`` pattern.vert flags: open ends (and whether they are seams), cuts
    present, fill index << 8."""
    open_a, open_b = (runs.prev < 0).astype(np.int32), (runs.next < 0).astype(np.int32)
    flags = open_a * OPEN_A | open_b * OPEN_B
    if runs.seams:
        flags |= open_a * SEAM_A | open_b * SEAM_B
    for k in range(CLIP_SLOTS):
        flags |= (runs.clips[:, k, 0] >= 0).astype(np.int32) << (2 + k)
    if strand_fill is not None:
        fill = np.asarray(strand_fill, dtype=np.int64)[runs.strand] % nfill
        flags |= (fill.astype(np.int32)) << 8
    return flags


def split_rows(
    net: StrandNet, runs: Runs, gather: np.ndarray, flags: np.ndarray, bent: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The instance tables (``run_gather``, ``run_flags``) of ``runs`` with the strands split at
    the strand vertices ``bent`` (inside runs): what ``build_runs`` would give with those
    vertices as run ends, made locally in a few array passes (a frame's fallback set changes
    often; rebuilding every run is ten times slower)."""
    bent = np.asarray(bent, dtype=np.int64)
    if not len(bent):
        return gather, flags
    bends = _bends(net, runs, bent)
    pieces = _pieces(net, runs, bends)
    rows, fl = _piece_rows(runs, gather, flags, pieces)
    out, out_fl, counts = _with_pieces(runs, gather, flags, pieces, rows, fl)
    if gather.shape[1] >= 4 + 2 * CLIP_SLOTS:  # bands: the cuts whose over strand was split
        _repoint_cuts(net, runs, bends, out, out_fl, counts)
    return np.ascontiguousarray(out), np.ascontiguousarray(out_fl)


@dataclass(frozen=True, eq=False)
class _Bends:
    """The bent vertices by the run they lie in: ``run (n,)`` and ``pos (n,)`` (strand edges
    from the run's start), sorted by run then position; the affected runs ``aff (A,)``, the
    first bend of each ``start (A,)`` and their bends ``count (A,)``."""

    run: np.ndarray
    pos: np.ndarray
    aff: np.ndarray
    start: np.ndarray
    count: np.ndarray


def _bends(net: StrandNet, runs: Runs, bent: np.ndarray) -> _Bends:
    r = runs.interior_run[np.searchsorted(runs.interior, bent)]
    n = np.diff(net.ptr)[runs.strand[r]]
    pos = (bent - runs.v0[r]) % n  # edges from the run's start
    order = np.lexsort((pos, r))
    r, pos = r[order], pos[order]
    aff, start = np.unique(r, return_index=True)
    return _Bends(r, pos, aff, start, np.diff(np.r_[start, len(r)]))


@dataclass(frozen=True, eq=False)
class _Pieces:
    """The pieces the affected runs split into, run by run in order along each: ``run (Q,)``
    the run a piece comes from, ``j (Q,)`` its place in it, ``npiece (A,)`` pieces per
    affected run, ``b0, b1 (Q,)`` its ends in strand edges from the run's start, ``a, b (Q,)``
    their point ids, ``first, last (Q,)`` whether it starts / ends its run."""

    bends: _Bends
    run: np.ndarray
    j: np.ndarray
    npiece: np.ndarray
    b0: np.ndarray
    b1: np.ndarray
    a: np.ndarray
    b: np.ndarray
    first: np.ndarray
    last: np.ndarray


def _pieces(net: StrandNet, runs: Runs, bends: _Bends) -> _Pieces:
    """Piece boundaries per affected run: 0, the bends, the run's edge count."""
    aff, count = bends.aff, bends.count
    npiece = count + 1
    piece_run = np.repeat(aff, npiece)
    j = np.arange(len(piece_run)) - np.repeat(np.cumsum(npiece) - npiece, npiece)
    bpos = np.zeros(len(piece_run) + len(aff), dtype=np.int64)  # boundaries, run by run
    bstart = np.cumsum(npiece + 1) - (npiece + 1)
    bpos[bstart + npiece] = runs.nseg[aff]
    inner = (
        np.repeat(bstart, count) + 1 + (np.arange(len(bends.run)) - np.repeat(bends.start, count))
    )
    bpos[inner] = bends.pos
    b0 = bpos[np.repeat(bstart, npiece) + j]
    b1 = bpos[np.repeat(bstart, npiece) + j + 1]
    s_first = net.ptr[runs.strand[piece_run]]
    s_n = np.diff(net.ptr)[runs.strand[piece_run]]
    vid = lambda p: net.ids[s_first + (runs.v0[piece_run] - s_first + p) % s_n]  # noqa: E731
    first, last = j == 0, j == np.repeat(npiece, npiece) - 1
    return _Pieces(bends, piece_run, j, npiece, b0, b1, vid(b0), vid(b1), first, last)


def _piece_rows(runs: Runs, gather: np.ndarray, flags: np.ndarray, pc: _Pieces):
    """``(rows, flags)`` of the pieces: their run's rows with the piece's ends, its neighbours
    inside the run as joints, and the cut only on the piece holding its crossing."""
    a, b, first, last = pc.a, pc.b, pc.first, pc.last
    rows = gather[pc.run].copy()
    fl = flags[pc.run].copy()
    rows[:, 0], rows[:, 1] = a, b
    rows[~first, 2] = np.roll(a, 1)[~first]  # the previous piece's start
    rows[~last, 3] = np.roll(b, -1)[~last]  # the next piece's end
    fl[~first] &= ~(OPEN_A | SEAM_A)
    fl[~last] &= ~(OPEN_B | SEAM_B)
    for k in range(CLIP_SLOTS):
        cp = runs.clip_pos[pc.run, k]
        keep = (cp >= 0) & (cp >= pc.b0) & (cp <= pc.b1)
        fl[~keep] &= ~(4 << k)
        rows[~keep, 4 + 2 * k : 6 + 2 * k] = a[~keep, None]
    return rows, fl


def _with_pieces(runs: Runs, gather, flags, pc: _Pieces, rows, fl):
    """``(out, out_flags, counts (R,))``: the new table, every run's pieces in its place, in
    order along the strand (the order a rebuild gives, so that instances overlap and blend in
    the same order), with the neighbours across the split runs' ends seeing the new first and
    last pieces."""
    aff = pc.bends.aff
    counts = np.ones(runs.count, dtype=np.int64)
    counts[aff] = pc.npiece
    new_first = np.cumsum(counts) - counts
    keep = np.ones(runs.count, dtype=bool)
    keep[aff] = False
    out = np.empty((int(counts.sum()), gather.shape[1]), dtype=gather.dtype)
    out_fl = np.empty(len(out), dtype=flags.dtype)
    out[new_first[keep]] = gather[keep]
    out_fl[new_first[keep]] = flags[keep]
    at = new_first[pc.run] + pc.j
    out[at] = rows
    out_fl[at] = fl
    pr, nr = runs.prev_run[aff], runs.next_run[aff]
    last_of = new_first + counts - 1
    out[last_of[pr[pr >= 0]], 3] = rows[pc.first][pr >= 0, 1]
    out[new_first[nr[nr >= 0]], 2] = rows[pc.last][nr >= 0, 0]
    return out, out_fl, counts


def _repoint_cuts(net: StrandNet, runs: Runs, bends: _Bends, out, out_fl, counts) -> None:
    """Cuts (in ``out``, in place) whose over strand was split: the line of the piece through
    the crossing, or, where the over strand bends at the crossing itself, the chord of the
    vertices either side."""
    r, pos = bends.run, bends.pos
    cross = np.repeat(runs.clip_cross, counts, axis=0)
    is_aff = np.zeros(runs.count, dtype=bool)
    is_aff[bends.aff] = True
    run_of = np.full(len(net.ids), -1, dtype=np.int64)  # the run an inner vertex lies in
    run_of[runs.interior] = runs.interior_run
    for k in range(CLIP_SLOTS):
        rows_k = np.flatnonzero((cross[:, k] >= 0) & ((out_fl & (4 << k)) != 0))
        c = cross[rows_k, k]
        so, ko = net.over[c, 0], net.over[c, 1]
        ro = run_of[net.ptr[so] + ko]
        hit = (ro >= 0) & is_aff[np.maximum(ro, 0)]
        if not hit.any():
            continue
        rows_k, so, ko, ro = rows_k[hit], so[hit], ko[hit], ro[hit]
        no = np.diff(net.ptr)[so]
        p_over = (net.ptr[so] + ko - runs.v0[ro]) % no
        # the bends of the over run, as (run, position) pairs sorted like ``r, pos``
        lo = np.searchsorted(r, ro, side="left")
        hi = np.searchsorted(r, ro, side="right")
        for t in range(len(rows_k)):
            bends_t = pos[lo[t] : hi[t]]
            s0, kk = net.ptr[so[t]], ko[t]
            if np.any(bends_t == p_over[t]):
                i0, i1 = s0 + (kk - 1) % no[t], s0 + (kk + 1) % no[t]
            else:
                e = np.r_[0, bends_t, runs.nseg[ro[t]]]
                m = np.searchsorted(e, p_over[t]) - 1
                base = runs.v0[ro[t]] - s0
                i0 = s0 + (base + e[m]) % no[t]
                i1 = s0 + (base + e[m + 1]) % no[t]
            out[rows_k[t], 4 + 2 * k] = net.ids[i0]
            out[rows_k[t], 5 + 2 * k] = net.ids[i1]
