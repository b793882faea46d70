"""The pattern layer as vector geometry (float64, for SVG): the same shapes the shaders draw.

Everything follows ``pattern.vert`` / ``pattern.frag`` (see those headers):

- joints: mitred while ``1 / cos(φ/2) <= miter_limit`` and ``w · tan(φ/2) <= min(len_in, len_out)
  / 2``, round otherwise (``joint_modes``);
- a band of half-width w is cut back at every crossing where it is under, along the lines at
  distance ``w + gap · sin β`` from the over strand's centre line (β the crossing angle), and
  only on the run through the crossing;
- its outline (width o) lies inside both long sides and across open ends; cuts carry none.

A strand is split at its cuts into *pieces*. Each piece is described by its side polylines at a
signed offset δ from the centre line (left positive), trimmed where they meet the cut lines; a
band region between two offsets is the polygon "one side forward, the other side back". Round
joints put a circular arc on the outer side. Paths are lists of ops: ``("M", p)``, ``("L", p)``,
``("A", r, sweep, p)`` (a circular arc of radius r to p, ``sweep`` 1 counter-clockwise in world
coordinates) and ``("Z",)``; points are complex numbers (world units, y up).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from freeform.engine.geometry import cross, direction, dot, unit_and_length
from freeform.render.plane.runs import CLIP_SLOTS, Runs, StrandNet

CAP, ROUND, MITRE = 0, 1, 2


def joint_modes(
    runs: Runs, z: np.ndarray, half_width: float, miter_limit: float, k: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """(R, 2) mode (CAP, ROUND, MITRE) at each run's start and end, and (R, 2) complex forward
    joint normals ``unit(d_in + d_out)``; the rule of ``pattern.vert`` (``k (T,)``: the local
    width factor per point, the half-width at a joint is ``half_width · k[joint]``)."""
    a, b = z[runs.a], z[runs.b]
    d, length = unit_and_length(b - a)
    modes = np.full((runs.count, 2), CAP, dtype=np.int64)
    normals = np.stack([d, d], axis=1)
    for end, nbr in ((0, runs.prev), (1, runs.next)):
        has = nbr >= 0
        if end == 0:
            u, lu = unit_and_length(a - z[np.maximum(nbr, 0)])
            v, lv = d, length
        else:
            u, lu = d, length
            v, lv = unit_and_length(z[np.maximum(nbr, 0)] - b)
        s, sl = unit_and_length(u + v)
        c = np.clip(dot(u, v), -1.0, 1.0)
        ratio_ok = (1.0 + c) * miter_limit**2 >= 2.0
        tan_half = np.sqrt(np.maximum(1.0 - c, 0.0) / np.maximum(1.0 + c, 1e-12))
        hw = half_width if k is None else half_width * k[runs.a if end == 0 else runs.b]
        reach_ok = hw * tan_half <= 0.5 * np.minimum(lu, lv)
        mitre = (sl > 1e-12) & ratio_ok & reach_ok
        modes[has, end] = np.where(mitre[has], MITRE, ROUND)
        normals[has, end] = np.where(sl[has] > 1e-12, s[has], 1j * u[has])
    return modes, normals


@dataclass(frozen=True)
class Cut:
    """Where a piece ends at an under-crossing: the crossing ``c`` on the centre line and the
    unit normal ``nu`` of the over strand's centre line there (both complex)."""

    c: complex
    nu: complex


@dataclass
class Piece:
    """A stretch of a strand between cuts (or open ends), as its centre polyline.

    points : centre points, from the start (a crossing or an open end) through every joint to
             the end; joints : the mode and the two run directions at each interior point;
    start, end : the Cut at each end (None: an open end, or a closed ring when ``ring``).
    """

    points: list
    joints: list  # (mode, d_in, d_out) per interior point
    start: Cut | None
    end: Cut | None
    ring: bool = False
    strand: int = -1  # the strand (of the layer's net) the piece belongs to
    k: list | None = None  # local width factor at each point (None: 1)


