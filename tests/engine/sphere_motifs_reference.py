"""The sphere's filler pass as numpy code (the first formulation), kept as the reference
that the compiled ``engine.pattern.sphere.kernels.filler_rays`` and ``from_chart`` must equal
(tests/engine/pattern/test_sphere_kernels.py)."""

from __future__ import annotations

import numpy as np

from freeform.engine.geometry import cross3, unit3
from freeform.engine.pattern.motifs import Motifs
from freeform.engine.pattern.motifs.evaluate import _apex


def _in_chart(chart: np.ndarray, p: np.ndarray) -> np.ndarray:
    """(p·e1, p·e2, p·n) of each row of p in its chart."""
    return np.einsum("qij,qj->qi", chart, p)


def _fillers(c, mt: Motifs, chart: np.ndarray, inst, sm, x, theta: float):
    """Midpoints, apexes and apex_ok of the filler edges of chunk ``c`` (module docstring)."""
    lo, hi = c.lo, c.hi
    pb = inst[mt.patch.nxt[mt.fill_edge[lo:hi]]]
    pa = pb[c.prv]  # the corner before: the same filler
    fm = unit3(pa + pb)
    t = unit3(pb - pa)  # tangent at fm: (b − a)·(a + b) = 0
    turn = cross3(fm, t)
    ct, st = np.cos(theta), np.sin(theta)
    dplus = ct * t + st * turn
    dminus = -ct * t + st * turn
    ts = mt.fill_twin_star[lo:hi]
    star = ts >= 0
    if star.any():  # continue the star's great circles through the shared midpoint
        tw = ts[star]
        m_s = sm[tw]
        dplus[star] = cross3(cross3(x[mt.s_next[tw]], m_s), m_s)
        dminus[star] = cross3(cross3(x[mt.s_prev[tw]], m_s), m_s)
    m3, b3 = _in_chart(chart, fm), _in_chart(chart, pb)
    mz = m3[:, 0] + 1j * m3[:, 1]
    z_m = mz / m3[:, 2]
    z_b = (b3[:, 0] + 1j * b3[:, 1]) / b3[:, 2]
    # a great circle leaving m along d: the chart's derivative there, up to a positive factor
    # (m·n > 0): d_xy (m·n) − m_xy (d·n); handed to the pass as the line through m and m − that
    lines = np.empty(2 * (hi - lo), np.complex128)
    for k, d in enumerate((dplus, dminus)):
        d3 = _in_chart(chart, d)
        lines[k * (hi - lo) : (k + 1) * (hi - lo)] = z_m - (
            (d3[:, 0] + 1j * d3[:, 1]) * m3[:, 2] - mz * d3[:, 2]
        )
    apex_z, ok = _apex(c, z_m, z_b - z_b[c.prv], lambda: z_b, z_m, lines, 1.0)
    apex = unit3(
        chart[:, 2] + apex_z.real[:, None] * chart[:, 0] + apex_z.imag[:, None] * chart[:, 1]
    )
    return fm, apex, ok
