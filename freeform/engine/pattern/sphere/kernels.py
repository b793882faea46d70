"""Compiled passes of the sphere's per-frame motif evaluation (numba): the fillers' rays, from
unit vectors on the sphere into each filler's gnomonic chart, and the apexes back.

Why compiled: :func:`~.sphere_motifs._fillers` is a few dozen small vector operations per
filler edge (midpoint, tangent, the two rays turned by θ or continued from a star, three
projections into the chart), each a numpy pass with its temporaries over ~10⁴ rows: at
``sphere --points 300`` about 5 of the 10 ms of a τ/θ frame. Here each edge is one loop
iteration in registers. The tests compare the apexes with the same geometry worked out on the
sphere itself, without a chart (tests/engine/sphere_motifs_reference.py).

``cache=True`` and a warm-up at import, as in :mod:`freeform.engine.pattern.walks`;
``error_model="numpy"``: a division by zero gives inf or nan as numpy does (numba would raise), for
the apex pass to refuse.
"""

from __future__ import annotations

import numpy as np

from freeform.engine.compiled import kernel, warm_up


@kernel(error_model="numpy")
def _unit3(x, y, z):  # pragma: no cover - compiled
    s = np.sqrt(x * x + y * y + z * z)
    return x / s, y / s, z / s


@kernel(error_model="numpy")
def filler_rays(pb, prv, ts, sm, x, s_next, s_prev, chart, ct, st):  # pragma: no cover
    """For the n filler edges of a chunk (``pb (n, 3)`` their end corners, ``prv`` the edge
    before each in its filler, ``ts`` the star edge across each (−1: none), ``sm``, ``x`` the
    star midpoints and points, ``chart (n, 3, 3)`` rows e1, e2, n of the filler's chart,
    ``ct, st`` cos θ, sin θ): the midpoints ``fm (n, 3)``, their chart images ``z_m``, the
    corners' ``z_b`` and the rays as lines through z_m ``(2n,)`` (``_fillers``)."""
    n = len(pb)
    fm = np.empty((n, 3))
    z_m = np.empty(n, np.complex128)
    z_b = np.empty(n, np.complex128)
    lines = np.empty(2 * n, np.complex128)
    d = np.empty((2, 3))
    for i in range(n):
        b0, b1, b2 = pb[i, 0], pb[i, 1], pb[i, 2]
        j = prv[i]
        a0, a1, a2 = pb[j, 0], pb[j, 1], pb[j, 2]
        m0, m1, m2 = _unit3(a0 + b0, a1 + b1, a2 + b2)
        t0, t1, t2 = _unit3(b0 - a0, b1 - a1, b2 - a2)
        u0, u1, u2 = m1 * t2 - m2 * t1, m2 * t0 - m0 * t2, m0 * t1 - m1 * t0  # fm × t
        tw = ts[i]
        if tw >= 0:  # continue the star's great circles through the shared midpoint
            q0, q1, q2 = sm[tw, 0], sm[tw, 1], sm[tw, 2]
            for k in range(2):
                e = s_next[tw] if k == 0 else s_prev[tw]
                p0, p1, p2 = x[e, 0], x[e, 1], x[e, 2]
                c0, c1, c2 = p1 * q2 - p2 * q1, p2 * q0 - p0 * q2, p0 * q1 - p1 * q0
                d[k, 0] = c1 * q2 - c2 * q1
                d[k, 1] = c2 * q0 - c0 * q2
                d[k, 2] = c0 * q1 - c1 * q0
        else:
            d[0, 0], d[0, 1], d[0, 2] = ct * t0 + st * u0, ct * t1 + st * u1, ct * t2 + st * u2
            d[1, 0], d[1, 1], d[1, 2] = -ct * t0 + st * u0, -ct * t1 + st * u1, -ct * t2 + st * u2
        fm[i, 0], fm[i, 1], fm[i, 2] = m0, m1, m2
        c = chart[i]
        mx = c[0, 0] * m0 + c[0, 1] * m1 + c[0, 2] * m2
        my = c[1, 0] * m0 + c[1, 1] * m1 + c[1, 2] * m2
        mz = c[2, 0] * m0 + c[2, 1] * m1 + c[2, 2] * m2
        bx = c[0, 0] * b0 + c[0, 1] * b1 + c[0, 2] * b2
        by = c[1, 0] * b0 + c[1, 1] * b1 + c[1, 2] * b2
        bz = c[2, 0] * b0 + c[2, 1] * b1 + c[2, 2] * b2
        mc = complex(mx, my)
        zm = complex(mx / mz, my / mz)  # numpy's complex / real: the parts divided
        z_m[i] = zm
        z_b[i] = complex(bx / bz, by / bz)
        for k in range(2):
            dx = c[0, 0] * d[k, 0] + c[0, 1] * d[k, 1] + c[0, 2] * d[k, 2]
            dy = c[1, 0] * d[k, 0] + c[1, 1] * d[k, 1] + c[1, 2] * d[k, 2]
            dz = c[2, 0] * d[k, 0] + c[2, 1] * d[k, 1] + c[2, 2] * d[k, 2]
            lines[k * n + i] = zm - (complex(dx, dy) * mz - mc * dz)
    return fm, z_m, z_b, lines


@kernel(error_model="numpy")
def from_chart(chart, z):  # pragma: no cover - compiled
    """``(n, 3)`` unit vectors of the chart points ``z (n,)``: normalize(n + x e1 + y e2)."""
    out = np.empty((len(z), 3))
    for i in range(len(z)):
        c = chart[i]
        x, y = z[i].real, z[i].imag
        v0 = c[2, 0] + x * c[0, 0] + y * c[1, 0]
        v1 = c[2, 1] + x * c[0, 1] + y * c[1, 1]
        v2 = c[2, 2] + x * c[0, 2] + y * c[1, 2]
        out[i, 0], out[i, 1], out[i, 2] = _unit3(v0, v1, v2)
    return out


@warm_up
def _warm_up() -> None:
    """Load (or compile, the first time on a machine) the kernels for the types the engine
    passes: the structure's tables are read-only (``records.frozen``), a frame's arrays not."""

    def ro(a):
        a = np.array(a)
        a.flags.writeable = False
        return a

    pb = np.eye(3)
    prv = ro(np.array([2, 0, 1], np.int64))
    ts = ro(np.array([-1, 0, -1], np.int64))
    idx = ro(np.array([0], np.int64))
    chart = ro(np.tile(np.eye(3), (3, 1, 1)))
    filler_rays(pb, prv, ts, np.eye(3)[:1], np.eye(3)[:1], idx, idx, chart, 0.5, 0.8)
    from_chart(chart, np.zeros(3, np.complex128))


__all__ = ["filler_rays", "from_chart"]
