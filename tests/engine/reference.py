"""An independent, loop-by-loop reconstruction of the drawn motifs, for checking the engine.

It uses only the packing (centres, radii), the faces, the kept mask, τ and θ, and finds which
polygons meet by matching edge midpoints geometrically: none of the engine's index arrays.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree


def unit(z):
    return z / abs(z)


def cross(a, b):
    return (a.conjugate() * b).imag


def alpha(theta, n):
    return np.cos(theta) / np.cos(theta - 2 * np.pi / n)


def reference_segments(faces, z, r, interior, kept, tau, theta):
    """(K, 4) array of drawn segments."""
    faces = np.asarray(faces)
    nbrs = {v: set() for v in range(len(z))}
    for a, b, c in faces:
        for u, v in ((a, b), (b, c), (c, a)):
            nbrs[u].add(v)
            nbrs[v].add(u)
    stars = {}  # vertex -> (midpoints, star points)
    segs = []
    for v in np.flatnonzero(interior):
        ang = sorted(np.angle(z[w] - z[v]) for w in nbrs[v])
        k = len(ang)
        verts = []
        for i in range(k):
            a0, a1 = ang[i], ang[(i + 1) % k] + (2 * np.pi if i == k - 1 else 0)
            verts += [
                z[v] + tau * r[v] * np.exp(1j * a0),
                z[v] + tau * r[v] * np.exp(1j * (a0 + a1) / 2),
            ]
        n = len(verts)
        m = [(verts[j] + verts[(j + 1) % n]) / 2 for j in range(n)]
        rho = alpha(theta, n) * tau * r[v] * np.cos(np.pi / n)
        x = []
        for j in range(n):
            p, q = m[j - 1], m[(j + 1) % n]
            mid, out = (p + q) / 2, unit(-1j * (q - p))
            # solve |mid + t out - c| = rho for the root on m_j's side
            w = mid - z[v]
            b = (w.conjugate() * out).real
            disc = b * b - (abs(w) ** 2 - rho * rho)
            x.append(mid + (-b + np.sqrt(max(disc, 0.0))) * out)
        stars[v] = (m, x)
        if kept[v]:
            for j in range(n):
                segs += [(x[j], m[j - 1]), (x[j], m[(j + 1) % n])]
    # star lines ending at each star midpoint, for the fillers' rays
    mids, lines = [], []
    for m, x in stars.values():
        n = len(m)
        for j in range(n):
            mids.append(m[j])
            lines.append((x[j - 1], x[(j + 1) % n]))
    tree = cKDTree(np.stack([np.real(mids), np.imag(mids)], 1)) if mids else None
    scale = float(np.median(r))
    for a, b, c in faces:
        ra, rb, rc = r[a], r[b], r[c]
        o = ((rb + rc) * z[a] + (ra + rc) * z[b] + (ra + rb) * z[c]) / (2 * (ra + rb + rc))
        for u, v, w in ((a, b, c), (b, c, a), (c, a, b)):
            if not (kept[u] or kept[v]):
                continue
            mu = z[u] + tau * r[u] * unit(unit(z[v] - z[u]) + unit(z[w] - z[u]))
            mv = z[v] + tau * r[v] * unit(unit(z[w] - z[v]) + unit(z[u] - z[v]))
            tuv = z[u] + tau * r[u] * unit(z[v] - z[u])
            tvu = z[v] + tau * r[v] * unit(z[u] - z[v])
            segs += pic(np.array([o, mu, tuv, tvu, mv]), theta, tree, lines, scale)
    return np.array([[p.real, p.imag, q.real, q.imag] for p, q in segs])


def pic(q, theta, tree, lines, scale):
    n = len(q)
    m = [(q[i] + q[(i + 1) % n]) / 2 for i in range(n)]
    dplus, dminus = [], []
    for i in range(n):
        e = q[(i + 1) % n] - q[i]
        hit = None
        if tree is not None:
            d, k = tree.query([m[i].real, m[i].imag])
            if d < 1e-9 * scale:
                hit = lines[k]
        if hit is None:
            dplus.append(unit(e) * np.exp(1j * theta))
            dminus.append(-unit(e) * np.exp(-1j * theta))
        else:
            d1, d2 = m[i] - hit[0], m[i] - hit[1]
            if (d1.conjugate() * e).real > 0:
                dplus.append(d1), dminus.append(d2)
            else:
                dplus.append(d2), dminus.append(d1)
    raw, good = [], []
    for i in range(n):
        j = (i + 1) % n
        den = cross(dplus[i], dminus[j])
        rel = m[j] - m[i]
        s = cross(rel, dminus[j]) / den if den != 0 else -1.0
        t = cross(rel, dplus[i]) / den if den != 0 else -1.0
        p = m[i] + s * dplus[i]
        # inside every edge line but its own two (the kernel)
        others = [k for k in range(n) if k not in (i, j)]
        inside = all(cross(q[(k + 1) % n] - q[k], p - q[k]) > 0 for k in others)
        ok = s > 0 and t > 0 and inside
        raw.append(p if ok else (m[i] + m[j] + q[j]) / 3)
        good.append(ok)
    c = sum(raw) / n  # star-shaped about the mean apex: each apex within its midpoints' sector
    out = []
    for i in range(n):
        j = (i + 1) % n
        p = raw[i]
        if not (good[i] and cross(m[i] - c, p - c) > 0 and cross(p - c, m[j] - c) > 0):
            p = (m[i] + m[j] + q[j]) / 3
        out += [(m[i], p), (p, m[j])]
    return out


def match_segments(a: np.ndarray, b: np.ndarray) -> float:
    """Largest distance from a segment of a to the nearest segment of b (endpoint order free);
    inf if the counts differ."""
    if len(a) != len(b):
        return np.inf
    canon = lambda s: np.concatenate([s, s[:, [2, 3, 0, 1]]])  # noqa: E731
    tree = cKDTree(canon(b))
    d, _ = tree.query(a)
    return float(d.max()) if len(d) else 0.0
