"""Motifs (paper §3, §4.4, DESIGN §5): wheel stars in cyclic polygons, PIC in the fillers.

Combinatorics first, coordinates second. :func:`build_motifs` decides, once, which polygons are
drawn, which segment joins which point, and collects every quantity that is linear in τ (edge
midpoints, chords, edge vectors) as rows of one sparse matrix over the patch's vertex instances.
:func:`evaluate` then computes every coordinate for a (τ, θ) in a few vectorised passes: the
linear quantities (one fused multiply-add for a global τ, a sparse product for per-circle τ),
the star points (a line-circle intersection per star point), the star crossings and the filler
apexes (a ray-ray intersection per filler corner). The passes run over chunks of whole polygons
so that their temporaries stay in cache: at 10^4 rosettes that halves the time.

Wheel star. For edge j of the n-gon P with midpoints m, the star point x_j is where the
perpendicular bisector of the chord m_{j-1} m_{j+1} meets the circle of radius α · r_in about the
circle centre, on m_j's side; segments x_j–m_{j-1} and x_j–m_{j+1}. r_in = τ r cos(π/n) (the
paper's r cos(π/2k) is for the unscaled circle). α is exact, not the paper's Eqn 2: in a regular
n-gon the line from m_{j+1} to x_j meets the edge at the contact angle θ iff

    cos θ = α cos(θ - 2π/n),   i.e.   α = cos θ / cos(θ - 2π/n)

(DESIGN §5; Eqn 2 gives 0.412 for n = 10, θ = 72°, where this gives 0.382 = PIC's second
intersection). Stars whose line misses the circle fall back to the foot of the perpendicular.

PIC fillers. Each filler edge has two rays from its midpoint, one leaning toward each end. Across
an edge shared with a cyclic polygon they continue the two star lines that meet at that
midpoint (so strands run straight through it); across any other edge they make angle θ with it.
The apex of a corner is where the ray of the edge ending there meets the ray of the edge starting
there. *Fallback*: if those rays do not meet ahead of both midpoints, meet outside the filler's
kernel, or would make the filler's motif cross itself (not star-shaped about the mean of its
midpoints), the apex is put at the centroid of the triangle (midpoint, corner, midpoint), which
lies inside a convex corner and inside its sector; such fillers are counted
(``broken_fillers``), and their strands bend at those midpoints instead of running straight.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix, csr_matrix

from .patch import CYCLIC, HEXAGON, Patch, evaluate_linear
from .records import frozen


@dataclass(frozen=True, eq=False)
class Motifs:
    """Combinatorial structure of the motifs; coordinates come from :func:`evaluate`.

    Star edges (S): edges of every cyclic polygon whose star is drawn or feeds a drawn filler.
    Filler edges (Q): edges of every drawn filler.
    The evaluated point table is [star midpoints m (S) | star points x (S) | star crossings y (S)
    | filler midpoints (Q) | filler apexes (Q)]; ``seg`` indexes it.

    star_poly (S,)      polygon of each star edge;  s_prev, s_next (S,): neighbours in it
    star_n (S,), star_r (S,), star_c (S,) complex, star_owner (S,): polygon size, circle
                        radius, centre and the circle whose τ scales it
    fill_poly (Q,)      polygon of each filler edge; f_next (Q,): next edge in the filler
    fill_twin_star (Q,) star edge across, or -1 (then the rays use θ)
    lin (L, N) sparse   rows: star m, star q (chord midpoint), star d (chord vector),
                        filler m, filler t (edge vector), filler corner (end vertex), and
                        the midpoints the perfect X's run through (XCross.rows)
    lin_extra (L, V)    the same rows' share of the patch's extra τ terms (gadget o points),
                        complex, applied to the per-circle τ; None without gadgets
    seg (K, 2)          drawn segments as index pairs into the point table
    seg_poly (K,)       the patch polygon each drawn segment lies in
    drawn_polys (D,)    patch polygons whose motif is drawn
    x                   the drawn bowtie hexagons and their perfect X's (:class:`XCross`)
    """

    patch: Patch
    star_poly: np.ndarray
    s_prev: np.ndarray
    s_next: np.ndarray
    star_n: np.ndarray
    star_r: np.ndarray
    star_c: np.ndarray
    star_owner: np.ndarray
    star_edge: np.ndarray  # patch edge of each star edge
    fill_poly: np.ndarray
    f_next: np.ndarray
    f_prev: np.ndarray
    fill_edge: np.ndarray  # patch edge of each filler edge
    fill_twin_star: np.ndarray
    fill_twin_fill: np.ndarray  # (Q,) drawn filler edge across, or -1
    lin: csr_matrix
    lin_inst: np.ndarray  # patch instances the linear rows use
    lin_extra: csr_matrix | None  # (L, V) complex: the rows' extra τ terms, or None
    seg: np.ndarray
    seg_poly: np.ndarray  # (K,) patch polygon each drawn segment lies in
    drawn_polys: np.ndarray
    drawn_star: np.ndarray  # (S,) bool: the star edge's segments are drawn
    fill_ptr: np.ndarray  # CSR over drawn fillers into filler edges
    kept: np.ndarray  # (V,) bool rosettes
    star_sizes: np.ndarray  # distinct polygon sizes among the stars
    star_size_index: np.ndarray  # (S,) index into star_sizes
    star_rcos: np.ndarray  # (S,) r cos(π/n): the inradius estimate at τ = 1
    fill_local: np.ndarray  # (Q,) index of the drawn filler each filler edge belongs to
    star_chunks: tuple  # StarChunk runs of whole star polygons
    fill_chunks: tuple  # FillChunk runs of whole fillers
    x: XCross  # the bowtie barrels (drawn hexagons) and which of them draw the perfect X

    @property
    def n_star(self) -> int:
        return len(self.star_poly)

    @property
    def n_fill(self) -> int:
        return len(self.fill_poly)

    # offsets of the blocks in the evaluated point table
    @property
    def off_x(self) -> int:
        return self.n_star

    @property
    def off_y(self) -> int:
        return 2 * self.n_star

    @property
    def off_fm(self) -> int:
        return 3 * self.n_star

    @property
    def off_fp(self) -> int:
        return 3 * self.n_star + self.n_fill


@dataclass(frozen=True, eq=False)
class MotifGeometry:
    """Coordinates of the motifs for one (τ, θ).

    points (T,) complex128  the point table (see :class:`Motifs`)
    seg_index (K, 2) int64  drawn segments as index pairs into ``points`` (fixed per structure:
                            a renderer uploads it once and only ``points`` per frame)
    apex_ok (Q,) bool       filler corners whose rays met inside the filler
    star_ok (S,) bool       star points found on the inner circle
    x_mismatch              bowtie barrels whose X-or-PIC choice (made when the structure was
                            built, fixed while τ and θ move, so the strands keep their
                            combinatorics) is not the one these τ, θ would make; a rebuild
                            at these parameters (Pipeline.set does it) brings it to 0
    """

    points: np.ndarray
    seg_index: np.ndarray
    apex_ok: np.ndarray
    star_ok: np.ndarray
    broken_fillers: int
    broken_stars: int
    x_mismatch: int = 0  # barrels where (τ, θ) call for the other of X and PIC (rebuild to get it)

    @functools.cached_property
    def segments(self) -> np.ndarray:
        """(K, 4) float64 drawn segments [x0, y0, x1, y1] (computed on first use)."""
        seg = self.points[self.seg_index]
        return np.stack([seg[:, 0].real, seg[:, 0].imag, seg[:, 1].real, seg[:, 1].imag], 1)


def alpha(theta: float, n: np.ndarray) -> np.ndarray:
    """Inner-circle ratio for the wheel star joining midpoints two apart (exact, DESIGN §5)."""
    return np.cos(theta) / np.cos(theta - 2 * np.pi / np.asarray(n, np.float64))


def build_motifs(patch: Patch, kept: np.ndarray, x_mask: np.ndarray | None = None) -> Motifs:
    """Decide what is drawn and index it: stars of kept circles, fillers touching them.

    ``x_mask`` (H,) bool, over the patch's hexagons in polygon order: the bowtie barrels whose
    motif is the perfect X (see :func:`x_overlap`; default none).
    """
    kind = patch.kind
    is_cyc = kind == CYCLIC
    cyc_kept = is_cyc & (patch.vertex >= 0) & kept[np.maximum(patch.vertex, 0)]
    tw = patch.twin
    tw_poly = np.where(tw >= 0, patch.poly_of[np.maximum(tw, 0)], -1)
    edge_touches_kept = (tw_poly >= 0) & cyc_kept[np.maximum(tw_poly, 0)]
    fill_drawn = ~is_cyc & (
        np.bincount(patch.poly_of, weights=edge_touches_kept, minlength=patch.n_polygons) > 0
    )
    # stars feeding drawn fillers' rays
    fe_all = fill_drawn[patch.poly_of]
    feed = np.zeros(patch.n_polygons, bool)
    t = tw_poly[fe_all]
    t = t[t >= 0]
    feed[t[is_cyc[t]]] = True
    star_polys = np.flatnonzero(cyc_kept | feed)
    fill_polys = np.flatnonzero(fill_drawn)

    sizes = patch.sizes
    star_edge = _edges_of(patch, star_polys)
    fill_edge = _edges_of(patch, fill_polys)
    S, Q = len(star_edge), len(fill_edge)
    star_index = np.full(len(patch.poly_of), -1, np.int64)
    star_index[star_edge] = np.arange(S)
    fill_index = np.full(len(patch.poly_of), -1, np.int64)
    fill_index[fill_edge] = np.arange(Q)

    s_next = star_index[patch.nxt[star_edge]]
    s_prev = star_index[patch.prv[star_edge]]
    f_next = fill_index[patch.nxt[fill_edge]]
    f_prev = fill_index[patch.prv[fill_edge]]
    sp = patch.poly_of[star_edge]
    fp = patch.poly_of[fill_edge]
    twin_e = tw[fill_edge]
    fill_twin_star = np.where(twin_e >= 0, star_index[np.maximum(twin_e, 0)], -1)
    fill_twin_fill = np.where(twin_e >= 0, fill_index[np.maximum(twin_e, 0)], -1)

    near, near_x, x_poly, x_edges = _x_barrels(patch, fill_index, x_mask)
    near_inst = patch.poly_ptr[near][:, None] + np.arange(6)
    lin, lin_inst, lin_extra = _linear_rows(
        patch, star_edge, fill_edge, x_edges.reshape(-1), near_inst.reshape(-1)
    )
    x_rows = 3 * S + 3 * Q + np.arange(x_edges.size).reshape(-1, 4)
    near_rows = 3 * S + 3 * Q + x_edges.size + np.arange(near_inst.size).reshape(-1, 6)

    drawn_star = cyc_kept[sp]
    se = np.flatnonzero(drawn_star)
    x = S + se
    star_seg = np.concatenate([np.stack([x, s_prev[se]], 1), np.stack([x, s_next[se]], 1)])
    fm = 3 * S + np.arange(Q)
    fpx = 3 * S + Q + np.arange(Q)
    fill_seg = np.concatenate([np.stack([fm, fpx], 1), np.stack([fpx, 3 * S + f_next], 1)])
    fsz = sizes[fill_polys]
    star_sizes, star_size_index = np.unique(sizes[sp], return_inverse=True)
    fill_local = np.repeat(np.arange(len(fill_polys)), fsz)
    xc = _x_cross(patch, fill_index, near, near_x, near_rows, x_poly, x_rows)
    return Motifs(
        patch=patch,
        star_poly=frozen(sp),
        s_prev=frozen(s_prev),
        s_next=frozen(s_next),
        star_n=frozen(sizes[sp]),
        star_r=frozen(patch.radius[sp]),
        star_c=frozen(patch.centre[sp]),
        star_owner=frozen(patch.vertex[sp]),
        star_edge=frozen(star_edge),
        fill_poly=frozen(fp),
        f_next=frozen(f_next),
        f_prev=frozen(f_prev),
        fill_edge=frozen(fill_edge),
        fill_twin_star=frozen(fill_twin_star),
        fill_twin_fill=frozen(fill_twin_fill),
        lin=lin,
        lin_inst=frozen(lin_inst),
        lin_extra=lin_extra,
        seg=frozen(np.concatenate([star_seg, fill_seg]).astype(np.int64)),
        seg_poly=frozen(np.concatenate([sp[se], sp[se], fp, fp]).astype(np.int64)),
        drawn_polys=frozen(np.concatenate([star_polys[cyc_kept[star_polys]], fill_polys])),
        drawn_star=frozen(drawn_star),
        fill_ptr=frozen(np.concatenate([[0], np.cumsum(fsz)])),
        kept=frozen(kept),
        star_sizes=frozen(star_sizes),
        star_size_index=frozen(star_size_index.reshape(-1)),
        star_rcos=frozen(patch.radius[sp] * np.cos(np.pi / sizes[sp])),
        fill_local=frozen(fill_local),
        star_chunks=_star_chunks(sizes[star_polys], s_next),
        fill_chunks=_fill_chunks(fsz, f_next, f_prev, fill_twin_star, s_next, s_prev, xc),
        x=xc,
    )


#: Edges per evaluation chunk: small enough that a chunk's temporaries stay in L2 cache.
CHUNK = 8192


@dataclass(frozen=True, eq=False)
class StarChunk:
    """Star edges lo:hi (whole polygons); nxt: each edge's next edge, local to the chunk."""

    lo: int
    hi: int
    nxt: np.ndarray


