"""Turning a filler's free lines where θ's rays miss (paper §3, §4.4: PIC with chosen contact
angles).

Why fillers fall back. At a filler corner c the ray from the midpoint m1 of the edge ending at c
and the ray from the midpoint m2 of the edge starting there must meet ahead of both. Each ray
lies either on the corner's side of the chord m1 m2 (it is *shallow*: its angle with its edge
is below the chord's) or beyond it (*steep*); two rays meet ahead exactly when both are on the
same side. With one contact angle everywhere the chord's angles at m1 and m2 differ in an
irregular filler, so for every θ between them one ray is shallow and the other steep: near
θ ≈ 37° the T–T corners of a pentagon (the chord is then nearly one of the rays), at large θ
the corners whose apex would go past the middle, at τ far from 0.8 the short T–T edge. Those
bands cover most of θ away from 60°–80°, which is why nearly every filler fell back at θ = 40°.

The paper already gives the answer for an edge shared with a star: its rays take the contact
angles that continue the star's lines, "not symmetric across the perpendicular bisector of e"
(§4.4). An edge shared by two fillers (or on the outline) has the same freedom: each of its two
*lines* (a line through the midpoint, one ray on each side) may take its own contact angle,
and the strands still run straight through the midpoint. So where a corner falls back, the free
lines that meet there are turned, as little as possible from θ, until every corner each line
serves has its rays meeting inside the filler:

- a corner whose other ray is fixed (a star's line) gives the free line an interval of
  directions: those toward the fixed ray's stretch inside the quadrilateral
  (centre, m1, c, m2) of the corner, kept away from its ends (:data:`STRETCH`), so the apex is
  neither at a midpoint nor at the filler's middle (:func:`_toward`);
- a line serves at most two corners (one in each filler beside it): its direction is the one
  nearest θ in the intersection of their intervals;
- where both rays of a corner are free (a pentagon's corner at the incentre o) the two lines
  are chosen together: candidates for the first across its interval, the second then nearest θ
  in its own interval and the one the first leaves it (:func:`_pairs`).

A change is kept only where every filler it touches ends up with a sound motif (every apex
inside, no two segments crossing: the exact test of the evaluation); the rest is undone, and
what still fails falls back as before. Only failing fillers and their neighbours are visited,
so a frame without fallbacks pays nothing. The perfect X's fillers (bowtie barrels and the
pentagons following their lines) keep their own rules.

Across a tangency. Two stars' lines across one tangency can ask one T–T line to be shallow
for one and steep for the other (their intervals are disjoint, by a few degrees, in a band of θ
that falls with τ: about 60° at τ 0.55, 48° at 0.7, 40° at 0.8); no line through the midpoint
serves both. There the stars' lines all pass within a few hundredths of the edge from its
midpoint, and the point where the edge's two lines cross is free to move: both fillers see
the same point and the same two lines, so the strands still cross there, straight. It slides
along the edge to where each line has the two stars' lines it meets on either side of it
(:func:`_slide`), or, where no point of the edge serves both lines, leaves the edge by as
little: the four apexes go on the stars' lines and the crossing point is where the two lines
through them cross (:func:`_across`); the two fillers' segments then cross their shared edge
for that short stretch. On 300 uniform points this takes the fallbacks at τ 0.8, θ 40° from
243 to 2, at τ 0.7, θ 45° from 101 to 0.
"""

from __future__ import annotations

import numpy as np

from freeform.engine.geometry import cross
from freeform.engine.pattern.motifs.sound import sound_rows
from freeform.engine.pattern.motifs.tables import Motifs

