"""An independent, loop-by-loop reconstruction of the drawn motifs, for checking the engine.

It uses only the packing (centres, radii), the faces, the kept mask, τ and θ (and the gadget
markings), and finds which polygons meet by matching edge midpoints geometrically: none of the
engine's index arrays.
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


def reference_segments(faces, z, r, interior, kept, tau, theta, gadgets=None):
    """(K, 4) array of drawn segments.

    ``gadgets`` (squares, bowties): centre vertices and [a, b] edges (paper §5). Their roles,
    polygons, fillers and perfect X's are rebuilt here from the packing's geometry alone.
    """
    faces = np.asarray(faces)
    nbrs = {v: set() for v in range(len(z))}
    for a, b, c in faces:
        for u, v in ((a, b), (b, c), (c, a)):
            nbrs[u].add(v)
            nbrs[v].add(u)
    squares, bowties = ([], []) if gadgets is None else gadgets
    removed = set(int(a) for a in squares) | set(int(v) for e in bowties for v in e)
    stars = {}  # vertex -> (midpoints, star points)
    segs = []
    for v in np.flatnonzero(interior):
        if v in removed:
            continue
        around = sorted(nbrs[v], key=lambda w: np.angle(z[w] - z[v]))
        keep = [w for w in around if w not in removed]
        k = len(keep)
        verts = []
        for i in range(k):
            w0, w1 = keep[i], keep[(i + 1) % k]
            a0 = np.angle(z[w0] - z[v])
            a1 = np.angle(z[w1] - z[v])
            if a1 <= a0:
                a1 += 2 * np.pi
            # removed neighbours between w0 and w1: the arc is split into that many + 1 pieces
            i0 = around.index(w0)
            gap = (around.index(w1) - i0) % len(around) - 1
            verts.append(z[v] + tau * r[v] * np.exp(1j * a0))
            parts = max(gap, 1) + 1  # the midpoint of a plain arc; r + 1 pieces across r
            for j in range(1, parts):
                verts.append(z[v] + tau * r[v] * np.exp(1j * (a0 + (a1 - a0) * j / parts)))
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
    gad_faces, fillers = _gadget_fillers(z, r, nbrs, squares, bowties, tau)
    xlines, barrels = _perfect_xs(fillers, theta, scale)
    for q, touches, _ in fillers:
        if any(kept[w] for w in touches):
            segs += pic(q, theta, tree, lines, scale, xlines, barrels.get(id(q)))
    for a, b, c in faces:
        if frozenset((int(a), int(b), int(c))) in gad_faces:
            continue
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


def pic(q, theta, tree, lines, scale, xlines=None, barrel=None):
    """PIC segments of polygon q. ``xlines``: {midpoint key: crossing c} of the perfect X's;
    ``barrel``: None, "x" or "pic" for a bowtie barrel (o, j, j', o', ℓ', ℓ)."""
    n = len(q)
    m = [(q[i] + q[(i + 1) % n]) / 2 for i in range(n)]
    dplus, dminus, star, xray = [], [], [], False
    for i in range(n):
        e = q[(i + 1) % n] - q[i]
        hit = None
        if tree is not None:
            d, k = tree.query([m[i].real, m[i].imag])
            if d < 1e-9 * scale:
                hit = lines[k]
        star.append(hit is not None)
        if hit is None:
            dplus.append(unit(e) * np.exp(1j * theta))
            dminus.append(-unit(e) * np.exp(-1j * theta))
        else:
            d1, d2 = m[i] - hit[0], m[i] - hit[1]
            if (d1.conjugate() * e).real > 0:
                dplus.append(d1), dminus.append(d2)
            else:
                dplus.append(d2), dminus.append(d1)
        c = (xlines or {}).get(_key(m[i], scale))
        if c is not None:  # one ray runs along the X line through this midpoint, into q
            xray = True
            d = c - m[i] if cross(e, c - m[i]) > 0 else m[i] - c
            if (d.conjugate() * e).real > 0:
                dplus[i] = d
            else:
                dminus[i] = d
    raw, good, first, ss, ts = [], [], [], [], []
    convex = all(
        cross(q[(i + 1) % n] - q[i], q[(i + 2) % n] - q[(i + 1) % n]) > 0 for i in range(n)
    )
    for i in range(n):
        j = (i + 1) % n
        den = cross(dplus[i], dminus[j])
        rel = m[j] - m[i]
        s = cross(rel, dminus[j]) / den if den != 0 else -1.0
        t = cross(rel, dplus[i]) / den if den != 0 else -1.0
        p = m[i] + s * dplus[i]
        first.append(p)
        ss.append(s), ts.append(t)
        # a convex filler needs nothing more here (the sector test below confines the apex);
        # a non-convex one holds it inside every edge line but its own two (the kernel)
        inside = True
        if not convex:
            others = [k for k in range(n) if k not in (i, j)]
            inside = all(cross(q[(k + 1) % n] - q[k], p - q[k]) > 0 for k in others)
        ok = s > 0 and t > 0 and inside
        raw.append(p if ok else (m[i] + m[j] + q[j]) / 3)
        good.append(ok)
    special = {}  # barrel corners o (apex 5) and o' (apex 2): judged by their own rule
    if barrel == "x":
        c = _x_point(m)
        raw[5] = raw[2] = c
        special = {5: True, 2: True}
    elif barrel == "pic":
        sound = good[5] and good[2] and not v_meet(m[5], first[5], m[0], m[2], first[2], m[3])
        special = {5: sound, 2: sound}
    c = sum(raw) / n  # star-shaped about the mean apex: each apex within its midpoints' sector
    # ... which must lie inside the polygon of the midpoints
    centre_in = all(cross(m[i] - c, m[(i + 1) % n] - c) > 0 for i in range(n))
    sector = [
        centre_in and cross(m[i] - c, raw[i] - c) > 0 and cross(raw[i] - c, m[(i + 1) % n] - c) > 0
        for i in range(n)
    ]
    met = [good[i] or (barrel == "x" and i in special) for i in range(n)]
    # the sector rule is sufficient, not necessary: where it rejects a corner whose rays met,
    # the filler is judged exactly (every apex inside, no two segments crossing)
    exact = any(met[i] and not sector[i] for i in range(n)) and _motif_sound(q, m, raw, met)
    out = []
    for i in range(n):
        j = (i + 1) % n
        p = raw[i]
        if i in special:
            ok = special[i]
        else:
            ok = good[i] and (sector[i] or exact)
        if not ok and not (barrel == "x" and i in special):
            p = (m[i] + m[j] + q[j]) / 3
        out.append((p, ok))
    apexes = [p for p, _ in out]
    if barrel is None and not xray and not all(ok for _, ok in out):
        apexes = _along(q, m, apexes, [ok for _, ok in out], dplus, dminus, ss, ts, star)
    return [seg for i in range(n) for seg in ((m[i], apexes[i]), (apexes[i], m[(i + 1) % n]))]


def _along(q, m, apex, ok, dplus, dminus, s, t, star):
    """Fallen-back apexes moved onto one of their rays (the foot of the ear point, no farther
    than where the rays met): the ray continuing a star line first, then the other, each
    kept only if the whole motif stays sound."""
    n = len(q)

    def foot(origin, d, p, limit):
        f = ((d.conjugate() * (p - origin)).real) / abs(d) ** 2
        return min(f, limit) if limit > 0 else f

    trials = ([], [])
    for i in range(n):
        j = (i + 1) % n
        fa = foot(m[i], dplus[i], apex[i], s[i])
        fb = foot(m[j], dminus[j], apex[i], t[i])
        a = (m[i] + fa * dplus[i], fa > 0)
        b = (m[j] + fb * dminus[j], fb > 0)
        first, second = (a, b) if star[i] or not star[j] else (b, a)
        for k, (p, valid) in enumerate((first, second)):
            trials[k].append(p if (not ok[i] and valid) else apex[i])
    for trial in trials:
        if _motif_sound(q, m, trial, [True] * n):
            return trial
    return apex


def _motif_sound(q, m, apex, met, eps=1e-9):
    """Whether a filler's motif (segments m_i–apex_i and apex_i–m_(i+1)) has every apex whose
    rays ``met`` strictly inside the filler's edge lines and no two segments that share no end
    crossing or touching (within ``eps`` of the filler's size)."""
    n = len(q)
    for i in range(n):
        if met[i] and not all(cross(q[(k + 1) % n] - q[k], apex[i] - q[k]) > 0 for k in range(n)):
            return False
    segs = [(m[i], apex[i], ("m", i), ("p", i)) for i in range(n)]
    segs += [(m[(i + 1) % n], apex[i], ("m", (i + 1) % n), ("p", i)) for i in range(n)]
    size4 = (sum(abs(q[(i + 1) % n] - q[i]) for i in range(n)) / n) ** 4 * eps
    for x in range(len(segs)):
        for y in range(x + 1, len(segs)):
            a0, a1, *ea = segs[x]
            b0, b1, *eb = segs[y]
            if set(ea) & set(eb):
                continue  # neighbours in the motif: they share a midpoint or an apex
            d1 = cross(a1 - a0, b0 - a0) * cross(a1 - a0, b1 - a0)
            d2 = cross(b1 - b0, a0 - b0) * cross(b1 - b0, a1 - b0)
            if d1 <= size4 and d2 <= size4:
                return False
    return True


def _key(p, scale):
    return (round(p.real / scale * 1e7), round(p.imag / scale * 1e7))


def _x_point(m):
    """Crossing of the lines m0–m3 and m5–m2 of a barrel's midpoints."""
    d1, d2 = m[3] - m[0], m[2] - m[5]
    s = cross(m[5] - m[0], d2) / cross(d1, d2)
    return m[0] + s * d1


def v_meet(a0, a1, a2, b0, b1, b2):
    """Whether polylines a0 a1 a2 and b0 b1 b2 touch or cross."""

    def meet(p, q, r, t):
        d1, d2 = cross(t - r, p - r), cross(t - r, q - r)
        d3, d4 = cross(q - p, r - p), cross(q - p, t - p)
        return d1 * d2 <= 0 and d3 * d4 <= 0

    return any(meet(p, q, r, t) for p, q in ((a0, a1), (a1, a2)) for r, t in ((b0, b1), (b1, b2)))


def pic_overlaps(q, theta):
    """Whether plain PIC (θ rays on the edges around o and o') overlaps itself in barrel q."""
    n = len(q)
    m = [(q[i] + q[(i + 1) % n]) / 2 for i in range(n)]

    def apex(i):
        j = (i + 1) % n
        da = unit(q[j] - q[i]) * np.exp(1j * theta)
        db = -unit(q[(j + 1) % n] - q[j]) * np.exp(-1j * theta)
        den = cross(da, db)
        rel = m[j] - m[i]
        s, t = cross(rel, db) / den, cross(rel, da) / den
        p = m[i] + s * da
        inside = all(cross(q[(k + 1) % n] - q[k], p - q[k]) > 0 for k in range(n))
        return p, s > 0 and t > 0 and inside

    (po, ok_o), (pp, ok_p) = apex(5), apex(2)
    return not (ok_o and ok_p) or v_meet(m[5], po, m[0], m[2], pp, m[3])


def _perfect_xs(fillers, theta, scale):
    """The X lines of the barrels PIC would overlap in: ({midpoint key: c}, {id(q): mode})."""
    xl, mode = {}, {}
    for q, _, barrel in fillers:
        if not barrel:
            continue
        if pic_overlaps(q, theta):
            m = [(q[i] + q[(i + 1) % 6]) / 2 for i in range(6)]
            c = _x_point(m)
            for i in (0, 2, 3, 5):
                xl[_key(m[i], scale)] = c
            mode[id(q)] = "x"
        else:
            mode[id(q)] = "pic"
    return xl, mode


def _gadget_fillers(z, r, nbrs, squares, bowties, tau):
    """The gadgets' faces and fillers [(polygon, circles it touches, is a barrel)].

    Roles come from the centres' positions: a square's ring sorted by angle about its centre;
    a bowtie's d is the common neighbour with (a, d, b) counter-clockwise.
    """

    def tp(v, w):  # v's polygon vertex at its tangency with w
        return z[v] + tau * r[v] * unit(z[w] - z[v])

    def arc(v, w0, w1, j, parts):  # point j of `parts` pieces of v's arc from w0 ccw to w1
        a0, a1 = np.angle(z[w0] - z[v]), np.angle(z[w1] - z[v])
        if a1 <= a0:
            a1 += 2 * np.pi
        return z[v] + tau * r[v] * np.exp(1j * (a0 + (a1 - a0) * j / parts))

    faces, fillers = set(), []
    for a in squares:
        ring = sorted(nbrs[a], key=lambda w: np.angle(z[w] - z[a]))
        for t in range(4):
            faces.add(frozenset((int(a), int(ring[t]), int(ring[(t + 1) % 4]))))
        ii = [arc(x, ring[(t + 1) % 4], ring[(t - 1) % 4], 1, 2) for t, x in enumerate(ring)]
        o = sum(ii) / 4
        for t in range(4):
            x, y = ring[t], ring[(t + 1) % 4]
            q = np.array([o, ii[t], tp(x, y), tp(y, x), ii[(t + 1) % 4]])
            fillers.append((q, (x, y), False))
    for a, b in bowties:
        d, f = sorted(nbrs[a] & nbrs[b])
        if cross(z[d] - z[a], z[b] - z[a]) < 0:  # want (a, d, b) counter-clockwise
            d, f = f, d
        (c,) = nbrs[a] - {b, d, f}
        (e,) = nbrs[b] - {a, d, f}
        for tri in ((a, c, d), (a, d, b), (b, d, e), (b, e, f), (a, b, f), (a, f, c)):
            faces.add(frozenset(int(v) for v in tri))
        i_ = arc(c, d, f, 1, 2)
        k_ = arc(e, f, d, 1, 2)
        jp, j_ = arc(d, e, c, 1, 3), arc(d, e, c, 2, 3)
        l_, lp = arc(f, c, e, 1, 3), arc(f, c, e, 2, 3)
        o, o2 = (i_ + j_ + l_) / 3, (jp + k_ + lp) / 3
        fillers += [
            (np.array([o, i_, tp(c, d), tp(d, c), j_]), (c, d), False),
            (np.array([o, l_, tp(f, c), tp(c, f), i_]), (f, c), False),
            (np.array([o2, jp, tp(d, e), tp(e, d), k_]), (d, e), False),
            (np.array([o2, k_, tp(e, f), tp(f, e), lp]), (e, f), False),
            (np.array([o, j_, jp, o2, lp, l_]), (d, f), True),
        ]
    return faces, fillers


#: Largest distance (packing units) between an engine segment and its reference counterpart.
MATCH_TOL = 1e-10


def match_segments(a: np.ndarray, b: np.ndarray) -> float:
    """Largest distance between matched segments of a and b (endpoint order free), or inf if
    they do not match one to one: the counts differ, or two segments of one set have the same
    nearest segment in the other (then some segment of the other is matched by none).

    Both directions are measured, so a segment of b that a misses counts as much as a segment
    of a that b misses.
    """
    if len(a) != len(b):
        return np.inf
    if not len(a):
        return 0.0
    canon = lambda s: np.concatenate([s, s[:, [2, 3, 0, 1]]])  # noqa: E731
    worst = 0.0
    for p, q in ((a, b), (b, a)):
        d, k = cKDTree(canon(q)).query(p)
        if len(np.unique(k % len(q))) != len(p):  # not one to one
            return np.inf
        worst = max(worst, float(d.max()))
    return worst