@dataclass(frozen=True, eq=False)
class FillChunk:
    """Filler edges lo:hi (whole fillers), with local indices for the per-frame pass.

    nxt, prv (n,): next / previous edge in the filler; theta (a,): edges whose rays use θ;
    star (b,): edges across from a star, twin/twin_next/twin_prev (b,): that star edge and its
    neighbours (global star-edge indices); kernel: rows of the other edges of each apex's filler.
    """

    lo: int
    hi: int
    nxt: np.ndarray
    prv: np.ndarray
    theta: np.ndarray
    star: np.ndarray
    twin: np.ndarray
    twin_next: np.ndarray
    twin_prev: np.ndarray
    kernel: tuple
    starts: np.ndarray  # first edge of each filler in the chunk (local)
    owner: np.ndarray  # (n,) filler of each edge (local)
    inv_size: np.ndarray  # 1 / edges of each filler
    uniform: int  # the fillers' common size (all pentagons, say), or 0 for a mix
    xr_plus: np.ndarray  # (r,) local edges whose toward-end ray follows an X line
    xr_plus_h: np.ndarray  # (r,) the X (index into XCross.h) and
    xr_plus_away: np.ndarray  # (r,) bool: the ray runs away from the crossing (the pentagon)
    xr_minus: np.ndarray  # the same for toward-start rays
    xr_minus_h: np.ndarray
    xr_minus_away: np.ndarray
    xa: np.ndarray  # local edges whose apex is an X's crossing, and
    xa_h: np.ndarray  # which X
    xb_o: np.ndarray  # (b,) local edges 5 and 2 (apexes near o, o') of barrels drawn with PIC
    xb_p: np.ndarray