#: The part of the fixed ray's stretch inside the corner's quadrilateral where an apex may go
#: (fractions from its midpoint): an apex near the midpoint makes a stub, one at the far end
#: a spike to the filler's middle.
STRETCH = (0.15, 0.85)
#: Candidates for the first of two coupled lines, across its interval.
PAIR_SAMPLES = 9
#: Rounds of choosing again the lines at corners that still fail.
REFINE = 3
#: Rounds of undoing changes that leave a filler unsound.
ROUNDS = 3
#: How far a crossing point may slide along its edge from the midpoint, each way (a fraction
#: of the edge: it stays off the stars' corners), where in the span that serves both its lines
#: it is tried (:func:`_slide_candidates`), and what a slide by the whole edge costs against
#: turning its lines (radians).
SLIDE = 0.3
SPAN_AT = (0.5, 0.25, 0.75, 0.1, 0.9)
SLIDE_COST = 1.0
#: Where the apexes go on the stars' lines when the crossing point leaves the edge
#: (:func:`_across`): fractions of the way from the star edge's midpoint to the edge.
ACROSS = (0.9, 0.8, 0.7, 0.6, 0.5)


def turn_lines(mt: Motifs, pick, theta: float, pts: np.ndarray, ok: np.ndarray) -> np.ndarray:
    """Turn free lines where corners fall back (module docstring); ``pts`` (the point table)
    gets the new apexes of every filler that is sound after the change. Returns ``ok`` with
    those fillers' corners set.

    ``pick(i)`` gives the linear rows at indices i (``evaluate._Rows.pick``); ``ok`` (Q,) bool
    says which corners hold their rays' own apex.
    """
    free = mt.turnable
    bad = np.flatnonzero(~ok)
    lines = _lines_at(mt, free, bad)
    if not len(lines):
        return ok
    loc = _Local(mt, pick, theta, pts, free, lines)
    turn = _solve(loc)
    for _ in range(REFINE):  # lines at corners that still fail, against their partners now
        sound = loc.judge(turn)
        redo = ~sound[loc.line_fillers].all(axis=1)
        if not redo.any():
            break
        _resolve(loc, np.flatnonzero(redo), turn)
    sound = loc.judge(turn)
    before = turn.copy()
    slide = _slide(loc, turn, sound)
    was = np.ones(len(loc.fillers), bool)
    np.logical_and.at(was, loc.owner, ok[loc.E])
    keep = np.ones(len(lines), bool)
    slid = slide != 0
    pair_fillers = loc.line_fillers[loc.pair[:, 0]]
    rounds = 0
    while True:  # each pass undoes some lines or slides, or stops: it ends
        sound = loc.judge(np.where(keep, turn, 0.0), np.where(slid, slide, 0.0))
        broke = was & ~sound  # a change may leave a failing filler failing, never break one
        spoilt = broke[loc.line_fillers].any(axis=1) & keep
        # a slid point stays only where both fillers beside it end sound: a filler that falls
        # back keeps the apexes it had, made for the midpoint
        unslid = slid & ~sound[pair_fillers].all(axis=1)
        rounds += 1
        if unslid.any():
            slid &= ~unslid
            turn[loc.pair[unslid]] = before[loc.pair[unslid]]
        elif spoilt.any() and rounds <= ROUNDS:
            keep &= ~spoilt
        else:
            break
    return loc.write(sound, ok, pts, np.where(keep, turn, 0.0))


