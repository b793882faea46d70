"""The per-frame path: every motif coordinate for one (τ, θ).

Linear quantities first (one fused multiply-add for a global τ, a sparse product for per-circle
τ), then the star points and crossings per chunk of star polygons, then the barrels' X
crossings, then the filler apexes per chunk of fillers, with their fallbacks (see the package
docstring for the geometry). A filler whose motif the sector rule rejects is judged exactly
(:func:`_rescue`) before its apexes fall back: on the command line's default design that takes
the fallbacks from 1 to 0 at the defaults, 42 to 2 at θ = 80°, 380 to 95 at θ = 85° and 504 to
17 at τ = 0.6. A corner that still falls back has its apex moved onto one of its rays where it
can (:func:`_along`), which halves the strand bends that remain (367 to 184 at θ = 85°).
Before any of that is final, the free lines through the corners that fell back turn until their
rays meet (:mod:`.turn`): on the same design 95 to 0 at θ = 85°, 17 to 0 at τ = 0.6, and at
θ = 40° (where nearly every filler fell back) 1,068 to 136, and to 0 once the crossing point on
the edge across a tangency may slide (:func:`.turn._slide`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from freeform.engine.geometry import cross
from freeform.engine.pattern.motifs import kernels
from freeform.engine.pattern.motifs.chunks import FillChunk, StarChunk
from freeform.engine.pattern.motifs.sound import sound_rows
from freeform.engine.pattern.motifs.tables import MotifGeometry, Motifs
from freeform.engine.pattern.motifs.turn import turn_lines
from freeform.engine.pattern.motifs.xcross import vs_meet, x_crossings, x_overlap
from freeform.engine.pattern.patch import evaluate_linear

#: The largest inner-circle ratio a star takes: its points stay inside its midpoints' circle.
#: θ's range keeps every star of 5 or more points below it; a polygon of 4 or fewer sides
#: (a circle between several gadgets) would ask for α ≥ 1, lines leaving the polygon, and
#: gets this instead: a contact angle a little above π/n.
ALPHA_MAX = 0.98


def alpha(theta: float, n: np.ndarray) -> np.ndarray:
    """Inner-circle ratio for the wheel star joining midpoints two apart (exact, paper §4.4),
    at most ALPHA_MAX."""
    a = np.cos(theta) / np.cos(theta - 2 * np.pi / np.asarray(n, np.float64))
    return np.where((a > ALPHA_MAX) | (a <= 0), ALPHA_MAX, a)


@dataclass(frozen=True, eq=False)
class LinearCache:
    """For a global τ the linear quantities are A + τ B: precompute A and B once."""

    a: np.ndarray
    b: np.ndarray


def linear_cache(mt: Motifs) -> LinearCache:
    p = mt.patch
    inst = mt.lin_inst
    a = _apply(mt.lin, p.anchor[inst])
    b = _apply(mt.lin, np.where(p.owner[inst] >= 0, p.spoke[inst], 0))
    if mt.lin_extra is not None:
        b = b + mt.lin_extra @ np.ones(mt.lin_extra.shape[1])
    return LinearCache(a=_sealed(a), b=_sealed(b))


def _apply(m, z: np.ndarray) -> np.ndarray:
    """m @ z for a real CSR m and complex z (:func:`kernels.real_times_complex`: scipy would
    first copy m's values into a complex array, 450 MB at 10⁵ rosettes, for every product)."""
    return kernels.real_times_complex(m.indptr, m.indices, m.data, np.ascontiguousarray(z))


def _sealed(a: np.ndarray) -> np.ndarray:
    """Read-only without a copy: the array was made here for the record alone."""
    a.flags.writeable = False
    return a


def linear_values(mt: Motifs, tau, cache: LinearCache | None = None) -> np.ndarray:
    """Every linear row for τ (scalar or per-circle): (3S + 3Q,) complex."""
    if np.ndim(tau) == 0 and cache is not None:
        return cache.a + tau * cache.b
    p = mt.patch
    inst = mt.lin_inst
    out = _apply(mt.lin, evaluate_linear(p.anchor[inst], p.spoke[inst], p.owner[inst], tau))
    if mt.lin_extra is not None:
        t = np.full(mt.lin_extra.shape[1], float(tau)) if np.ndim(tau) == 0 else tau
        out = out + mt.lin_extra @ np.asarray(t, np.float64)
    return out


def evaluate(
    mt: Motifs, tau, theta: float, cache: LinearCache | None = None, alpha_circle=None
) -> MotifGeometry:
    """All motif coordinates for τ (scalar or per-circle (V,)) and θ (radians).

    ``alpha_circle`` (V,) float64 or None: a tuned star's own α (nan: the θ rule), see
    :mod:`freeform.engine.pattern.tuning`. This is the per-frame path: a few dozen array operations
    per chunk of polygons.
    """
    S, Q = mt.n_star, mt.n_fill
    rows = _Rows(mt, tau, cache)
    pts = np.empty(3 * S + 2 * Q, np.complex128)
    star_ok = _stars(mt, rows, _inner_radii(mt, tau, theta, alpha_circle), pts)
    xc = mt.x
    # the barrels' crossings first: a pentagon's ray may need an X from another chunk
    cx_, x_ok = x_crossings(rows.pick(xc.rows)) if len(xc.poly) else (None, None)
    apex_ok = _fillers(mt, rows, theta, pts, cx_, x_ok)
    if not apex_ok.all():  # turn the free lines through corners that fell back
        apex_ok = turn_lines(mt, rows.pick, theta, pts, apex_ok)
    mismatch = 0
    if len(xc.near_poly):  # barrels whose X/PIC choice these parameters would make differently
        mismatch = int((x_overlap(rows.pick(xc.near_rows), theta) != xc.near_x).sum())
    return MotifGeometry(
        points=pts,
        seg_index=mt.seg,
        apex_ok=apex_ok,
        star_ok=star_ok,
        **broken_counts(mt, apex_ok, star_ok),
        x_mismatch=mismatch,
    )


class _Rows:
    """The linear rows (:func:`linear_values`) for one τ: ``get(a, b)`` rows a..b as a new
    array, ``into(a, b, out)`` the same written into ``out``, ``pick(i)`` the rows at indices.
    For one global τ with a cache each is A + τ·B of the rows it needs, else every row is
    evaluated once up front."""

    __slots__ = ("a", "b", "tau", "lv")

    def __init__(self, mt: Motifs, tau, cache: LinearCache | None):
        per_circle = np.ndim(tau) != 0
        self.lv = linear_values(mt, tau, cache) if per_circle or cache is None else None
        if self.lv is None:
            self.a, self.b, self.tau = cache.a, cache.b, tau

    def get(self, a: int, b: int) -> np.ndarray:
        if self.lv is not None:
            return self.lv[a:b]
        return self.a[a:b] + self.tau * self.b[a:b]

    def into(self, a: int, b: int, out: np.ndarray) -> None:
        if self.lv is not None:
            np.copyto(out, self.lv[a:b])
        else:  # straight into the point table: no temporary, no copy
            np.multiply(self.b[a:b], self.tau, out=out)
            out += self.a[a:b]

    def pick(self, i: np.ndarray) -> np.ndarray:
        if self.lv is not None:
            return self.lv[i]
        return self.a[i] + self.tau * self.b[i]


def _inner_radii(mt: Motifs, tau, theta: float, alpha_circle) -> np.ndarray:
    """(S,) the radius α·τ·r·cos(π/n) of each star edge's inner circle (paper §4.4), with a
    tuned star's own α where ``alpha_circle`` gives one."""
    ratio = alpha(theta, mt.star_sizes)[mt.star_size_index]
    if alpha_circle is not None:  # tuned stars: their own inner circle, whatever θ is
        own = np.asarray(alpha_circle)[mt.star_owner]
        ratio = np.where(np.isnan(own), ratio, own)
    ratio = ratio * mt.star_rcos
    if np.ndim(tau) != 0:
        return ratio * np.asarray(tau)[mt.star_owner]
    return ratio * tau


def _stars(mt: Motifs, rows: _Rows, rho: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """The star midpoints, points and crossings (pts[:3S]) chunk by chunk; (S,) whether each
    star point exists."""
    S = mt.n_star
    star_ok = np.empty(S, bool)
    for c in mt.star_chunks:
        lo, hi = c.lo, c.hi
        sm = pts[lo:hi]
        rows.into(lo, hi, sm)
        x, y, star_ok[lo:hi] = _star(
            c,
            sm,
            rows.get(S + lo, S + hi),
            rows.get(2 * S + lo, 2 * S + hi),
            mt.star_c[lo:hi],
            rho[lo:hi],
        )
        pts[S + lo : S + hi], pts[2 * S + lo : 2 * S + hi] = x, y
    return star_ok


def _fillers(mt: Motifs, rows: _Rows, theta: float, pts, cx_, x_ok) -> np.ndarray:
    """The filler midpoints and apexes (pts[3S:]) chunk by chunk, from the stars already in
    ``pts``; (Q,) whether each apex is the rays' own (not a fallback)."""
    S, Q = mt.n_star, mt.n_fill
    apex_ok = np.empty(Q, bool)
    sm_all, x_all = pts[:S], pts[S : 2 * S]
    rot = np.exp(1j * theta)
    base = 3 * S
    for c in mt.fill_chunks:
        lo, hi = c.lo, c.hi
        fm = pts[base + lo : base + hi]
        rows.into(base + lo, base + hi, fm)
        ft = rows.get(base + Q + lo, base + Q + hi)
        corner = functools.partial(rows.get, base + 2 * Q + lo, base + 2 * Q + hi)
        apex, apex_ok[lo:hi] = _apex(c, fm, ft, corner, sm_all, x_all, rot, cx_, x_ok)
        pts[base + Q + lo : base + Q + hi] = apex
    return apex_ok


def broken_counts(mt: Motifs, apex_ok: np.ndarray, star_ok: np.ndarray) -> dict[str, int]:
    """How many fillers have an apex that fell back, and how many drawn stars are broken (the
    plane's and the sphere's geometry records)."""
    bad = ~apex_ok
    return {
        "broken_fillers": int(len(np.unique(mt.fill_local[bad]))) if bad.any() else 0,
        "broken_stars": int(len(np.unique(mt.star_poly[~star_ok & mt.drawn_star]))),
    }


def _star(c: StarChunk, sm, sq, sd, centre, rho):
    """Star points x (on the inner circle, over each midpoint) and star crossings y, with
    whether each x exists (:func:`kernels.star_points`)."""
    return kernels.star_points(sm, sq, sd, centre, rho, c.nxt)


def _apex(c: FillChunk, fm, ft, corner, sm, x, rot, cx_=None, x_ok=None):
    """Filler apexes: where the ray toward each corner from the edge ending there meets the ray
    from the edge starting there; the fallback where they miss or leave the filler.

    Ray directions need not be unit vectors: the intersection does not depend on their length.
    ``corner()`` gives the edges' end vertices; it is called only where a fallback or the
    kernel test needs them (most frames need neither).
    ``cx_`` (H,) are the crossings of the perfect X's (see :class:`XCross`): rays along an X
    line point at (or, in a pentagon, away from) them, and a barrel's apexes at o and o' are
    the crossing itself, valid where ``x_ok``.
    """
    corner = functools.cache(corner)  # the end vertices, computed at most once per chunk
    dplus, dminus = _rays(c, fm, ft, sm, x, rot, cx_)
    m2, d2 = fm[c.nxt], dminus[c.nxt]
    # the ear fallback, the centroid of the corner's triangle (computed at most once)
    ear = functools.cache(lambda: (fm + m2 + corner()) * (1.0 / 3.0))
    raw, s, u, ok = _meet(fm, m2, dplus, d2)
    _hold_to_kernel(c, ft, raw, ok, corner)
    if len(c.xa):  # the X's crossing, exactly (both of the barrel's apexes share it)
        raw[c.xa] = cx_[c.xa_h]
        ok[c.xa] = True
    apex = raw if ok.all() else np.where(ok, raw, ear())
    sound = _barrel_sound(c, ok, fm, raw, m2) if len(c.xb_o) else None
    met = ok.copy()
    ok &= _star_shaped(c, apex, fm, m2)
    if not ok.all() and (met & ~ok).any():
        # the sector rule is sufficient, not necessary: most fillers it rejects (irregular
        # ones, large θ, small τ) have a motif that stays inside and never crosses itself.
        # Judge those exactly before falling back, so that their strands stay straight
        ok = _rescue(c, met, ok, np.where(met, raw, ear()), fm, m2, ft, corner)
    if sound is not None:
        ok[c.xb_o] = ok[c.xb_p] = sound
    if ok.all():
        out = apex
    else:
        # what still falls back: move the apex along one of its two rays instead (the star's
        # continued line first), so that one of the two strands stays straight
        out = _along(c, ok, np.where(ok, apex, ear()), fm, m2, dplus, d2, s, u, ft, corner)
    if len(c.xa):
        # not judged by the sector rule: the crossing sits in the barrel's middle, often at the
        # mean of its apexes; it is sound when it lies inside both of its lines' segments
        out[c.xa] = cx_[c.xa_h]
        ok[c.xa] = x_ok[c.xa_h]
    return out, ok


def _rays(c: FillChunk, fm, ft, sm, x, rot, cx_):
    """(dplus, dminus): each filler edge's two ray directions from its midpoint, toward its
    end and toward its start. Against another filler both make θ with the edge; against a
    star they continue the star's lines through the shared midpoint (the star's segment
    toward its edge's end pairs with our ray toward our edge's end: the edge runs the other
    way over there); along a perfect X they point at (or away from) its crossing."""
    dplus = np.empty_like(fm)
    dminus = np.empty_like(fm)
    rot_back = complex(-np.conj(rot))
    kernels.rays(
        ft, sm, x, rot, rot_back, c.theta, c.star, c.twin, c.twin_next, c.twin_prev, dplus, dminus
    )
    if len(c.xr_plus):
        v = cx_[c.xr_plus_h] - fm[c.xr_plus]
        dplus[c.xr_plus] = np.where(c.xr_plus_away, -v, v)
    if len(c.xr_minus):
        v = cx_[c.xr_minus_h] - fm[c.xr_minus]
        dminus[c.xr_minus] = np.where(c.xr_minus_away, -v, v)
    return dplus, dminus


def _meet(fm, m2, dplus, d2):
    """Where each edge's ray toward its end (from fm along dplus) meets the next edge's ray
    toward its start (from m2 along d2): (apex, s, u, ok), the apex fm + s·dplus = m2 + u·d2
    and ok where both rays run forward to it (false for parallel rays, nan); compiled
    (:func:`kernels.meet`)."""
    return kernels.meet(fm, m2, dplus, d2)


def _hold_to_kernel(c: FillChunk, ft, apex, ok, corner) -> None:
    """Containment, in ``ok``. Ahead of both rays, the apex is inside the lines of its own two
    edges. In a convex filler that is enough once the apex is also in the sector of its two
    midpoints seen from a point inside (:func:`_star_shaped`, with its centre checked to be
    inside the midpoints' polygon): within that sector the boundary is those two edges. A
    non-convex filler (rare; tested every frame) is held to every other edge line as well:
    inside them all the apex is in the kernel, visible from the whole boundary."""
    concave = kernels.concave(ft, c.nxt, c.starts, c.uniform)
    if concave.any():
        rows = np.flatnonzero(concave[c.owner])
        fb = corner()
        k_line = cross(ft, fb[c.prv])  # edge j's line: cross(t_j, p) > k_j on the inner side
        for j in c.kernel:
            jr = j[rows]
            ok[rows] &= cross(ft[jr], apex[rows]) > k_line[jr]


def _barrel_sound(c: FillChunk, ok, fm, raw, m2) -> np.ndarray:
    """A barrel drawn with PIC: its apexes near o and o' approach the middle as it thins, where
    the sector rule would reject them before anything overlaps; they are judged instead by the
    rule that chooses the X (x_overlap): both must be sound and their V's apart."""
    o_, p_ = c.xb_o, c.xb_p
    sound = ok[o_] & ok[p_]
    return sound & ~vs_meet(fm[o_], raw[o_], m2[o_], fm[p_], raw[p_], m2[p_])


def _star_shaped(c: FillChunk, apex, fm, m2) -> np.ndarray:
    """No self-crossing: the motif m_0 p_0 m_1 p_1 ... must be star-shaped about the mean of its
    apexes, each apex inside the angular sector of its two midpoints. Then no two of the
    filler's segments can cross (irregular fillers and large θ otherwise let a ray pass its
    partner's neighbour first). The ear fallback lies in its sector, so replacing a corner
    keeps the others valid. (E,) bool."""
    return kernels.star_shaped(apex, fm, m2, c.starts, c.inv_size, c.uniform)


def _sound(c: FillChunk, fs, n: int, cand, need, fm, m2, ft, fb) -> np.ndarray:
    """(F,) whether each filler ``fs`` (all of ``n`` edges) has a sound motif with apexes
    ``cand`` (:func:`sound.sound_rows`), judging the apexes where ``need``."""
    e = c.starts[fs][:, None] + np.arange(n)  # (F, n) edges, in order round each filler
    return sound_rows(ft[e], fb[c.prv[e]], cand[e], need[e], fm[e], m2[e])


def _edges_of(c: FillChunk, fs) -> np.ndarray:
    """The edges of fillers ``fs`` (chunk-local), filler by filler."""
    sizes = np.diff(np.concatenate([c.starts, [len(c.owner)]]))[fs]
    first = np.repeat(np.cumsum(sizes) - sizes, sizes)
    return np.repeat(c.starts[fs], sizes) + np.arange(int(sizes.sum())) - first


def _rescue(c: FillChunk, met, ok, cand, fm, m2, ft, corner) -> np.ndarray:
    """``ok`` with the corners of every filler that the sector rule rejected, but whose motif
    (apexes ``cand``: where the rays ``met``, else the ear) is sound (:func:`_sound`),
    accepted where their rays met.

    Exact and vectorised per filler size; it runs only on the few fillers the sector rule
    rejects, so the common frame pays nothing for it.
    """
    bad_f = np.unique(c.owner[met & ~ok])
    if not len(bad_f):
        return ok
    sizes = np.diff(np.concatenate([c.starts, [len(c.owner)]]))
    fb = corner()
    out = ok.copy()
    for n in np.unique(sizes[bad_f]):
        fs = bad_f[sizes[bad_f] == n]
        good = fs[_sound(c, fs, int(n), cand, met, fm, m2, ft, fb)]
        if len(good):
            ge = _edges_of(c, good)
            out[ge] = met[ge]
    return out


def _along(c: FillChunk, ok, out, fm, m2, dplus, dminus, s, u, ft, corner) -> np.ndarray:
    """Apexes ``out`` with each filler's fallen-back corners moved, where its motif stays
    sound, onto one of their two rays: the foot of the ear point on the ray, no farther than
    where the rays met. The ray that continues a star's line is tried first (the rosette's
    lines then run straight on), the other if that fails; a filler keeps its ears where
    neither does. Fillers beside a bowtie barrel keep their own rules.
    """
    fail = ~ok
    for x in (c.xa, c.xb_o, c.xb_p, c.xr_plus, c.xr_minus):
        if len(x):
            fail[_edges_of(c, np.unique(c.owner[x]))] = False
    if not fail.any():
        return out
    with np.errstate(divide="ignore", invalid="ignore"):
        sa = (np.conj(dplus) * (out - fm)).real / (dplus.real**2 + dplus.imag**2)
        sb = (np.conj(dminus) * (out - m2)).real / (dminus.real**2 + dminus.imag**2)
    sa = np.where(s > 0, np.minimum(sa, s), sa)
    sb = np.where(u > 0, np.minimum(sb, u), sb)
    on_a, on_b = fm + sa * dplus, m2 + sb * dminus
    star = np.zeros(len(fm), bool)
    star[c.star] = True
    pref_a = star | ~star[c.nxt]
    if c.symmetric:
        # a mirror swaps a corner's two rays (its copy runs the other way round): where the
        # star does not decide (neither ray, or both, continue a star's line), the ray whose
        # foot moves the apex less goes first, a choice every copy makes alike
        free = star == star[c.nxt]
        pref_a = np.where(free, np.abs(on_a - out) <= np.abs(on_b - out), pref_a)
    firsts = (np.where(pref_a, on_a, on_b), np.where(pref_a, sa > 0, sb > 0))
    seconds = (np.where(pref_a, on_b, on_a), np.where(pref_a, sb > 0, sa > 0))
    sizes = np.diff(np.concatenate([c.starts, [len(c.owner)]]))
    left = np.unique(c.owner[fail])
    fb = corner()
    res = out.copy()
    everywhere = np.ones(len(fm), bool)
    for pts, valid in (firsts, seconds):
        trial = np.where(fail & valid, pts, out)
        done = np.zeros(len(left), bool)
        for n in np.unique(sizes[left]):
            pick = sizes[left] == n
            done[pick] = _sound(c, left[pick], int(n), trial, everywhere, fm, m2, ft, fb)
        if done.any():
            ge = _edges_of(c, left[done])
            res[ge] = trial[ge]
        left = left[~done]
        if not len(left):
            break
    return res
