"""Compiled passes of the motif tables (numba): the linear rows written straight into CSR
arrays, and the products of those real rows with complex columns.

Why compiled: both are one pass over ~3·10⁷ entries at 10⁵ rosettes. In numpy the rows need a
(rows, terms) table of columns, its argsort, the values permuted alike and the concatenations
(some 2 GB of fresh memory, and on these machines fresh memory costs more than the arithmetic);
scipy's product of a real matrix with a complex vector first copies the matrix's values into a
complex array. Here each row's few columns are sorted in registers and written once, and the
product sums the real and imaginary parts in the order scipy does (row by row, term by term,
from 0), so the numbers are the same.

``cache=True`` and a warm-up at import, as in :mod:`freeform.engine.pattern.walks`.
"""

from __future__ import annotations

import numpy as np

from freeform.engine.compiled import kernel, warm_up


@kernel
def write_rows(rank, inst, weights, row0, pos, indptr, indices, data):  # pragma: no cover
    """Rows row0 .. row0 + n - 1: row i is sum_j weights[j] · column rank[inst[j, i]], its
    columns ascending, a column that comes twice one summed term (a tiny polygon). Writes
    indptr[row0 + 1 + i] and the terms from ``pos``; returns the position after them."""
    k, n = inst.shape
    cols = np.empty(k, np.int64)
    vals = np.empty(k, np.float64)
    for i in range(n):
        for j in range(k):  # insertion sort of the row's k terms by column (stable)
            c, v = rank[inst[j, i]], weights[j]
            q = j - 1
            while q >= 0 and cols[q] > c:
                cols[q + 1], vals[q + 1] = cols[q], vals[q]
                q -= 1
            cols[q + 1], vals[q + 1] = c, v
        for j in range(k):
            if j > 0 and cols[j] == cols[j - 1]:
                data[pos - 1] += vals[j]
            else:
                indices[pos] = cols[j]
                data[pos] = vals[j]
                pos += 1
        indptr[row0 + 1 + i] = pos
    return pos


@kernel
def real_times_complex(indptr, indices, data, z):  # pragma: no cover - compiled
    """(rows,) complex: the CSR matrix (real values) times the complex vector z."""
    n = len(indptr) - 1
    out = np.empty(n, np.complex128)
    for i in range(n):
        re, im = 0.0, 0.0
        for p in range(indptr[i], indptr[i + 1]):
            d = data[p]
            x = z[indices[p]]
            re += d * x.real
            im += d * x.imag
        out[i] = complex(re, im)
    return out


# -- the fillers' per-frame checks: compiled, with the numpy passes they replace as fallbacks ----


def _cross(a, b):
    return (np.conj(a) * b).imag


def _meet_numpy(fm, m2, dplus, d2):
    den = _cross(dplus, d2)
    rel = m2 - fm
    with np.errstate(divide="ignore", invalid="ignore"):
        s = _cross(rel, d2) / den
        u = _cross(rel, dplus) / den
    return fm + s * dplus, s, u, (s > 0) & (u > 0)


@kernel(error_model="numpy", fallback=_meet_numpy)
def meet(fm, m2, dplus, d2):  # pragma: no cover - compiled
    """Where each ray from ``fm`` along ``dplus`` meets the ray from ``m2`` along ``d2``
    ((E,) complex each): (apex, s, u, ok), apex = fm + s·dplus = m2 + u·d2, ok where both run
    forward to it (false for parallel rays: s and u are then ±inf or nan), in one pass."""
    n = len(fm)
    apex = np.empty(n, np.complex128)
    s_out = np.empty(n, np.float64)
    u_out = np.empty(n, np.float64)
    ok = np.empty(n, np.bool_)
    for i in range(n):
        p, q = dplus[i], d2[i]
        rel = m2[i] - fm[i]
        den = p.real * q.imag - p.imag * q.real
        s = (rel.real * q.imag - rel.imag * q.real) / den
        u = (rel.real * p.imag - rel.imag * p.real) / den
        apex[i] = fm[i] + s * p
        s_out[i], u_out[i] = s, u
        ok[i] = s > 0 and u > 0
    return apex, s_out, u_out, ok