def _slide(loc: _Local, turn: np.ndarray, sound: np.ndarray) -> np.ndarray:
    """(P,) how far each pair's crossing point slides along its edge (a fraction of it), with
    the pair's two lines set in ``turn``: for the pairs with a filler still unsound, the
    nearest position to the midpoint (then the least turning) where both lines find a direction
    that meets the stars' lines at both their corners (:func:`_toward` from the slid point).

    Why it helps: at the midpoint one line can be asked to be shallow for one star and steep
    for the other (the module's doubt). The chord from the crossing point to a star edge's
    midpoint turns as the point slides, so a point nearer one corner makes that corner's
    interval and the other's overlap. The strands still cross on the edge, straight: both
    fillers see the same point and the same two lines.
    """
    slide = np.zeros(len(loc.pair), np.complex128)
    need = np.flatnonzero(~sound[loc.line_fillers[loc.pair[:, 0]]].all(axis=1))
    if not len(need):
        return slide
    pl = loc.pair[need]  # (n, 2): the minus and plus line
    e0 = loc.side[pl[:, 0], 0]
    best_cost, best_t = np.full(len(need), np.inf), np.zeros(len(need), np.complex128)
    best_turn = turn[pl].copy()
    for t in _slide_candidates(loc, pl, e0):
        lo, hi = np.full(pl.shape, -np.pi / 2), np.full(pl.shape, np.pi / 2)
        for j, k in ((0, 0), (0, 1), (1, 0), (1, 1)):
            has = np.flatnonzero(loc.side[pl[:, j], k] >= 0)
            e, d0, apex, part, _, pray = _corner(loc, pl[has, j], k)
            m = loc.fm0[e] + t[has] * loc.ft[e0[has]]  # the slid point, in this side's frame
            a, b = _toward(m, d0, loc.fm0[part], pray, loc.fb[apex], loc.centre[e])
            lo[has, j], hi[has, j] = np.maximum(lo[has, j], a), np.minimum(hi[has, j], b)
        tt = np.clip(0.0, lo, hi)
        cost = SLIDE_COST * np.abs(t) + np.abs(tt).sum(axis=1)
        win = (lo <= hi).all(axis=1) & (cost < best_cost) & (t != 0)
        best_cost[win], best_t[win], best_turn[win] = cost[win], t[win], tt[win]
    left = np.flatnonzero(~np.isfinite(best_cost))
    if len(left):
        t, tt, closes = _across(loc, pl[left], e0[left])
        best_t[left[closes]], best_turn[left[closes]] = t[closes], tt[closes]
    turn[pl] = best_turn
    slide[need] = best_t
    return slide


def _across(loc: _Local, pl: np.ndarray, e0: np.ndarray):
    """((n,) complex slides, (n, 2) turns, (n,) whether it closes) for the pairs that no
    point on their edge serves.

    The four apexes go on the stars' lines themselves, each a fraction :data:`ACROSS` of the
    way from its star edge's midpoint to where that line crosses the edge; each free line runs
    through the two apexes it joins, and the crossing point is where the two free lines cross:
    off the edge, by a few hundredths of it, since the stars' lines all pass that close to the
    midpoint in the band. The strands still run straight through the crossing point and along
    every star's line; the slide is a complex fraction of the edge (its imaginary part toward
    the first side's filler). It does not close where the free lines do not cross between
    their apexes.
    """
    n = len(pl)
    c = np.zeros((n, 2, 2), np.complex128)  # apex of line j on side k, in side 0's frame
    d0 = np.zeros((n, 2, 2), np.complex128)
    ft0, m0 = loc.ft[e0], loc.fm0[e0]
    ok = np.ones(n, bool)
    best_t, best_turn = np.zeros(n, np.complex128), np.zeros((n, 2))
    best_cost = np.full(n, np.inf)
    for f in ACROSS:
        for j, k in ((0, 0), (0, 1), (1, 0), (1, 1)):
            e, d0[:, j, k], _, part, _, pray = _corner(loc, pl[:, j], k)
            a, d = loc.fm0[part], pray
            with np.errstate(divide="ignore", invalid="ignore"):
                s = cross(loc.fm0[e] - a, ft0) / cross(d, ft0)
            ok &= s > 0
            c[:, j, k] = a + f * s * d - (loc.fm0[e] - m0)  # the other side's frame: a period
        p0, p1, q0, q1 = c[:, 0, 0], c[:, 0, 1], c[:, 1, 0], c[:, 1, 1]
        u, v = p1 - p0, q1 - q0
        with np.errstate(divide="ignore", invalid="ignore"):
            lam = cross(q0 - p0, v) / cross(u, v)
            mu = cross(q0 - p0, u) / cross(u, v)
        x = p0 + lam * u
        closes = ok & (lam > 0) & (lam < 1) & (mu > 0) & (mu < 1)
        with np.errstate(divide="ignore", invalid="ignore"):
            tt = np.stack([np.angle((c[:, j, 0] - x) / d0[:, j, 0]) for j in (0, 1)], 1)
            t = (x - m0) / ft0
        cost = SLIDE_COST * np.abs(t) + np.abs(tt).sum(axis=1)
        # each line still leans toward the corners it serves (as every turn: :func:`_toward`)
        win = closes & (np.abs(tt) < np.pi / 2).all(axis=1) & (cost < best_cost)
        best_cost[win], best_t[win], best_turn[win] = cost[win], t[win], tt[win]
    return best_t, best_turn, np.isfinite(best_cost)


