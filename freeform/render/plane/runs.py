"""Straight runs of strands: the instances the pattern renderer draws (pure numpy, no GL).

Strands run straight through every edge midpoint and every star crossing (docs/architecture.md);
they turn only at star points and filler apexes. Consecutive collinear strand edges are therefore
one straight *run*, drawn as one instance: about a third as many instances as strand edges, and no
joint where nothing turns. Which strand vertices are passed straight through is combinatorial (the
caller says so with ``straight``), so the runs are built once per structure and hold only
point-table ids; a frame supplies the coordinates.

Every run knows:

- its ends ``a → b`` (point ids) and the far ends of its neighbours along the strand, ``prev``
  (start of the previous run) and ``next`` (end of the next run), or −1 at an open end. The
  joint directions come from run ends only, so the two runs meeting at a joint compute the
  same mitre normal from the same numbers (``pattern.vert``);
- up to ``CLIP_SLOTS`` *cuts*: for each crossing on the run where this strand is under, the
  over strand's run through the crossing as a pair of point ids ``(o0, o1)``. The renderer
  removes from the under band everything within ``w + gap`` of the line through them, which
  cuts the under band along lines parallel to the over band's edges: the gap is measured
  perpendicular to the over band at any crossing angle. A straight run meets that line once,
  so the cut needs no other bound. A crossing at a run end (a bent vertex) cuts both runs.
  Only the run through the crossing is cut: a neighbouring run is reached only when the band is
  wider than the distance from the crossing to the turn (not with sane widths). Cutting the
  neighbours too was tried and is wrong: after a turn at a star point the next run can pass
  within ``w + gap`` of the over strand's line far from the crossing, and loses its outline.

If a vertex that should be straight is not (the engine's filler fallback bends strands at some
midpoints), ``split_bent`` makes those vertices run ends; ``bent_vertices`` finds them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from freeform.engine.compiled import kernel, warm_up

#: cuts a run instance can carry (pattern.vert's CLIP_SLOTS)
CLIP_SLOTS = 1


@dataclass(frozen=True, eq=False)
class Runs:
    """Straight runs of strands, as point-table ids (see the module docstring).

    a, b : (R,) int64 — run start and end points
    prev, next : (R,) int64 — start of the previous run / end of the next run (−1: open end)
    strand : (R,) int64 — strand of each run
    v0 : (R,) int64 — strand-vertex index (into ``ids``) of the run's start
    nseg : (R,) int64 — strand edges in the run (the run covers vertices v0 … v0 + nseg,
           wrapping around a closed strand)
    clips : (R, CLIP_SLOTS, 2) int64 — over-run point pairs of the cuts (−1: empty slot)
    clip_pos : (R, CLIP_SLOTS) int64 — where each cut's crossing lies, in strand edges from v0
    clip_cross : (R, CLIP_SLOTS) int64 — the crossing (row of ``net.over`` / ``net.under``)
    prev_run, next_run : (R,) int64 — the neighbouring runs along the strand (−1: none)
    boundary : (P,) bool — strand vertices that end runs
    interior : (I,) int64 — the other strand vertices (passed straight through) …
    interior_run : (I,) int64 — … and the run each lies in
    dropped_clips : int — cuts that found no free slot (0 for engine designs)
    seams : bool — open ends are seams (``StrandNet.seams``)
    """

    a: np.ndarray
    b: np.ndarray
    prev: np.ndarray
    next: np.ndarray
    strand: np.ndarray
    v0: np.ndarray
    nseg: np.ndarray
    clips: np.ndarray
    clip_pos: np.ndarray
    clip_cross: np.ndarray
    prev_run: np.ndarray
    next_run: np.ndarray
    boundary: np.ndarray
    interior: np.ndarray
    interior_run: np.ndarray
    dropped_clips: int
    seams: bool = False

    @property
    def count(self) -> int:
        """Number of runs R."""
        return int(len(self.a))


@dataclass(frozen=True, eq=False)
class StrandNet:
    """Strands and crossings over a point table (the engine's ``Strands`` without faces).

    ptr : (S+1,) int64 — strand s is ``ids[ptr[s]:ptr[s+1]]``
    ids : (P,) int64 — point-table ids of the strand vertices
    closed : (S,) bool — closed strands list each vertex once
    over, under : (C, 2) int64 — ``[strand, k]`` of each crossing, k the vertex index in the strand
    straight : (P,) bool — strand vertices the strand passes straight through
    seams : bool — every open end is a *seam*: the strand runs on from there, straight, in a
            piece drawn by another copy (a wallpaper's pieces, cut where they leave the period
            cell: ``engine.pattern.wallpaper``), so the end gets no outline across it
    """

    ptr: np.ndarray
    ids: np.ndarray
    closed: np.ndarray
    over: np.ndarray
    under: np.ndarray
    straight: np.ndarray
    seams: bool = False

    def __post_init__(self) -> None:
        for name, dtype in (
            ("ptr", np.int64),
            ("ids", np.int64),
            ("closed", bool),
            ("over", np.int64),
            ("under", np.int64),
            ("straight", bool),
        ):
            object.__setattr__(self, name, np.asarray(getattr(self, name), dtype=dtype))
        object.__setattr__(self, "over", self.over.reshape(-1, 2))
        object.__setattr__(self, "under", self.under.reshape(-1, 2))
        if self.ptr[0] != 0 or self.ptr[-1] != len(self.ids) or np.any(np.diff(self.ptr) < 0):
            raise ValueError("strand ptr must be non-decreasing from 0 to len(ids)")
        if len(self.closed) != len(self.ptr) - 1 or len(self.straight) != len(self.ids):
            raise ValueError("closed needs one flag per strand and straight one per vertex")
        if len(self.over) != len(self.under):
            raise ValueError("over and under need one row per crossing")

    @property
    def count(self) -> int:
        """Number of strands S."""
        return int(len(self.closed))


def _vertex_tables(net: StrandNet):
    """Per strand vertex: strand, local index k, strand length n."""
    n_per = np.diff(net.ptr)
    strand = np.repeat(np.arange(net.count), n_per)
    k = np.arange(len(net.ids)) - net.ptr[strand]
    return strand, k, n_per[strand]


def build_runs(net: StrandNet, extra_boundary: np.ndarray | None = None) -> Runs:
    """Merge collinear strand edges into runs and give each run its cuts.

    extra_boundary : optional (P,) bool — vertices to end runs at even if marked straight (bent
    vertices, see ``split_bent``). A run that would carry more cuts than ``CLIP_SLOTS`` is split
    at a vertex between its cuts (a straight joint, drawn exactly like no joint); along a strand
    under- and over-crossings alternate, so there is always one.

    >>> net = StrandNet([0, 4], [0, 1, 2, 3], [False], np.zeros((0, 2)), np.zeros((0, 2)),
    ...                 [False, True, False, False])
    >>> r = build_runs(net)
    >>> r.a.tolist(), r.b.tolist(), r.prev.tolist(), r.next.tolist()
    ([0, 2], [2, 3], [-1, 0], [3, -1])
    """
    extra = None if extra_boundary is None else np.asarray(extra_boundary, dtype=bool)
    while True:
        runs, split = _build_once(net, extra)
        if not len(split):
            return runs
        extra = runs.boundary.copy()
        if extra[split].all():  # nowhere left to split (cuts on consecutive vertices)
            return runs
        extra[split] = True


def _build_once(net: StrandNet, extra_boundary: np.ndarray | None):
    """Runs for the given extra run ends, and the vertices to split at for cuts that found no
    slot."""
    strand_of, k, n = _vertex_tables(net)
    boundary = _run_ends(net, strand_of, k, n, extra_boundary)
    v0, v1, strand = _run_spans(net, boundary, strand_of)
    ns = n[v0]
    nseg = np.where(v1 > v0, v1 - v0, v1 - v0 + ns)  # wrapping run of a closed strand
    a, b = net.ids[v0], net.ids[v1]
    R = len(v0)
    prev_run, next_run, last_run = _neighbour_runs(net, strand)
    prev = np.where(prev_run >= 0, a[np.maximum(prev_run, 0)], -1)
    nxt = np.where(next_run >= 0, b[np.maximum(next_run, 0)], -1)
    inside, ends_run = _vertex_runs(net, v0, v1, strand, strand_of, last_run)
    clips, clip_pos, clip_cross, dropped, split = _assign_clips(
        net, boundary, inside, ends_run, a, b, v0, nseg, k, n, R
    )
    interior = np.flatnonzero(~boundary)
    runs = Runs(
        a=a,
        b=b,
        prev=prev,
        next=nxt,
        strand=strand,
        v0=v0,
        nseg=nseg,
        clips=clips,
        clip_pos=clip_pos,
        clip_cross=clip_cross,
        prev_run=prev_run,
        next_run=next_run,
        boundary=boundary,
        interior=interior,
        interior_run=inside[interior],
        dropped_clips=dropped,
        seams=bool(net.seams),
    )
    return runs, split


def _run_ends(net: StrandNet, strand_of, k, n, extra_boundary) -> np.ndarray:
    """(P,) bool, read-only: the strand vertices that end runs: every vertex not passed
    straight, an open strand's ends, the ``extra_boundary``, and one vertex of a closed strand
    that has none (a straight closed loop cannot exist, but a caller may mark everything
    straight)."""
    closed_v = net.closed[strand_of]
    boundary = ~net.straight.copy()
    boundary |= ~closed_v & ((k == 0) | (k == n - 1))
    if extra_boundary is not None:
        boundary |= np.asarray(extra_boundary, dtype=bool)
    has = np.bincount(strand_of[boundary], minlength=net.count) > 0
    boundary[net.ptr[:-1][~has & (np.diff(net.ptr) > 0)]] = True
    boundary.flags.writeable = False
    return boundary


def _run_spans(net: StrandNet, boundary: np.ndarray, strand_of):
    """``(v0, v1, strand)`` (R,) of every run: its first and last strand vertex (run ends in
    strand order; a closed strand's last run wraps to its first end) and its strand."""
    B = np.flatnonzero(boundary)  # run starts, grouped by strand, in strand order
    bs = strand_of[B]
    same_next = np.zeros(len(B), dtype=bool)
    same_next[:-1] = bs[1:] == bs[:-1]
    # first boundary of each strand (for the wrapping run of a closed strand)
    first_of = np.full(net.count, -1, dtype=np.int64)
    first_pos = np.flatnonzero(np.r_[True, bs[1:] != bs[:-1]]) if len(B) else np.zeros(0, int)
    first_of[bs[first_pos]] = first_pos
    has_run = same_next | net.closed[bs]
    starts = np.flatnonzero(has_run)
    end_pos = np.where(same_next[starts], starts + 1, first_of[bs[starts]])
    return B[starts], B[end_pos], bs[starts]


def _neighbour_runs(net: StrandNet, strand: np.ndarray):
    """``(prev_run, next_run, last_run)`` (R,): the neighbouring runs along the strand (−1 at
    an open end; a closed strand's first and last runs are neighbours) and whether a run is
    its strand's last."""
    rs = strand
    R = len(rs)
    first_run = np.r_[True, rs[1:] != rs[:-1]] if R else np.zeros(0, bool)
    last_run = np.r_[rs[1:] != rs[:-1], True] if R else np.zeros(0, bool)
    idx = np.arange(R)
    grp_first = np.maximum.accumulate(np.where(first_run, idx, 0)) if R else idx
    grp_last = _last_index(last_run)
    cl = net.closed[rs]
    prev_run = np.where(first_run, np.where(cl, grp_last, -1), idx - 1)
    next_run = np.where(last_run, np.where(cl, grp_first, -1), idx + 1)
    return prev_run, next_run, last_run


def _vertex_runs(net: StrandNet, v0, v1, strand, strand_of, last_run):
    """``(inside, ends_run)`` (P,): the run each strand vertex starts or lies inside (boundary
    vertices: the run they start; an open strand's last vertex: the run it ends), and the run
    a boundary vertex ends (−1: none)."""
    idx = np.arange(len(v0))
    run_of_start = np.full(len(net.ids), -1, dtype=np.int64)
    run_of_start[v0] = idx
    cum = np.maximum.accumulate(np.where(run_of_start >= 0, np.arange(len(net.ids)), -1))
    inside = np.where(cum >= 0, run_of_start[np.maximum(cum, 0)], -1)
    # vertices before the first run start of their strand (or of another strand) belong to the
    # wrapping run of a closed strand, or, for an open strand's last vertex, to the last run
    wrong = (inside < 0) | (strand[np.maximum(inside, 0)] != strand_of)
    last_run_of = np.full(net.count, -1, dtype=np.int64)
    last_run_of[strand[last_run]] = idx[last_run]
    inside = np.where(wrong, last_run_of[strand_of], inside)
    ends_run = np.full(len(net.ids), -1, dtype=np.int64)
    ends_run[v1] = idx
    return inside, ends_run


def _last_index(flags: np.ndarray) -> np.ndarray:
    """For each position, the next position at or after it where ``flags`` is True."""
    idx = np.where(flags, np.arange(len(flags)), len(flags))
    return np.minimum.accumulate(idx[::-1])[::-1]


def _assign_clips(net, boundary, inside, ends_run, a, b, v0, nseg, k, n, R):
    """(R, CLIP_SLOTS, 2) cut lines per run, how many found no slot, and the strand vertices
    half-way between a run's last cut that fits and the next (where to split it)."""
    clips = np.full((R, CLIP_SLOTS, 2), -1, dtype=np.int64)
    clip_pos = np.full((R, CLIP_SLOTS), -1, dtype=np.int64)
    clip_cross = np.full((R, CLIP_SLOTS), -1, dtype=np.int64)
    C = len(net.under)
    none = np.zeros(0, dtype=np.int64)
    if C == 0 or R == 0:
        return clips, clip_pos, clip_cross, 0, none
    go = net.ptr[net.over[:, 0]] + net.over[:, 1]
    gu = net.ptr[net.under[:, 0]] + net.under[:, 1]
    # the over strand's straight stretch through the crossing: its run; at a run end (a bent
    # crossing) the chord between the neighbouring vertices
    ro = inside[go]
    o0, o1 = a[ro].copy(), b[ro].copy()
    bent = boundary[go]
    if np.any(bent):
        so = net.over[bent, 0]
        ko, no = net.over[bent, 1], np.diff(net.ptr)[so]
        cl = net.closed[so]
        kp = np.where(ko > 0, ko - 1, np.where(cl, no - 1, ko))
        kn = np.where(ko < no - 1, ko + 1, np.where(cl, 0, ko))
        o0[bent] = net.ids[net.ptr[so] + kp]
        o1[bent] = net.ids[net.ptr[so] + kn]
    # position of the crossing along its under run (strand edges from the run start)
    ru = inside[gu]
    pos = (k[gu] - k[v0[ru]]) % n[gu]
    run_c, pri, key, cc = [ru], [np.zeros(C, np.int64)], [pos], [np.arange(C)]
    at_end = boundary[gu] & (ends_run[gu] >= 0) & (ends_run[gu] != ru)
    run_c.append(ends_run[gu][at_end])  # a crossing at a run end cuts both runs
    pri.append(np.zeros(at_end.sum(), np.int64))
    key.append(nseg[ends_run[gu][at_end]])
    cc.append(np.flatnonzero(at_end))
    run_c, pri, key, cc = (np.concatenate(x) for x in (run_c, pri, key, cc))
    # each cut once per run, in order along it
    order = np.lexsort((key, pri, run_c))
    run_c, cc, key = run_c[order], cc[order], key[order]
    pair = np.stack([o0[cc], o1[cc]], axis=1)
    start = np.r_[True, run_c[1:] != run_c[:-1]] if len(run_c) else np.zeros(0, bool)
    group_start = np.maximum.accumulate(np.where(start, np.arange(len(run_c)), 0))
    slot = np.arange(len(run_c)) - group_start
    fits = slot < CLIP_SLOTS
    clips[run_c[fits], slot[fits]] = pair[fits]
    clip_pos[run_c[fits], slot[fits]] = key[fits]
    clip_cross[run_c[fits], slot[fits]] = cc[fits]
    # the first cut that does not fit: split half-way between it and the one before
    over = np.flatnonzero(slot == CLIP_SLOTS)
    mid = (key[over - 1] + key[over]) // 2
    ok = mid > key[over - 1]
    r = run_c[over[ok]]
    s = net.ptr[np.searchsorted(net.ptr, v0[r], side="right") - 1]  # the strand's first vertex
    split = s + (k[v0[r]] + mid[ok]) % n[v0[r]]
    return clips, clip_pos, clip_cross, int((~fits).sum()), split


def bent_vertices(runs: Runs, ids: np.ndarray, points: np.ndarray, rel_tol: float = 1e-7):
    """(P,) bool: strand vertices inside a run that lie off its chord by more than ``rel_tol``
    times the run's length, or outside it (for a frame's ``points (T,) complex``).

    Engine designs only bend where the filler fallback was used; check when it was.
    """
    out = np.zeros(len(ids), dtype=bool)
    if not len(runs.interior):
        return out
    z = np.ascontiguousarray(points, dtype=np.complex128)
    mark_bent(z, runs.a, runs.b, ids, runs.interior, runs.interior_run, float(rel_tol), out)
    return out


@kernel
def mark_bent(z, a, b, ids, interior, interior_run, rel_tol, out):  # pragma: no cover - compiled
    """Set ``out[v]`` for each interior vertex v (of run ``interior_run``) off the chord
    ``z[a[r]] → z[b[r]]`` (point ids) by more than ``rel_tol`` times its length, or beyond its
    ends: with w = (p − a)·conj(b − a), w.imag is −offset·|b − a| and w.real along·|b − a|."""
    for k in range(len(interior)):
        r = interior_run[k]
        v = interior[k]
        pa = z[a[r]]
        ab = z[b[r]] - pa
        av = z[ids[v]] - pa
        w = av * ab.conjugate()
        len2 = ab.real * ab.real + ab.imag * ab.imag
        out[v] = abs(w.imag) > rel_tol * len2 or w.real < 0 or w.real > len2


def split_bent(net: StrandNet, runs: Runs, points: np.ndarray) -> Runs:
    """The runs again with every bent vertex (``bent_vertices``) made a run end; ``runs`` itself
    when none is bent."""
    bent = bent_vertices(runs, net.ids, points)
    if not bent.any():
        return runs
    return build_runs(net, runs.boundary | bent)


@warm_up
def _warm_up() -> None:
    i = np.zeros(1, np.int64)
    mark_bent(np.zeros(2, np.complex128), i, i + 1, i, i, i, 1e-7, np.zeros(1, bool))