def _runs(sizes: np.ndarray):
    """Split consecutive polygons of the given sizes into runs of about CHUNK edges."""
    ends = np.cumsum(sizes)
    out, lo = [], 0
    while lo < (ends[-1] if len(ends) else 0):
        k = int(np.searchsorted(ends, lo + CHUNK, side="right"))
        hi = int(ends[max(k - 1, 0)]) if k > 0 else int(ends[0])
        hi = max(hi, int(ends[np.searchsorted(ends, lo, side="right")]))
        out.append((lo, hi))
        lo = hi
    return out


def _star_chunks(sizes, s_next) -> tuple:
    return tuple(StarChunk(lo, hi, frozen(s_next[lo:hi] - lo)) for lo, hi in _runs(sizes))


def _fill_chunks(fsz, f_next, f_prev, twin_star, s_next, s_prev, xc) -> tuple:
    chunks = []
    # X rays: the hexagon's rays toward o and o' point at the crossing; across those edges the
    # pentagons' rays continue the X's lines away from it
    # (mid and twin columns are edges 0, 3, 5, 2: toward o is the end of edge 5 and the start
    # of edge 0, toward o' the end of edge 2 and the start of edge 3. A line straight through
    # a midpoint that leans toward the edge's end on one side leans toward the other end on
    # the other side, which is the end of the twin edge: plus rays continue as plus rays)
    plus_e = np.concatenate([xc.own[:, 2], xc.own[:, 3], xc.twin[:, 2], xc.twin[:, 3]])
    minus_e = np.concatenate([xc.own[:, 0], xc.own[:, 1], xc.twin[:, 0], xc.twin[:, 1]])
    hh = np.arange(len(xc.poly))
    plus_h, minus_h = np.tile(hh, 4), np.tile(hh, 4)
    away = np.repeat([False, False, True, True], len(hh))
    keep_p, keep_m = plus_e >= 0, minus_e >= 0
    plus_e, plus_h, plus_away = plus_e[keep_p], plus_h[keep_p], away[keep_p]
    minus_e, minus_h, minus_away = minus_e[keep_m], minus_h[keep_m], away[keep_m]
    xa_e = np.concatenate([xc.own[:, 2], xc.own[:, 3]])  # apexes at o (edge 5), o' (edge 2)
    xa_h = np.tile(hh, 2)
    xa_h, xa_e = xa_h[xa_e >= 0], xa_e[xa_e >= 0]
    pic = xc.drawn_edges[~xc.drawn_x]
    pic_o, pic_p = pic[:, 5], pic[:, 2]  # a barrel's edges lie in one chunk (whole fillers)
    for lo, hi in _runs(fsz):
        nxt, prv = f_next[lo:hi] - lo, f_prev[lo:hi] - lo
        tw = twin_star[lo:hi]
        star = np.flatnonzero(tw >= 0)
        size = np.repeat(fsz, fsz)[lo:hi]
        rows, cur, own = [], nxt[nxt], np.arange(hi - lo)
        for k in range(2, int(size.max())):  # the edges of each apex's filler but its own two
            rows.append(frozen(np.where(k < size, cur, own)))
            cur = nxt[cur]
        ends = np.cumsum(fsz)
        sizes = fsz[(ends > lo) & (ends <= hi)]
        starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
        chunks.append(
            FillChunk(
                lo=lo,
                hi=hi,
                nxt=frozen(nxt),
                prv=frozen(prv),
                theta=frozen(np.flatnonzero(tw < 0)),
                star=frozen(star),
                twin=frozen(tw[star]),
                twin_next=frozen(s_next[tw[star]]),
                twin_prev=frozen(s_prev[tw[star]]),
                kernel=tuple(rows),
                starts=frozen(starts),
                owner=frozen(np.repeat(np.arange(len(sizes)), sizes)),
                inv_size=frozen(1.0 / sizes),
                uniform=int(sizes[0]) if len(sizes) and (sizes == sizes[0]).all() else 0,
                **_x_local(lo, hi, plus_e, plus_h, plus_away, minus_e, minus_h, minus_away),
                xa=frozen(xa_e[(xa_e >= lo) & (xa_e < hi)] - lo),
                xa_h=frozen(xa_h[(xa_e >= lo) & (xa_e < hi)]),
                xb_o=frozen(pic_o[(pic_o >= lo) & (pic_o < hi)] - lo),
                xb_p=frozen(pic_p[(pic_o >= lo) & (pic_o < hi)] - lo),
            )
        )
    return tuple(chunks)