def _slide_candidates(loc: _Local, pl: np.ndarray, e0: np.ndarray) -> list[np.ndarray]:
    """Positions to try for each pair's crossing point, (n,) arrays of fractions of the edge
    (zero where there is none): points of the stretch where each of the two lines has the
    stars' lines it meets on either side of it. A star's line crosses the edge at q;
    a line through p meets the lines crossing at q and q' on its two sides wherever p lies
    between q and q' (nearly always near the band, where the stars' lines pass within a few
    hundredths of the edge from its midpoint), so p in both lines' spans serves all four
    corners."""
    n = len(pl)
    q = np.full((n, 2, 2), np.nan)
    ft0 = loc.ft[e0]
    for j, k in ((0, 0), (0, 1), (1, 0), (1, 1)):
        has = np.flatnonzero(loc.side[pl[:, j], k] >= 0)
        e, _, _, part, _, pray = _corner(loc, pl[has, j], k)
        m, a, d, f = loc.fm0[e], loc.fm0[part], pray, ft0[has]
        with np.errstate(divide="ignore", invalid="ignore"):
            s = cross(m - a, f) / cross(d, f)
            q[has, j, k] = np.where(s > 0, ((a + s * d - m) / f).real, np.nan)
    valid = np.isfinite(q).all(axis=(1, 2))
    q = np.where(valid[:, None, None], q, 0.0)
    lo, hi = q.min(axis=2).max(axis=1), q.max(axis=2).min(axis=1)
    span = valid & (lo < hi)
    return [np.clip(np.where(span, lo + f * (hi - lo), 0.0), -SLIDE, SLIDE) for f in SPAN_AT]


def _lines_at(mt: Motifs, free: np.ndarray, bad: np.ndarray) -> np.ndarray:
    """The free lines through the failing corners ``bad`` (apex e: the corner at the end of
    edge e), and the free lines they meet at their other corners (so that a pair meeting at
    a pentagon's o can turn together), as canonical keys 2·edge + (1 for the ray toward the
    edge's end): a line is named by the lower of its two edges (the same line runs on in the
    filler across, with the same sign: a ray leaning toward our end leans toward the other
    side's end there)."""
    nxt, prv = mt.f_next, mt.f_prev
    nb = nxt[bad]
    e = np.concatenate([bad, nb])
    plus = np.concatenate([np.ones(len(bad), bool), np.zeros(len(nb), bool)])
    e, plus = e[free[e]], plus[free[e]]
    tw = mt.fill_twin_fill[e]
    sides = [e, tw[tw >= 0]]
    signs = [plus, plus[tw >= 0]]
    part = [np.where(p, nxt[x], prv[x]) for x, p in zip(sides, signs, strict=True)]
    e_all = np.concatenate([e, *part])
    plus_all = np.concatenate([plus, *[~p for p in signs]])  # a partner leans the other way
    keep = free[e_all]
    e_all, plus_all = e_all[keep], plus_all[keep]
    both = slidable(mt, free)[e_all]  # both lines of such an edge, so that they can slide
    e_all = np.concatenate([e_all, e_all[both]])
    plus_all = np.concatenate([plus_all, ~plus_all[both]])
    return np.unique(_key(mt, e_all, plus_all))


