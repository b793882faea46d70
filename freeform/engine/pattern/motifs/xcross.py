"""The perfect X (paper §5): bowtie barrels, which of them draw the X, its crossing."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from freeform.engine.geometry import cross
from freeform.engine.pattern.patch import HEXAGON, Patch
from freeform.engine.records import frozen


@dataclass(frozen=True, eq=False)
class XCross:
    """The bowtie barrels among the drawn fillers, and the perfect X of the thin ones.

    A barrel is o, j, j', o', ℓ', ℓ (patch order, paper §5); its edges 0..5 are o→j, j→j'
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


def x_barrels(patch: Patch, fill_index, x_mask):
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


def build_xcross(patch: Patch, fill_index, near, near_x, near_rows, x_poly, x_rows) -> XCross:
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
            den = cross(da, db)
            sa, sb = cross(rel, db) / den, cross(rel, da) / den
        p = m[:, i] + sa * da
        ok = (sa > 0) & (sb > 0)
        for k in range(6):  # inside every edge line (the barrel is convex)
            ok &= cross(t[:, k], p - q[:, k]) > 0
        return p, ok

    po, ok_o = meet(5, 0)
    pp, ok_p = meet(2, 3)
    return ~(ok_o & ok_p) | vs_meet(m[:, 5], po, m[:, 0], m[:, 2], pp, m[:, 3])


def vs_meet(a0, a1, a2, b0, b1, b2) -> np.ndarray:
    """Whether the polylines a0 a1 a2 and b0 b1 b2 (two V's) touch or cross, elementwise."""
    out = np.zeros(np.shape(a0), bool)
    for p, q in ((a0, a1), (a1, a2)):
        for r, t in ((b0, b1), (b1, b2)):
            out |= segments_meet(p, q, r, t)
    return out


def segments_meet(a, b, c, d) -> np.ndarray:
    """Closed segments ab and cd intersect (touching counts), elementwise."""
    d1, d2 = cross(d - c, a - c), cross(d - c, b - c)
    d3, d4 = cross(b - a, c - a), cross(b - a, d - a)
    return (d1 * d2 <= 0) & (d3 * d4 <= 0)


def x_crossings(mid_points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Crossing c of every X from its midpoints (H, 4) m0, m3, m5, m2, and whether c lies
    strictly inside both segments m0m3 and m5m2 (the X is proper). ((H,) complex, (H,) bool)"""
    m0, m3, m5, m2 = mid_points.T
    d1, d2 = m3 - m0, m2 - m5
    with np.errstate(divide="ignore", invalid="ignore"):
        den = cross(d1, d2)
        s = cross(m5 - m0, d2) / den
        u = cross(m5 - m0, d1) / den
    c = m0 + s * d1
    return c, (s > 0) & (s < 1) & (u > 0) & (u < 1)