def _x_local(lo, hi, plus_e, plus_h, plus_away, minus_e, minus_h, minus_away) -> dict:
    a = (plus_e >= lo) & (plus_e < hi)
    b = (minus_e >= lo) & (minus_e < hi)
    return dict(
        xr_plus=frozen(plus_e[a] - lo),
        xr_plus_h=frozen(plus_h[a]),
        xr_plus_away=frozen(plus_away[a]),
        xr_minus=frozen(minus_e[b] - lo),
        xr_minus_h=frozen(minus_h[b]),
        xr_minus_away=frozen(minus_away[b]),
    )


# ----------------------------------------------------------------------------- the perfect X


@dataclass(frozen=True, eq=False)
class XCross:
    """The bowtie barrels among the drawn fillers, and the perfect X of the thin ones.

    A barrel is o, j, j', o', ℓ', ℓ (patch order, DESIGN §7); its edges 0..5 are o→j, j→j'
    (on D), j'→o', o'→ℓ', ℓ'→ℓ (on F), ℓ→o. PIC puts an apex near o (where the rays of edges 5
    and 0 toward o meet) and one near o' (edges 2, 3). When the barrel is thin those two V's
    run past each other and the motif overlaps itself in the middle (paper §5, the inset).
    The fix draws the perfect X instead: straight lines m0–m3 and m5–m2 through the crossing
    c = m0m3 ∩ m5m2, the two V's' segments now ending at c (the segment list is the same,
    with both apexes moved onto c; the strands cross there instead of turning). The rays of
    edges 0, 5, 2, 3 toward o and o' then leave at new contact angles, and the pentagon across
    each of those edges continues the X line through the shared midpoint (its ray there runs
    away from c, leaning toward the other end of the edge).

    drawn_poly (A,) the drawn barrels; drawn_edges (A, 6) their filler edges; drawn_x (A,)
                    whether each draws the X (the choice the structure was built with)
    near_poly (R,)  the barrels that matter: drawn, or bordering a drawn pentagon (whose rays
                    follow the barrel's X lines where it has them, as fillers follow stars);
                    near_rows (R, 6) the linear rows of their vertices, near_x (R,) their X
    poly (H,)       the barrels among those that have the X
    rows (H, 4)     the linear rows (see Motifs.lin) of the midpoints of its edges 0, 3, 5, 2:
                    c = line(m_0, m_3) ∩ line(m_5, m_2)
    own (H, 4)      its filler edges 0, 3, 5, 2 (-1 where the barrel is not drawn)
    twin (H, 4)     the drawn pentagon edges across edges 0, 3, 5, 2 (-1 if not drawn)
    """

    drawn_poly: np.ndarray
    drawn_edges: np.ndarray
    drawn_x: np.ndarray
    near_poly: np.ndarray
    near_rows: np.ndarray
    near_x: np.ndarray
    poly: np.ndarray
    rows: np.ndarray
    own: np.ndarray
    twin: np.ndarray