def slidable(mt: Motifs, free: np.ndarray) -> np.ndarray:
    """(Q,) bool: free filler edges whose four corners (two on each side, one where the edge
    is on the outline) all have a star's line as the other ray: the short edge across a
    tangency (between T[u,v] and T[v,u]). Its crossing point may slide along it (:func:`_slide`)."""
    star = mt.fill_twin_star >= 0
    beside = star[mt.f_next] & star[mt.f_prev]
    tw = mt.fill_twin_fill
    across = (tw >= 0) & beside[np.maximum(tw, 0)]
    return free & beside & across


def _key(mt: Motifs, e: np.ndarray, plus: np.ndarray) -> np.ndarray:
    tw = mt.fill_twin_fill[e]
    low = np.where((tw >= 0) & (tw < e), tw, e)
    return 2 * low + plus


class _Local:
    """The failing lines and every filler they touch, in a local numbering: the fillers'
    edges filler by filler (``E``), their midpoints, edge vectors, corners and θ rays; each
    line's edge on each side (``side``, -1 where none) and the fillers it touches."""

    def __init__(self, mt: Motifs, pick, theta: float, pts, free, lines):
        self.mt, self.free = mt, free
        S, Q = mt.n_star, mt.n_fill
        edge, plus = lines // 2, (lines % 2).astype(bool)
        twin = mt.fill_twin_fill[edge]
        fl = mt.fill_local
        fillers = np.unique(np.concatenate([fl[edge], fl[twin[twin >= 0]]]))
        sizes = mt.fill_ptr[fillers + 1] - mt.fill_ptr[fillers]
        first = np.repeat(np.cumsum(sizes) - sizes, sizes)
        E = np.repeat(mt.fill_ptr[fillers], sizes) + np.arange(int(sizes.sum())) - first
        self.E, self.fillers, self.sizes = E, fillers, sizes
        local = np.full(Q, -1, np.int64)
        local[E] = np.arange(len(E))
        self.nxt = local[mt.f_next[E]]
        self.prv = local[mt.f_prev[E]]
        self.owner = np.repeat(np.arange(len(fillers)), sizes)
        base = 3 * S
        self.fm = self.fm0 = pts[base + E]
        self.ft = pick(base + Q + E)
        self.fb = pick(base + 2 * Q + E)
        self.centre = (np.add.reduceat(self.fm, np.cumsum(sizes) - sizes) / sizes)[self.owner]
        rot = np.exp(1j * theta)
        self.d0p, self.d0m = self.ft * rot, -self.ft * np.conj(rot)
        self.dplus, self.dminus = self._fixed_rays(pts, S, E)
        self.plus = plus
        self.side = np.stack([local[edge], np.where(twin >= 0, local[np.maximum(twin, 0)], -1)], 1)
        filler_of = np.where(self.side >= 0, self.owner[np.maximum(self.side, 0)], -1)
        self.line_fillers = np.where(filler_of >= 0, filler_of, filler_of[:, :1])
        self.line_of = self._line_table(mt, E, local, lines)
        self.pair = self._pairs_table(mt, lines)

    def _pairs_table(self, mt, lines):
        """(P, 2) the indices among ``lines`` of the minus and plus line of every slidable
        edge (:func:`slidable`) that has both."""
        i = np.flatnonzero(lines[:-1] + 1 == lines[1:])
        i = i[(lines[i] % 2 == 0) & slidable(mt, self.free)[lines[i] // 2]]
        return np.stack([i, i + 1], 1)

    def moved(self, slide: np.ndarray) -> np.ndarray:
        """The local edges' midpoints with each pair's crossing point slid by ``slide`` (P,),
        a fraction of the edge on its first side (the same point seen from the other side,
        where the edge runs the other way). The same displacement on both sides: on a torus
        the two sides' coordinates differ by a period."""
        fm = self.fm0.copy()
        e0 = self.side[self.pair[:, 0], 0]
        step = slide * self.ft[e0]
        for k in (0, 1):
            e = self.side[self.pair[:, 0], k]
            fm[e[e >= 0]] += step[e >= 0]
        return fm

    def _fixed_rays(self, pts, S, E):
        """Every local edge's rays: θ's for free edges, the star's continued lines across
        stars (as ``evaluate._rays``)."""
        mt = self.mt
        dplus, dminus = self.d0p.copy(), self.d0m.copy()
        tws = mt.fill_twin_star[E]
        st = np.flatnonzero(tws >= 0)
        m = pts[tws[st]]
        dplus[st] = m - pts[S + mt.s_next[tws[st]]]
        dminus[st] = m - pts[S + mt.s_prev[tws[st]]]
        return dplus, dminus

    def _line_table(self, mt, E, local, lines):
        """(len(E), 2) the index among ``lines`` of each local edge's plus and minus line, or
        -1 (a fixed ray, or a free line that does not turn)."""
        out = np.full((len(E), 2), -1, np.int64)
        ok = self.free[E]
        for col, plus in ((0, True), (1, False)):
            k = _key(mt, E[ok], np.full(int(ok.sum()), plus))
            pos = np.searchsorted(lines, k)
            hit = (pos < len(lines)) & (lines[np.minimum(pos, len(lines) - 1)] == k)
            out[np.flatnonzero(ok)[hit], col] = pos[hit]
        return out

    def rays(self, turn: np.ndarray):
        """(dplus, dminus) of the local edges with each line turned by ``turn`` (radians)."""
        dplus, dminus = self.dplus.copy(), self.dminus.copy()
        for col, d, d0 in ((0, dplus, self.d0p), (1, dminus, self.d0m)):
            li = self.line_of[:, col]
            has = li >= 0
            d[has] = d0[has] * np.exp(1j * turn[li[has]])
        return dplus, dminus

    def judge(self, turn: np.ndarray, slide: np.ndarray | None = None) -> np.ndarray:
        """(fillers,) bool: the motif of each local filler is sound with the lines turned (and
        the pairs' crossing points slid by ``slide``)."""
        self.fm = self.fm0 if slide is None else self.moved(slide)
        dplus, dminus = self.rays(turn)
        self.apex, self.met = _meet(self.fm, self.fm[self.nxt], dplus, dminus[self.nxt])
        return _sound(self)

    def write(self, sound, ok, pts, turn) -> np.ndarray:
        """Sound fillers' apexes into ``pts``, their corners into ``ok``. A filler that was
        failing and still is keeps its fallback, and the corners it has on a turned line fall
        back too (their apexes are on the line as it was: the strand bends there)."""
        mt = self.mt
        e = sound[self.owner]
        out = ok.copy()
        out[self.E[e]] = True
        pts[3 * mt.n_star + mt.n_fill + self.E[e]] = self.apex[e]
        pts[3 * mt.n_star + self.E] = self.fm  # slid crossing points (kept only where sound)
        li = self.line_of
        moved = (li >= 0) & (turn[np.maximum(li, 0)] != 0)  # (E, 2): plus, minus line turned
        on = moved[:, 0] | moved[self.nxt, 1]  # apex j: edge j's plus ray, edge j + 1's minus
        stale = ~e & on
        out[self.E[stale]] = False
        return out


def _meet(m1, m2, d1, d2):
    """Apex of each corner (m1 + s·d1 = m2 + u·d2) and whether both rays run forward to it."""
    den = cross(d1, d2)
    rel = m2 - m1
    with np.errstate(divide="ignore", invalid="ignore"):
        s = cross(rel, d2) / den
        u = cross(rel, d1) / den
    return m1 + s * d1, (s > 0) & (u > 0)


def _toward(m, d0, p, q, corner, centre):
    """(lo, hi) turns from d0 of a ray from m that meets the ray p + s·q within STRETCH of its
    stretch inside the quadrilateral (centre, m, corner, p); lo > hi where there is none.

    The fixed ray leaves p on the corner's side of the chord p m or beyond it; it leaves the
    quadrilateral through m's edge toward the corner or toward the centre, respectively, and
    the directions from m to the points of that stretch are the interval (they turn one way,
    by less than π)."""
    shallow = np.sign(cross(m - p, q)) == np.sign(cross(m - p, corner - p))
    w = np.where(shallow, corner, centre) - m
    with np.errstate(divide="ignore", invalid="ignore"):
        s = cross(m - p, w) / cross(q, w)
    x = p + s * q
    a0 = np.angle((p + STRETCH[0] * (x - p) - m) / d0)
    a1 = np.angle((p + STRETCH[1] * (x - p) - m) / d0)
    none = ~np.isfinite(s) | (s <= 0) | (np.abs(a1 - a0) >= np.pi / 2)
    return np.where(none, 1.0, np.minimum(a0, a1)), np.where(none, -1.0, np.maximum(a0, a1))


def _corner(loc: _Local, li: np.ndarray, k: int, rays=None):
    """Line li's corner on side k: (the line's local edge there, its midpoint, its θ ray there
    (reversed on the far side), the apex's corner point, the partner's edge, whether the
    partner is fixed, the partner's ray)."""
    e = loc.side[li, k]
    plus = loc.plus[li]
    d0 = np.where(plus, loc.d0p[e], loc.d0m[e])
    part = np.where(plus, loc.nxt[e], loc.prv[e])
    apex = np.where(plus, e, loc.prv[e])
    pline = np.where(plus, loc.line_of[part, 1], loc.line_of[part, 0])
    dplus, dminus = (loc.dplus, loc.dminus) if rays is None else rays
    pray = np.where(plus, dminus[part], dplus[part])
    return e, d0, apex, part, pline, pray


def _solve(loc: _Local) -> np.ndarray:
    """(lines,) turns: each line nearest θ in its fixed corners' intervals; lines coupled at a
    corner with another free line chosen in pairs."""
    n = len(loc.plus)
    side_lo, side_hi = np.full((n, 2), -np.pi / 2), np.full((n, 2), np.pi / 2)
    couple = np.full((n, 2), -1, np.int64)  # partner line and the side it meets on
    for k in (0, 1):
        has = np.flatnonzero(loc.side[:, k] >= 0)
        e, d0, apex, part, pline, pray = _corner(loc, has, k)
        fixed = pline < 0
        a, b = _toward(loc.fm[e], d0, loc.fm[part], pray, loc.fb[apex], loc.centre[e])
        f = has[fixed]
        side_lo[f, k], side_hi[f, k] = a[fixed], b[fixed]
        c = has[~fixed]
        couple[c, 0], couple[c, 1] = pline[~fixed], k
    lo, hi = side_lo.max(axis=1), side_hi.min(axis=1)
    # where the two sides ask for directions no line has (module docstring, the doubt), serve
    # the side nearer θ: that filler is whole, the other falls back as it did
    near = np.abs(np.clip(0.0, side_lo, side_hi)).argmin(axis=1)
    clash = (lo > hi) & (side_lo <= side_hi)[np.arange(n), near]
    lo[clash], hi[clash] = side_lo[clash, near[clash]], side_hi[clash, near[clash]]
    turn = np.where(lo <= hi, np.clip(0.0, lo, hi), 0.0)
    _pairs(loc, couple, lo, hi, turn)
    return turn


def _resolve(loc: _Local, li: np.ndarray, turn: np.ndarray) -> None:
    """Lines ``li`` again, in ``turn``: each nearest θ where it meets every partner as the
    partners' rays are now (free ones included); unchanged where no direction does."""
    rays = loc.rays(turn)
    lo, hi = np.full(len(li), -np.pi / 2), np.full(len(li), np.pi / 2)
    for k in (0, 1):
        has = np.flatnonzero(loc.side[li, k] >= 0)
        e, d0, apex, part, _, pray = _corner(loc, li[has], k, rays)
        a, b = _toward(loc.fm[e], d0, loc.fm[part], pray, loc.fb[apex], loc.centre[e])
        lo[has], hi[has] = np.maximum(lo[has], a), np.minimum(hi[has], b)
    ok = lo <= hi
    turn[li[ok]] = np.clip(0.0, lo[ok], hi[ok])


def _pairs(loc: _Local, couple, lo, hi, turn) -> None:
    """Lines coupled at a corner (both rays free), chosen together in ``turn``: the first of
    each pair (the lower index) over PAIR_SAMPLES candidates across its interval, the second
    nearest θ where it still meets the first; the pair nearest θ in all wins."""
    a = np.flatnonzero((couple[:, 0] > np.arange(len(couple))) & (lo <= hi))
    b = couple[a, 0]
    live = lo[b] <= hi[b]
    a, b = a[live], b[live]
    if not len(a):
        return
    k = couple[a, 1]
    e = loc.side[a, k]
    plus = loc.plus[a]
    d0a = np.where(plus, loc.d0p[e], loc.d0m[e])
    apex = np.where(plus, e, loc.prv[e])
    part = np.where(plus, loc.nxt[e], loc.prv[e])  # b's edge at this corner
    d0b = np.where(plus, loc.d0m[part], loc.d0p[part])
    corner = (loc.fb[apex], loc.centre[e])
    best, best_b, cost = _pair_search(
        turn, lo, hi, a, b, (loc.fm[e], d0a), (loc.fm[part], d0b), corner
    )
    if loc.mt.symmetric:
        # the lower index first is an order the group does not keep: a copy of the corner
        # may number its lines the other way round; the better of both orders is the same in
        # every copy (an exact tie, as at a corner on a mirror, still picks one)
        tb, ta, cost_b = _pair_search(
            turn, lo, hi, b, a, (loc.fm[part], d0b), (loc.fm[e], d0a), corner
        )
        other = cost_b < cost
        best[other], best_b[other] = ta[other], tb[other]
    turn[a], turn[b] = best, best_b


def _pair_search(turn, lo, hi, a, b, ray_a, ray_b, corner):
    """Line a over PAIR_SAMPLES candidates across its interval (and its turn now), line b then
    nearest θ where it meets a: (a's turns, b's turns, their cost |turn a| + |turn b|), the
    cost infinite where no candidate meets. ``ray_*``: (midpoints, θ directions) of the lines'
    edges at the corner; ``corner``: (corner points, filler centres)."""
    (ma, d0a), (mb, d0b) = ray_a, ray_b
    t = np.linspace(0.0, 1.0, PAIR_SAMPLES)
    cand = np.concatenate([turn[a][:, None], lo[a][:, None] + t * (hi[a] - lo[a])[:, None]], 1)
    best, best_cost = turn[a].copy(), np.full(len(a), np.inf)
    best_b = turn[b].copy()
    for j in range(cand.shape[1]):
        qa = d0a * np.exp(1j * cand[:, j])
        x, y = _toward(mb, d0b, ma, qa, *corner)
        x, y = np.maximum(x, lo[b]), np.minimum(y, hi[b])
        tb = np.clip(0.0, x, y)
        cost = np.abs(cand[:, j]) + np.abs(tb)
        win = (x <= y) & (cost < best_cost)
        best[win], best_b[win], best_cost[win] = cand[win, j], tb[win], cost[win]
    return best, best_b, best_cost


def _sound(loc: _Local) -> np.ndarray:
    """(fillers,) bool: every apex met and the motif sound (:func:`sound.sound_rows`)."""
    out = np.zeros(len(loc.fillers), bool)
    starts = np.cumsum(loc.sizes) - loc.sizes
    for n in np.unique(loc.sizes):
        fs = np.flatnonzero(loc.sizes == n)
        e = starts[fs][:, None] + np.arange(n)
        met = loc.met[e]
        out[fs] = met.all(axis=1) & sound_rows(
            loc.ft[e], loc.fb[loc.prv[e]], loc.apex[e], met, loc.fm[e], loc.fm[loc.nxt[e]]
        )
    return out
