"""The freeform decagonal design (engine/complex/decagonal.py): a bowtie in every grid cell, all
one way, gives 10-fold rosettes only, and each cell's hole the classical pattern's four
pentagons and barrel hexagon."""

import numpy as np
import pytest

from freeform.engine.complex.decagonal import decagonal
from freeform.engine.design.planar import build_structure
from freeform.engine.errors import ParameterError
from freeform.engine.pattern.patch import HEXAGON, PENTAGON
from freeform.engine.quality.regularity import deviation


@pytest.mark.parametrize("grid", [(4, 3), (7, 7)])
def test_every_interior_corner_has_degree_ten_and_every_gadget_vertex_four(grid):
    w, h = grid
    cx = decagonal(grid)
    topo = cx.topology
    assert topo.n_vertices == (w + 1) * (h + 1) + 2 * w * h
    assert len(cx.faces) == 6 * w * h
    assert cx.gadgets.bowtie.shape == (w * h, 2)
    ab = cx.gadgets.bowtie.ravel()
    assert (topo.degree[ab] == 4).all() and not topo.boundary[ab].any()
    corners = np.setdiff1d(np.arange(topo.n_vertices), ab)
    inner = corners[~topo.boundary[corners]]
    assert len(inner) == (w - 1) * (h - 1)
    assert (topo.degree[inner] == 10).all()


def test_every_rosette_is_ten_fold_with_the_pentagons_and_barrels_of_the_classical_tiling():
    w, h = 6, 5
    s = build_structure(decagonal((w, h)))
    p = s.patch
    kept = np.flatnonzero(s.kept)
    assert len(kept) > 0
    assert (p.sizes[p.cyclic_of_vertex[kept]] == 10).all()
    # every cell's hole is re-tiled: four pentagons and one barrel hexagon, no face pentagons
    assert (p.kind == HEXAGON).sum() == w * h
    assert (p.kind == PENTAGON).sum() == 4 * w * h


def test_the_middle_decagons_are_nearly_regular():
    # a finite piece is not periodic, but far from its boundary the packing is close to the
    # periodic one, whose decagons are regular up to the lattice's shear
    s = build_structure(decagonal((9, 9)))
    p = s.patch
    z = p.points(0.8)
    kept = np.flatnonzero(s.kept)
    centre = s.packing.centers[kept].mean(0)
    mid = kept[np.argmin(np.linalg.norm(s.packing.centers[kept] - centre, axis=1))]
    g = p.cyclic_of_vertex[mid]
    assert deviation(z[p.poly_ptr[g] : p.poly_ptr[g + 1]]) < 0.005


def test_a_grid_without_cells_is_refused():
    with pytest.raises(ParameterError, match="at least 1x1"):
        decagonal((0, 4))