def _x_barrels(patch: Patch, fill_index, x_mask):
    """The barrels that matter (XCross.near_poly), their X choices, and the X ones' patch
    edges 0, 3, 5, 2."""
    hexes = np.flatnonzero(patch.kind == HEXAGON)
    mask = np.zeros(len(hexes), bool) if x_mask is None else np.asarray(x_mask, bool)
    if mask.shape != hexes.shape:
        raise ValueError(f"x_mask has shape {mask.shape}, the patch has {len(hexes)} hexagons")
    e = patch.poly_ptr[hexes][:, None] + np.arange(6)
    tw = patch.twin[e]
    across = (tw >= 0) & (fill_index[np.maximum(tw, 0)] >= 0)
    near = (fill_index[e] >= 0).any(axis=1) | across.any(axis=1)
    x_poly = hexes[near & mask]
    return hexes[near], mask[near], x_poly, patch.poly_ptr[x_poly][:, None] + np.array([0, 3, 5, 2])


def _x_cross(patch: Patch, fill_index, near, near_x, near_rows, x_poly, x_rows) -> XCross:
    hexes = np.flatnonzero(patch.kind == HEXAGON)
    edges = fill_index[patch.poly_ptr[hexes][:, None] + np.arange(6)]
    drawn = (edges >= 0).all(axis=1)
    xe = patch.poly_ptr[x_poly][:, None] + np.array([0, 3, 5, 2])
    own = fill_index[xe].reshape(-1, 4)
    twin = np.where(patch.twin[xe] >= 0, fill_index[np.maximum(patch.twin[xe], 0)], -1)
    return XCross(
        drawn_poly=frozen(hexes[drawn], np.int64),
        drawn_edges=frozen(edges[drawn].reshape(-1, 6), np.int64),
        drawn_x=frozen(np.isin(hexes[drawn], x_poly)),
        near_poly=frozen(near, np.int64),
        near_rows=frozen(np.asarray(near_rows, np.int64).reshape(-1, 6)),
        near_x=frozen(near_x, bool),
        poly=frozen(x_poly, np.int64),
        rows=frozen(np.asarray(x_rows, np.int64).reshape(-1, 4)),
        own=frozen(own, np.int64),
        twin=frozen(twin.reshape(-1, 4), np.int64),
    )


def x_overlap(q: np.ndarray, theta: float) -> np.ndarray:
    """Whether PIC would make each barrel's motif overlap itself: (H,) bool.

    q : (H, 6) complex, the barrels' vertices o, j, j', o', ℓ', ℓ (counter-clockwise).
    PIC's apex near o is where the rays of edges 5 and 0 toward o meet (both at θ: those edges
    border pentagons), the one near o' likewise from edges 2 and 3. The motif overlaps itself
    when either ray pair fails to meet ahead of its midpoints or meets outside the barrel, or
    when the V at o (m5 → apex → m0) and the V at o' (m2 → apex → m3) touch or cross. Exactly
    when they meet at one point the V's are the perfect X (in a centrally symmetric barrel), so
    the X takes over where PIC leaves off.
    """
    q = np.asarray(q, np.complex128).reshape(-1, 6)
    m = (q + np.roll(q, -1, 1)) / 2
    t = np.roll(q, -1, 1) - q
    rot = np.exp(1j * theta)

    def meet(i, j):  # apex at the corner between edge i and the next edge j
        da, db = t[:, i] * rot, -t[:, j] * np.conj(rot)
        rel = m[:, j] - m[:, i]
        with np.errstate(divide="ignore", invalid="ignore"):
            den = _cross(da, db)
            sa, sb = _cross(rel, db) / den, _cross(rel, da) / den
        p = m[:, i] + sa * da
        ok = (sa > 0) & (sb > 0)
        for k in range(6):  # inside every edge line (the barrel is convex)
            ok &= _cross(t[:, k], p - q[:, k]) > 0
        return p, ok

    po, ok_o = meet(5, 0)
    pp, ok_p = meet(2, 3)
    return ~(ok_o & ok_p) | _vs_meet(m[:, 5], po, m[:, 0], m[:, 2], pp, m[:, 3])