def _star_shaped_numpy(apex, fm, m2, starts, inv_size, uniform):
    if uniform:
        centre = np.repeat(apex.reshape(-1, uniform).mean(axis=1), uniform)
    else:
        owner = np.repeat(np.arange(len(starts)), np.diff(np.append(starts, len(apex))))
        centre = (np.add.reduceat(apex, starts) * inv_size)[owner]
    pa, pm, pn = apex - centre, fm - centre, m2 - centre
    bad = _cross(pm, pn) <= 0
    if uniform:
        outside = np.repeat(bad.reshape(-1, uniform).any(axis=1), uniform)
    else:
        outside = (np.add.reduceat(bad.astype(np.int8), starts) > 0)[owner]
    return (_cross(pm, pa) > 0) & (_cross(pa, pn) > 0) & ~outside


@kernel(fallback=_star_shaped_numpy)
def star_shaped(apex, fm, m2, starts, inv_size, uniform):  # pragma: no cover - compiled
    """(E,) bool: each apex inside the angular sector of its edge's two midpoints ``fm``,
    ``m2``, seen from the mean of its filler's apexes, and that mean inside the filler's
    midpoints (fillers: edges ``starts[f]`` … the next start, ``inv_size`` one over their
    sizes; ``uniform``: their common size or 0). One pass per filler."""
    n, nf = len(apex), len(starts)
    ok = np.empty(n, np.bool_)
    for f in range(nf):
        lo = starts[f]
        hi = starts[f + 1] if f + 1 < nf else n
        c = 0j
        for e in range(lo, hi):
            c += apex[e]
        c = c * inv_size[f]
        inside = True
        for e in range(lo, hi):
            pm, pn = fm[e] - c, m2[e] - c
            if pm.real * pn.imag - pm.imag * pn.real <= 0:
                inside = False
        for e in range(lo, hi):
            pa, pm, pn = apex[e] - c, fm[e] - c, m2[e] - c
            left = pm.real * pa.imag - pm.imag * pa.real > 0
            right = pa.real * pn.imag - pa.imag * pn.real > 0
            ok[e] = inside and left and right
    return ok


def _concave_numpy(ft, nxt, starts, uniform):
    turn = _cross(ft, ft[nxt]) <= 0
    if uniform:
        return turn.reshape(-1, uniform).any(axis=1)
    return np.add.reduceat(turn.astype(np.int8), starts) > 0


@kernel(fallback=_concave_numpy)
def concave(ft, nxt, starts, uniform):  # pragma: no cover - compiled
    """(F,) bool: the fillers (edges ``starts[f]`` … the next start, directions ``ft``, next
    edge ``nxt``) with a corner that does not turn left."""
    n, nf = len(ft), len(starts)
    out = np.zeros(nf, np.bool_)
    for f in range(nf):
        hi = starts[f + 1] if f + 1 < nf else n
        for e in range(starts[f], hi):
            a, b = ft[e], ft[nxt[e]]
            if a.real * b.imag - a.imag * b.real <= 0:
                out[f] = True
    return out


def _rays_numpy(ft, sm, x, rot, rot_back, theta, star, twin, twin_next, twin_prev, dplus, dminus):
    t = ft[theta]
    dplus[theta] = t * rot
    dminus[theta] = t * rot_back
    m = sm[twin]
    dplus[star] = m - x[twin_next]
    dminus[star] = m - x[twin_prev]


@kernel(fallback=_rays_numpy)
def rays(
    ft, sm, x, rot, rot_back, theta, star, twin, twin_next, twin_prev, dplus, dminus
):  # pragma: no cover
    """Write the filler edges' ray directions (``dplus``: toward the edge's end, ``dminus``:
    toward its start; (E,) complex): for ``theta`` edges their direction ``ft`` turned by
    ``rot`` = exp(iθ) and by ``rot_back`` = −conj(rot); for ``star`` edges the star lines
    continued through the shared midpoint, sm[twin] − x[twin_next] and sm[twin] − x[twin_prev]
    (global star-edge indices)."""
    for k in range(len(theta)):
        e = theta[k]
        dplus[e] = ft[e] * rot
        dminus[e] = ft[e] * rot_back
    for k in range(len(star)):
        e = star[k]
        m = sm[twin[k]]
        dplus[e] = m - x[twin_next[k]]
        dminus[e] = m - x[twin_prev[k]]


