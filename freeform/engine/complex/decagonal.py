"""The freeform decagonal design (paper §6, its "freeform-classical" figure): a periodic
arrangement of bowtie gadgets whose finite piece gives a freeform version of the classical
pattern of regular decagons, pentagons and barrel hexagons (the paper's Fig. "hankins-method" a).

The arrangement is a square grid with a bowtie gadget (paper §5) in every cell, all of them
along the same diagonal. A cell with corners c, d, e, f counter-clockwise and its bowtie along
c–e has two inner vertices a, b at a third and two thirds of that diagonal, each joined to d
and f (faces acd, adb, bde, bef, abf, afc; the edge ab is the gadget). An interior corner of
the grid is the c of the cell to its upper right, the e of the cell to its lower left, and the
d or f of the other two. Its degree is 4 (the grid) + 1 + 1 (a of one cell, b of the other) +
2 + 2 (a and b of each of the other two cells) = 10, and the gadgets take 2 polygon vertices
from it where it is a c or an e and 3 where it is a d or an f (paper §5), so its rosette has
order 2·10 − 2 − 2 − 3 − 3 = 10: every rosette of the design is 10-fold. Each cell's hole
becomes the bowtie's four pentagons and its barrel hexagon, the three tiles of the classical
pattern: around every decagon eight pentagons and two hexagons, as there.

The packing of a finite piece is not periodic (its boundary bends it), so the decagons vary
continuously in size across the design: the paper's point about this figure.
"""

from __future__ import annotations

import numpy as np

from freeform.engine.complex.generators import along_z
from freeform.engine.complex.triangulation import Complex, Gadgets, make_complex
from freeform.engine.errors import ParameterError
from freeform.engine.records import frozen

#: every interior grid corner's rosette order (module docstring)
ORDER = 10


def decagonal(grid: tuple[int, int] = (8, 8)) -> Complex:
    """W×H grid cells, each a bowtie gadget along its lower-left to upper-right diagonal.

    (W+1)(H+1) grid corners (the rosettes) and 2WH gadget vertices; 6WH faces, WH bowties.
    Vertices and faces are numbered along the Z curve (``generators.morton``).
    """
    w, h = (int(x) for x in grid)
    if w < 1 or h < 1:
        raise ParameterError(f"--grid must be at least 1x1 cells (got {w}x{h})")
    pts, faces, bowties = _cells(w, h)
    pts, faces, new = along_z(pts, faces, max(w, h))
    gad = Gadgets(bowtie=frozen(new[bowties], np.int64))
    return make_complex(faces, pts, gadgets=gad, source=f"decagonal(grid={w}x{h})")


def _cells(w: int, h: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points (n, 2), faces (6WH, 3) and bowties (WH, 2) of every cell at once."""
    nx = w + 1
    corners = np.stack(np.meshgrid(np.arange(w + 1.0), np.arange(h + 1.0)), -1).reshape(-1, 2)
    j, i = (x.ravel() for x in np.mgrid[0:h, 0:w])
    c, d = j * nx + i, j * nx + i + 1  # lower left, lower right
    e, f = (j + 1) * nx + i + 1, (j + 1) * nx + i  # upper right, upper left
    first = len(corners)
    a = first + 2 * np.arange(w * h)
    b = a + 1
    pc, pe = corners[c], corners[e]
    inner = np.stack([pc + (pe - pc) / 3, pc + 2 * (pe - pc) / 3], 1).reshape(-1, 2)
    faces = np.stack(
        [
            np.stack(t, 1)
            for t in ((a, c, d), (a, d, b), (b, d, e), (b, e, f), (a, b, f), (a, f, c))
        ],
        1,
    ).reshape(-1, 3)
    return np.concatenate([corners, inner]), faces, np.stack([a, b], 1)