def _vs_meet(a0, a1, a2, b0, b1, b2) -> np.ndarray:
    """Whether the polylines a0 a1 a2 and b0 b1 b2 (two V's) touch or cross, elementwise."""
    out = np.zeros(np.shape(a0), bool)
    for p, q in ((a0, a1), (a1, a2)):
        for r, t in ((b0, b1), (b1, b2)):
            out |= _segments_meet(p, q, r, t)
    return out


def _segments_meet(a, b, c, d) -> np.ndarray:
    """Closed segments ab and cd intersect (touching counts), elementwise."""
    d1, d2 = _cross(d - c, a - c), _cross(d - c, b - c)
    d3, d4 = _cross(b - a, c - a), _cross(b - a, d - a)
    return (d1 * d2 <= 0) & (d3 * d4 <= 0)


def x_crossings(mid_points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Crossing c of every X from its midpoints (H, 4) m0, m3, m5, m2, and whether c lies
    strictly inside both segments m0m3 and m5m2 (the X is proper). ((H,) complex, (H,) bool)"""
    m0, m3, m5, m2 = mid_points.T
    d1, d2 = m3 - m0, m2 - m5
    with np.errstate(divide="ignore", invalid="ignore"):
        den = _cross(d1, d2)
        s = _cross(m5 - m0, d2) / den
        u = _cross(m5 - m0, d1) / den
    c = m0 + s * d1
    return c, (s > 0) & (s < 1) & (u > 0) & (u < 1)


def _edges_of(patch: Patch, polys: np.ndarray) -> np.ndarray:
    starts = patch.poly_ptr[polys]
    n = patch.sizes[polys]
    offs = np.repeat(np.cumsum(n) - n, n)
    return np.arange(int(n.sum())) - offs + np.repeat(starts, n)


def _linear_rows(patch: Patch, star_edge, fill_edge, x_edge=None, x_vertex=None):
    """Sparse rows over patch instances for every quantity linear in τ.

    Star edge e (from a to b): m = (a+b)/2; q = (m_prev + m_next)/2; d = m_next - m_prev.
    Filler edge e: m = (a+b)/2; t = b - a; corner = b. Then the midpoints of ``x_edge`` (patch
    edges of the perfect X's, XCross.rows) and the instances ``x_vertex`` (XCross.near_rows).
    """
    nxt, prv = patch.nxt, patch.prv
    rows, cols, vals = [], [], []

    def add(row0, inst_list, weights):
        n = len(inst_list[0])
        for inst, w in zip(inst_list, weights, strict=True):
            rows.append(row0 + np.arange(n))
            cols.append(inst)
            vals.append(np.full(n, w, np.float64))

    S, Q = len(star_edge), len(fill_edge)
    a, b = star_edge, nxt[star_edge]
    pa, pb = prv[star_edge], star_edge  # previous edge: prv(a) → a
    na, nb = nxt[star_edge], nxt[nxt[star_edge]]  # next edge: b → nxt(b)
    add(0, [a, b], [0.5, 0.5])
    add(S, [pa, pb, na, nb], [0.25, 0.25, 0.25, 0.25])
    add(2 * S, [na, nb, pa, pb], [0.5, 0.5, -0.5, -0.5])
    fa, fb = fill_edge, nxt[fill_edge]
    add(3 * S, [fa, fb], [0.5, 0.5])
    add(3 * S + Q, [fa, fb], [-1.0, 1.0])
    add(3 * S + 2 * Q, [fb], [1.0])
    xe = np.zeros(0, np.int64) if x_edge is None else np.asarray(x_edge, np.int64)
    add(3 * S + 3 * Q, [xe, nxt[xe]], [0.5, 0.5])
    xv = np.zeros(0, np.int64) if x_vertex is None else np.asarray(x_vertex, np.int64)
    add(3 * S + 3 * Q + len(xe), [xv], [1.0])
    r = np.concatenate(rows)
    c = np.concatenate(cols)
    v = np.concatenate(vals)
    used, cinv = np.unique(c, return_inverse=True)
    shape = (3 * S + 3 * Q + len(xe) + len(xv), len(used))
    m = coo_matrix((v, (r, cinv)), shape=shape).tocsr()
    m.sum_duplicates()
    # the patch's extra τ terms (a gadget's o is a mean over several circles): as a matrix
    # from the per-circle τ straight to the rows
    nv = len(patch.cyclic_of_vertex)
    pos = np.searchsorted(used, patch.extra_inst)
    hit = (pos < len(used)) & (used[np.minimum(pos, len(used) - 1)] == patch.extra_inst)
    ext = coo_matrix(
        (patch.extra_spoke[hit], (pos[hit], patch.extra_owner[hit])), shape=(len(used), nv)
    ).tocsr()
    extra = (m.astype(np.complex128) @ ext).tocsr() if ext.nnz else None
    return m, used, extra


# ----------------------------------------------------------------------------- evaluation


@dataclass(frozen=True, eq=False)
class LinearCache:
    """For a global τ the linear quantities are A + τ B: precompute A and B once."""

    a: np.ndarray
    b: np.ndarray


def linear_cache(mt: Motifs) -> LinearCache:
    p = mt.patch
    inst = mt.lin_inst
    a = mt.lin @ p.anchor[inst]
    b = mt.lin @ np.where(p.owner[inst] >= 0, p.spoke[inst], 0)
    if mt.lin_extra is not None:
        b = b + mt.lin_extra @ np.ones(mt.lin_extra.shape[1])
    return LinearCache(a=frozen(a), b=frozen(b))


def linear_values(mt: Motifs, tau, cache: LinearCache | None = None) -> np.ndarray:
    """Every linear row for τ (scalar or per-circle): (3S + 3Q,) complex."""
    if np.ndim(tau) == 0 and cache is not None:
        return cache.a + tau * cache.b
    p = mt.patch
    inst = mt.lin_inst
    out = mt.lin @ evaluate_linear(p.anchor[inst], p.spoke[inst], p.owner[inst], tau)
    if mt.lin_extra is not None:
        t = np.full(mt.lin_extra.shape[1], float(tau)) if np.ndim(tau) == 0 else tau
        out = out + mt.lin_extra @ np.asarray(t, np.float64)
    return out


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return (np.conj(a) * b).imag


def evaluate(mt: Motifs, tau, theta: float, cache: LinearCache | None = None) -> MotifGeometry:
    """All motif coordinates for τ (scalar or per-circle (V,)) and θ (radians).

    This is the per-frame path: a few dozen array operations per chunk of polygons.
    """
    S, Q = mt.n_star, mt.n_fill
    per_circle = np.ndim(tau) != 0
    pts = np.empty(3 * S + 2 * Q, np.complex128)
    if per_circle or cache is None:
        lv = linear_values(mt, tau, cache)
        rows = lambda a, b: lv[a:b]  # noqa: E731
        rows_into = lambda a, b, out: np.copyto(out, lv[a:b])  # noqa: E731
    else:
        rows = lambda a, b: cache.a[a:b] + tau * cache.b[a:b]  # noqa: E731

        def rows_into(a, b, out):  # straight into the point table: no temporary, no copy
            np.multiply(cache.b[a:b], tau, out=out)
            out += cache.a[a:b]

    star_ok = np.empty(S, bool)
    apex_ok = np.empty(Q, bool)
    ratio = alpha(theta, mt.star_sizes)[mt.star_size_index] * mt.star_rcos
    if per_circle:
        ratio = ratio * np.asarray(tau)[mt.star_owner]
    else:
        ratio = ratio * tau
    for c in mt.star_chunks:
        lo, hi = c.lo, c.hi
        sm = pts[lo:hi]
        rows_into(lo, hi, sm)
        x, y, star_ok[lo:hi] = _star(
            c,
            sm,
            rows(S + lo, S + hi),
            rows(2 * S + lo, 2 * S + hi),
            mt.star_c[lo:hi],
            ratio[lo:hi],
        )
        pts[S + lo : S + hi], pts[2 * S + lo : 2 * S + hi] = x, y
    sm_all, x_all = pts[:S], pts[S : 2 * S]
    rot = np.exp(1j * theta)
    base = 3 * S
    xc = mt.x
    if per_circle or cache is None:
        pick = lambda i: lv[i]  # noqa: E731
    else:
        pick = lambda i: cache.a[i] + tau * cache.b[i]  # noqa: E731
    # the barrels' crossings first: a pentagon's ray may need an X from another chunk
    cx_, x_ok = x_crossings(pick(xc.rows)) if len(xc.poly) else (None, None)
    for c in mt.fill_chunks:
        lo, hi = c.lo, c.hi
        fm = pts[base + lo : base + hi]
        rows_into(base + lo, base + hi, fm)
        ft = rows(base + Q + lo, base + Q + hi)
        corner = functools.partial(rows, base + 2 * Q + lo, base + 2 * Q + hi)
        apex, apex_ok[lo:hi] = _apex(c, fm, ft, corner, sm_all, x_all, rot, cx_, x_ok)
        pts[base + Q + lo : base + Q + hi] = apex
    bad = ~apex_ok
    mismatch = 0
    if len(xc.near_poly):  # barrels whose X/PIC choice these parameters would make differently
        mismatch = int((x_overlap(pick(xc.near_rows), theta) != xc.near_x).sum())
    return MotifGeometry(
        points=pts,
        seg_index=mt.seg,
        apex_ok=apex_ok,
        star_ok=star_ok,
        broken_fillers=int(len(np.unique(mt.fill_local[bad]))) if bad.any() else 0,
        broken_stars=int(len(np.unique(mt.star_poly[~star_ok & mt.drawn_star]))),
        x_mismatch=mismatch,
    )


def _per_filler_any(c: FillChunk, flags: np.ndarray) -> np.ndarray:
    """(fillers,) any of each filler's edge flags (a reshape when the sizes agree)."""
    if c.uniform:
        return flags.reshape(-1, c.uniform).any(axis=1)
    return np.add.reduceat(flags.astype(np.int8), c.starts) > 0


def _per_filler_mean(c: FillChunk, z: np.ndarray) -> np.ndarray:
    """(edges,) the mean over each edge's filler, repeated per edge."""
    if c.uniform:
        return np.repeat(z.reshape(-1, c.uniform).mean(axis=1), c.uniform)
    return (np.add.reduceat(z, c.starts) * c.inv_size)[c.owner]


def _per_edge(c: FillChunk, per_filler: np.ndarray) -> np.ndarray:
    return np.repeat(per_filler, c.uniform) if c.uniform else per_filler[c.owner]


def _star(c: StarChunk, sm, sq, sd, centre, rho):
    """Star points x (on the inner circle, over each midpoint) and star crossings y."""
    w = sd * (-1j / np.abs(sd))  # outward normal of the chord (polygon counter-clockwise)
    qc = sq - centre
    b = (np.conj(qc) * w).real
    disc = b * b - (qc.real**2 + qc.imag**2) + rho * rho
    ok = disc >= 0
    x = sq + (np.sqrt(np.maximum(disc, 0.0)) - b) * w
    # crossing of x_e → m_next(e) with x_next(e) → m_e
    xn = x[c.nxt]
    d1 = sm[c.nxt] - x
    d2 = sm - xn
    y = x + (_cross(xn - x, d2) / _cross(d1, d2)) * d1
    return x, y, ok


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
    dplus = np.empty_like(fm)
    dminus = np.empty_like(fm)
    t = ft[c.theta]
    dplus[c.theta] = t * rot
    dminus[c.theta] = t * -np.conj(rot)
    # continue the star lines through the shared midpoint: the star's segment toward its edge's
    # end pairs with our ray toward our edge's end (the edge runs the other way over there)
    m = sm[c.twin]
    dplus[c.star] = m - x[c.twin_next]
    dminus[c.star] = m - x[c.twin_prev]
    if len(c.xr_plus):
        v = cx_[c.xr_plus_h] - fm[c.xr_plus]
        dplus[c.xr_plus] = np.where(c.xr_plus_away, -v, v)
    if len(c.xr_minus):
        v = cx_[c.xr_minus_h] - fm[c.xr_minus]
        dminus[c.xr_minus] = np.where(c.xr_minus_away, -v, v)
    m2, d2 = fm[c.nxt], dminus[c.nxt]
    den = _cross(dplus, d2)
    rel = m2 - fm
    with np.errstate(divide="ignore", invalid="ignore"):
        s = _cross(rel, d2) / den
        u = _cross(rel, dplus) / den
    apex = fm + s * dplus
    ok = (s > 0) & (u > 0)  # false for nan (parallel rays) too
    # Containment. Ahead of both rays, the apex is inside the lines of its own two edges. In a
    # convex filler that is enough once the apex is also in the sector of its two midpoints
    # seen from a point inside (the star-shaped test below, with its centre checked to be
    # inside the midpoints' polygon): within that sector the boundary is those two edges. A
    # non-convex filler (rare; tested every frame) is held to every other edge line as well:
    # inside them all the apex is in the kernel, visible from the whole boundary.
    turn = _cross(ft, ft[c.nxt])
    concave = _per_filler_any(c, turn <= 0)
    if concave.any():
        rows = np.flatnonzero(concave[c.owner])
        fb = corner()
        k_line = _cross(ft, fb[c.prv])  # edge j's line: cross(t_j, p) > k_j on the inner side
        for j in c.kernel:
            jr = j[rows]
            ok[rows] &= _cross(ft[jr], apex[rows]) > k_line[jr]
    if len(c.xa):  # the X's crossing, exactly (both of the barrel's apexes share it)
        apex[c.xa] = cx_[c.xa_h]
        ok[c.xa] = True
    # No self-crossing: the motif m_0 p_0 m_1 p_1 ... must be star-shaped about the mean of its
    # apexes, each apex inside the angular sector of its two midpoints. Then no two of the
    # filler's segments can cross (irregular fillers and large θ otherwise let a ray pass its
    # partner's neighbour first). The ear fallback lies in its sector, so replacing a corner
    # keeps the others valid.
    raw, ear = apex, None
    if not ok.all():
        ear = (fm + m2 + corner()) * (1.0 / 3.0)
        apex = np.where(ok, apex, ear)
    centre = _per_filler_mean(c, apex)
    pa, pm, pn = apex - centre, fm - centre, m2 - centre
    if len(c.xb_o):
        # A barrel drawn with PIC: its apexes near o and o' approach the middle as it thins,
        # where the sector rule would reject them before anything overlaps; they are judged
        # instead by the rule that chooses the X (x_overlap): both must be sound and their V's
        # apart
        o_, p_ = c.xb_o, c.xb_p
        sound = ok[o_] & ok[p_]
        sound &= ~_vs_meet(fm[o_], raw[o_], m2[o_], fm[p_], raw[p_], m2[p_])
    outside = _per_filler_any(c, _cross(pm, pn) <= 0)  # the centre is outside the midpoints
    ok &= (_cross(pm, pa) > 0) & (_cross(pa, pn) > 0) & ~_per_edge(c, outside)
    if len(c.xb_o):
        ok[o_] = ok[p_] = sound
    if ok.all():
        out = apex
    else:
        if ear is None:
            ear = (fm + m2 + corner()) * (1.0 / 3.0)
        out = np.where(ok, apex, ear)
    if len(c.xa):
        # not judged by the sector rule: the crossing sits in the barrel's middle, often at the
        # mean of its apexes; it is sound when it lies inside both of its lines' segments
        out[c.xa] = cx_[c.xa_h]
        ok[c.xa] = x_ok[c.xa_h]
    return out, ok