def _star_points_numpy(sm, sq, sd, centre, rho, nxt):
    w = sd * (-1j / np.abs(sd))  # outward normal of the chord (polygon counter-clockwise)
    qc = sq - centre
    b = (np.conj(qc) * w).real
    disc = b * b - (qc.real**2 + qc.imag**2) + rho * rho
    ok = disc >= 0
    x = sq + (np.sqrt(np.maximum(disc, 0.0)) - b) * w
    # crossing of x_e → m_next(e) with x_next(e) → m_e
    xn = x[nxt]
    d1 = sm[nxt] - x
    d2 = sm - xn
    with np.errstate(divide="ignore", invalid="ignore"):
        y = x + (_cross(xn - x, d2) / _cross(d1, d2)) * d1
    return x, y, ok


@kernel(error_model="numpy", fallback=_star_points_numpy)
def star_points(sm, sq, sd, centre, rho, nxt):  # pragma: no cover - compiled
    """(x, y, ok): each star edge's star point x on its inner circle (radius ``rho``, about
    ``centre``) over the perpendicular bisector of its chord (midpoint ``sq``, direction
    ``sd``), ok where the two meet, and the crossing y of x → sm[nxt] with x[nxt] → sm; (S,)
    each, in the operations' order of the numpy pass it replaced."""
    n = len(sm)
    x = np.empty(n, np.complex128)
    y = np.empty(n, np.complex128)
    ok = np.empty(n, np.bool_)
    for i in range(n):
        d = sd[i]
        scl = 1.0 / abs(d)
        w = complex(d.imag * scl, -(d.real * scl))  # −i·d/|d|: the chord's outward normal
        qc = sq[i] - centre[i]
        b = qc.real * w.real + qc.imag * w.imag
        disc = b * b - (qc.real * qc.real + qc.imag * qc.imag) + rho[i] * rho[i]
        ok[i] = disc >= 0
        x[i] = sq[i] + (np.sqrt(max(disc, 0.0)) - b) * w
    for i in range(n):
        j = nxt[i]
        d1 = sm[j] - x[i]
        d2 = sm[i] - x[j]
        e = x[j] - x[i]
        t = (e.real * d2.imag - e.imag * d2.real) / (d1.real * d2.imag - d1.imag * d2.real)
        y[i] = x[i] + t * d1
    return x, y, ok


@warm_up
def _warm_up() -> None:
    """Load (or compile, the first time on a machine) the kernels for the types passed."""
    rank = np.arange(3, dtype=np.int64)
    inst = np.array([[0, 1], [1, 1]], np.int64)
    w = np.array([0.5, 0.5])
    for t in (np.int32, np.int64):
        indptr = np.zeros(3, t)
        indices = np.zeros(4, t)
        data = np.zeros(4)
        write_rows(rank, inst, w, 0, 0, indptr, indices, data)
        z = np.zeros(3, np.complex128)
        real_times_complex(indptr, indices, data, z)
        ro = z.copy()
        ro.flags.writeable = False
        real_times_complex(indptr, indices, data, ro)
    z = np.array([0, 1, 1j, 1 + 1j, 0.5j], np.complex128)
    starts = np.array([0, 3], np.int64)
    inv = np.array([1 / 3, 1 / 2])
    nxt = np.array([1, 2, 0, 4, 3], np.int64)
    for uniform in (0, 5):
        st = starts[:1] if uniform else starts
        star_shaped(z, z, z, st, inv[: len(st)], uniform)
        concave(z, nxt, st, uniform)
    meet(z, z, z, z)
    i = np.array([0, 1], np.int64)
    rays(z, z, z, 1j, 1j, i, i, i, i, i, z.copy(), z.copy())
    r = np.ones(5)
    star_points(z, z, z + 1, z, r, nxt)