def strand_pieces(
    net: StrandNet,
    runs: Runs,
    z: np.ndarray,
    half_width: float,
    miter_limit: float,
    k: np.ndarray | None = None,
):
    """Every strand split at the crossings where it is under: a list of ``Piece``. ``k (T,)``:
    the local width factor per point (``--band-width local``), interpolated along each run as
    ``pattern.frag`` does and kept per piece point (``Piece.k``)."""
    modes, _ = joint_modes(runs, z, half_width, miter_limit, k)
    a, b = z[runs.a], z[runs.b]
    d, run_len = unit_and_length(b - a)
    ka = kb = None
    if k is not None:
        ka, kb = np.asarray(k)[runs.a], np.asarray(k)[runs.b]
    # the crossing position along each cut run, and the over line's normal
    cuts: list[list[tuple[float, Cut]]] = [[] for _ in range(runs.count)]
    for k in range(CLIP_SLOTS):
        rows = np.flatnonzero(runs.clips[:, k, 0] >= 0)
        o0, o1 = z[runs.clips[rows, k, 0]], z[runs.clips[rows, k, 1]]
        e, _ = unit_and_length(o1 - o0)
        nu = 1j * e
        # centre line a + d t meets the over line where ((a − o0) + d t)·nu = 0
        den = (d[rows] * nu.conjugate()).real
        t = -((a[rows] - o0) * nu.conjugate()).real / np.where(np.abs(den) > 1e-15, den, 1e-15)
        for r, tt, n_, c in zip(rows, t, nu, a[rows] + d[rows] * t, strict=True):
            cuts[r].append((float(tt), Cut(complex(c), complex(n_))))
    pieces: list[Piece] = []
    starts = np.flatnonzero(np.r_[True, runs.strand[1:] != runs.strand[:-1]])
    ends = np.r_[starts[1:], runs.count]
    for s0, s1 in zip(starts, ends, strict=True):
        closed = bool(net.closed[runs.strand[s0]])
        rr = list(range(s0, s1))
        events = [(i, t, cut) for i, r in enumerate(rr) for t, cut in sorted(cuts[r], key=_first)]
        for pc in _pieces_of_strand(rr, events, closed, a, b, d, modes):
            pc.strand = int(runs.strand[s0])
            if ka is not None:
                pc.k = [_k_at(p, rr, a, d, run_len, ka, kb) for p in pc.points]
            pieces.append(pc)
    return pieces


def _k_at(p: complex, rr, a, d, run_len, ka, kb) -> float:
    """The local width factor at a piece point p: interpolated along the run of the strand
    (runs ``rr``) it lies on (the nearest run's centre line)."""
    r = np.asarray(rr)
    t = ((p - a[r]) * d[r].conjugate()).real
    off = np.abs(((p - a[r]) * d[r].conjugate()).imag)
    tt = np.clip(t, 0.0, run_len[r])
    i = int(np.argmin(off + np.abs(t - tt)))
    f = tt[i] / run_len[r[i]] if run_len[r[i]] > 0 else 0.0
    return float(ka[r[i]] + (kb[r[i]] - ka[r[i]]) * f)


def _first(item):
    return item[0]


def _pieces_of_strand(rr, events, closed, a, b, d, modes) -> list[Piece]:
    m = len(rr)

    def joint(i):  # the joint at the start of run index i (between i − 1 and i)
        r = rr[i]
        return (int(modes[r, 0]), complex(d[rr[i - 1]]), complex(d[r]))

    out = []
    if not events:
        if closed:
            pts = [complex(a[r]) for r in rr]
            return [Piece(pts, [joint(i) for i in range(m)], None, None, ring=True)]
        pts = [complex(a[r]) for r in rr] + [complex(b[rr[-1]])]
        return [Piece(pts, [joint(i) for i in range(1, m)], None, None)]
    if not closed:
        # from the open start to the first cut, between cuts, from the last cut to the end
        bounds = [None, *events, None]
    else:
        bounds = [*events, events[0]]
    for e0, e1 in zip(bounds[:-1], bounds[1:], strict=True):
        pts, jts = [], []
        i0 = 0 if e0 is None else e0[0]
        if e0 is None:
            pts.append(complex(a[rr[0]]))
        else:
            pts.append(e0[2].c)
        if e1 is None:
            i1 = m - 1
        else:
            i1 = e1[0]
        # runs i0 .. i1 (cyclic for closed strands; a piece may go once around)
        span = (i1 - i0) % m if closed else i1 - i0
        if closed and span == 0 and e1[1] <= e0[1]:  # once around (a single cut, or back to
            span = m  # an earlier cut on the same run)
        i = i0
        for _ in range(span):
            i = (i + 1) % m if closed else i + 1
            pts.append(complex(a[rr[i]]))
            jts.append(joint(i))
        pts.append(complex(b[rr[-1]]) if e1 is None else e1[2].c)
        out.append(Piece(pts, jts, None if e0 is None else e0[2], None if e1 is None else e1[2]))
    return out


# ------------------------------------------------------------------------- side polylines ---


def _left(u: complex) -> complex:
    return 1j * u


