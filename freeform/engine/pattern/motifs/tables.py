"""The motif records: combinatorics fixed per structure, coordinates per (τ, θ)."""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy.sparse import csr_matrix

from freeform.engine.pattern.patch import Patch

if TYPE_CHECKING:
    from freeform.engine.pattern.motifs.xcross import XCross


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
    #: the complex has a rosette symmetry (engine/complex/symmetry.py): choices between lines
    #: are then made in an order its copies share (motifs/turn.py)
    symmetric: bool = False

    @functools.cached_property
    def turnable(self) -> np.ndarray:
        """(Q,) bool: filler edges whose rays use θ and whose lines may turn so that rays
        meet (:mod:`freeform.engine.pattern.motifs.turn`): not beside a perfect X's barrel, or
        a pentagon following an X line, on either side."""
        xf = np.zeros(len(self.fill_ptr) - 1, bool)
        for e in (self.x.drawn_edges.ravel(), self.x.own.ravel(), self.x.twin.ravel()):
            xf[self.fill_local[e[e >= 0]]] = True
        twf = self.fill_twin_fill
        across = np.where(twf >= 0, xf[self.fill_local[np.maximum(twf, 0)]], False)
        return (self.fill_twin_star < 0) & ~xf[self.fill_local] & ~across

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
                            at these parameters (Model.set does it) brings it to 0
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