def side_path(
    piece: Piece, delta: float, trim: float, inset: float = 0.0, half_width: float | None = None
) -> list:
    """The piece's side at signed offset ``delta`` (left positive) as path ops without the
    initial move: a list of ``("L", p)`` / ``("A", r, sweep, p)``, starting at the first point.

    trim : at a cut, the side starts and ends on the line at this distance from the over
    strand's centre line (on the piece's side).
    inset : at an open end, the side stops this far short of the end (a band's core, which
    leaves the outline across the end).
    """
    pts = piece.points
    k = piece.k or [1.0] * len(pts)  # every width scales by the local factor at its point
    dirs = [direction(pts[i + 1] - pts[i]) for i in range(len(pts) - 1)]
    ops: list = []
    d0, d1 = delta * k[0], delta * k[-1]
    first = pts[0] + d0 * _left(dirs[0]) + inset * k[0] * dirs[0]
    if piece.start is not None:
        t0 = _shallow(trim, half_width, dirs[0], piece.start) * k[0]
        first = _trim_point(pts[0], dirs[0], d0, piece.start, t0, forward=True)
    ops.append(("L", first))
    for (mode, u, v), j, kj in zip(piece.joints, pts[1:-1], k[1:-1], strict=True):
        ops += _joint_ops(j, u, v, delta * kj, mode)
    last = pts[-1] + d1 * _left(dirs[-1]) - inset * k[-1] * dirs[-1]
    if piece.end is not None:
        t1 = _shallow(trim, half_width, dirs[-1], piece.end) * k[-1]
        last = _trim_point(pts[-1], dirs[-1], d1, piece.end, t1, forward=False)
    ops.append(("L", last))
    return ops


def _shallow(trim: float, half_width: float | None, u: complex, cut: Cut) -> float:
    """A trim w + gap with the gap narrowed by sin β (u: the piece's direction at the cut)."""
    if half_width is None or trim <= half_width:
        return trim
    sin_b = abs((u * cut.nu.conjugate()).real)
    return half_width + (trim - half_width) * sin_b


def ring_path(piece: Piece, delta: float) -> list:
    """A closed strand without cuts: its side at offset ``delta`` as one closed loop of ops."""
    pts = piece.points
    ks = piece.k or [1.0] * len(pts)
    ops: list = []
    n = len(pts)
    for k in range(n):
        mode, u, v = piece.joints[k]
        ops += _joint_ops(pts[k], u, v, delta * ks[k], mode)
    return ops


def _trim_point(c: complex, u: complex, delta: float, cut: Cut, dist: float, forward: bool):
    """Where the side line c + δ·left(u) + u·t meets the line at ``dist`` from the over line,
    on the side the piece runs to (``forward``: the piece leaves the crossing along +u)."""
    du = (u * cut.nu.conjugate()).real
    if abs(du) < 1e-12:
        return c + delta * _left(u)
    sigma = np.sign(du) if forward else -np.sign(du)
    p0 = c + delta * _left(u)
    # (p0 − c + u t)·nu = sigma · dist
    t = (sigma * dist - ((p0 - c) * cut.nu.conjugate()).real) / du
    return p0 + u * t


def _joint_ops(j: complex, u: complex, v: complex, delta: float, mode: int) -> list:
    """Side ops at a joint J between run directions u (in) and v (out)."""
    nu_, nv = _left(u), _left(v)
    turn = cross(u, v)  # > 0: a left turn (the left side is inside)
    outer = (delta < 0) if turn > 0 else (delta > 0)
    if mode == MITRE or not outer or abs(turn) < 1e-15:
        m = direction(nu_ + nv)
        cos_half = (m * nu_.conjugate()).real
        if abs(cos_half) < 1e-9:
            return [("L", j + delta * nu_)]
        return [("L", j + delta * m / cos_half)]
    # round, outer side: along the arc about J from J + δ n_u to J + δ n_v
    sweep = 1 if turn > 0 else 0
    return [("L", j + delta * nu_), ("A", abs(delta), sweep, j + delta * nv)]


def region_path(
    piece: Piece,
    inner: float,
    outer: float,
    trim: float,
    inset: float = 0.0,
    half_width: float | None = None,
) -> list:
    """The band region of a piece between offsets ``inner`` < ``outer`` (e.g. −w … w), its ends
    on the cut lines at ``trim`` (cuts) or square (open ends, ``inset`` short of them): a closed
    path of ops. With ``half_width`` w, a trim beyond w (w + gap) keeps ``gap · sin β`` at a
    crossing at angle β, as ``pattern.frag`` does (a shallow crossing's gap stays thin)."""
    if piece.ring:
        return _ring_region(piece, inner, outer)
    left = side_path(piece, outer, trim, inset, half_width)
    right = side_path(piece, inner, trim, inset, half_width)
    ops = [("M", left[0][1]), *left[1:]]
    ops.append(("L", right[-1][1]))
    ops += _reverse(right)
    ops.append(("Z",))
    return ops


def _ring_region(piece: Piece, inner: float, outer: float) -> list:
    out = ring_path(piece, outer)
    inn = ring_path(piece, inner)
    ops = [("M", out[0][-1]), *out[1:], ("Z",)]
    ops += [("M", inn[-1][-1]), *_reverse(inn), ("Z",)]  # the other way round: a hole
    return ops


def _reverse(ops: list) -> list:
    """The same path backwards (ops after a start point; arcs flip their sweep)."""
    pts = [op[-1] for op in ops]
    out = []
    for k in range(len(ops) - 1, 0, -1):
        op = ops[k]
        prev = pts[k - 1]
        if op[0] == "A":
            out.append(("A", op[1], 1 - op[2], prev))
        else:
            out.append(("L", prev))
    return out
