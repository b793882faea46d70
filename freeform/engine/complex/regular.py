"""Patches of the regular hyperbolic tessellations {p, q} (p·q > 2(p + q)), with their regular
packing.

The tessellation. Regular p-gons, q at every vertex: the tile centred at 0 has its corners at
hyperbolic distance R from the centre, cosh R = cot(π/p) cot(π/q) (the right triangle centre,
edge midpoint, corner, with angles π/p at the centre and π/q at the corner), and half its edge
a/2 with cosh(a/2) = cos(π/p) / sin(π/q) (the leg opposite the angle π/p). The patch is grown
tile by tile: a tile's neighbour across an edge is its mirror image in the edge's geodesic,
``rings`` reflections deep.

The triangulation. For p = 3 the tiles are the triangles: the heptagonal complex
(``engine.complex.hyperbolic``, grown ring by ring: ``rings`` rings of vertices) for q = 7, every
interior vertex of degree q; its regular packing has no centres given and is laid out from its
radii. For p > 3 every tile is fanned from a new vertex at its centre, so that a corner has
degree 2q (its q tiles' centres and its q neighbours) and a centre degree p (``rings``: rings of
tiles).

The regular packing. Every circle of the triangulation has the radius its kind gives: at the
tiling's corners a/2 (two corners' circles touch at the edge's midpoint), at the tiles' centres
R − a/2. Every face is then the same triangle (angles 2π/p, π/q, π/q, or 2π/q at each corner of a
{3, q} triangle), so the angle sums are 2π inside, and every rosette of one kind is congruent to
every other, which the maximal packing (horocycles on the rim) is not. ``disk_radii`` carries these
radii with the complex, and ``vertices`` the exact hyperbolic centres (Poincaré points):
``engine.packing.disk`` draws that packing instead of solving the maximal one.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from freeform.engine.complex.hyperbolic import hyperbolic_triangulation
from freeform.engine.complex.triangulation import Complex, make_complex
from freeform.engine.errors import ParameterError

#: reflections of the tiling from the centre tile (the patch's rings of tiles)
MAX_TILE_RINGS = 12
#: the tiles a patch may hold
MAX_TILES = 20_000
#: two corners closer than this (Euclidean, in the disk) are one
SAME_POINT = 1e-9


def tiling_sizes(p: int, q: int) -> tuple[float, float]:
    """(R, a): the circumradius and the edge length of the regular hyperbolic p-gon with q at a
    vertex (module docstring)."""
    big_r = np.arccosh(1 / (np.tan(np.pi / p) * np.tan(np.pi / q)))
    a = 2 * np.arccosh(np.cos(np.pi / p) / np.sin(np.pi / q))
    return float(big_r), float(a)


def _reflect(p: complex, q: complex, z: np.ndarray) -> np.ndarray:
    """z mirrored in the geodesic through p and q: moved so that p is at 0 and q on the positive
    real axis, conjugated, moved back."""
    w = (z - p) / (1 - np.conj(p) * z)
    u = (q - p) / (1 - np.conj(p) * q)
    rot = u / abs(u)
    w = rot * np.conj(w / rot)
    return (w + p) / (1 + np.conj(p) * w)


def _check(p: int, q: int, rings: int) -> None:
    for name, v in (("p", p), ("q", q), ("rings", rings)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
            raise ParameterError(f"--{'tiling' if name != 'rings' else 'rings'} must be integers")
    if p < 3 or q < 3 or p * q <= 2 * (p + q):
        raise ParameterError(
            f"--tiling {p},{q}: a hyperbolic tessellation needs p, q ≥ 3 and p·q > 2(p + q)"
        )
    if not 1 <= rings <= MAX_TILE_RINGS:
        raise ParameterError(f"--rings must be between 1 and {MAX_TILE_RINGS} (got {rings})")


def _cell(z: complex) -> tuple[int, int]:
    """The grid cell of side SAME_POINT holding z (a tile centre already found lies in it or
    next to it)."""
    return int(np.floor(z.real / SAME_POINT)), int(np.floor(z.imag / SAME_POINT))


def _tiles(p: int, q: int, rings: int) -> tuple[np.ndarray, np.ndarray]:
    """(centres (T,) complex, corners (T, p) complex, counter-clockwise): the tiles within
    ``rings`` reflections of the centre tile."""
    big_r, _ = tiling_sizes(p, q)
    first = np.tanh(big_r / 2) * np.exp(2j * np.pi * np.arange(p) / p)
    centres, corners = [0j], [first]
    seen = {_cell(0j)}
    front = [0]
    for _ in range(rings - 1):
        new = []
        for t in front:
            c = corners[t]
            for i in range(p):
                img = _reflect(c[i], c[(i + 1) % p], np.r_[centres[t], c])
                z = img[0]
                x, y = _cell(z)
                if any((x + i, y + j) in seen for i in (-1, 0, 1) for j in (-1, 0, 1)):
                    continue
                seen.add((x, y))
                centres.append(z)
                corners.append(img[1:][::-1])  # mirrored corners run clockwise: reversed
                new.append(len(centres) - 1)
                if len(centres) > MAX_TILES:
                    raise ParameterError(
                        f"--tiling {p},{q} --rings {rings}: more than {MAX_TILES} tiles"
                    )
        front = new
    return np.array(centres), np.array(corners)


def regular_tessellation(p: int = 7, q: int = 3, rings: int = 3) -> Complex:
    """The triangulation of a patch of {p, q} (``rings`` rings of tiles) with its regular
    packing's hyperbolic centres (``vertices``, Poincaré points) and radii (``disk_radii``)."""
    _check(p, q, rings)
    big_r, a = tiling_sizes(p, q)
    if p == 3:  # the {3, q} triangulation grown ring by ring, all its circles of radius a/2
        cx = hyperbolic_triangulation(rings, q) if q >= 7 else None
        if cx is None:  # (q ≥ 7 is what p·q > 2(p + q) asks of p = 3)
            raise AssertionError("unreachable: {3, q} is hyperbolic only for q ≥ 7")
        source = f"regular({p},{q},{rings})"
        return dataclasses.replace(cx, source=source, disk_radii=np.full(cx.n_vertices, a / 2))
    centres, corners = _tiles(p, q, rings)
    flat = corners.ravel()
    tree = cKDTree(np.stack([flat.real, flat.imag], 1))
    # one id per distinct corner: the components of "within SAME_POINT" (q tiles share one)
    pairs = tree.query_pairs(SAME_POINT, output_type="ndarray").reshape(-1, 2)
    n = len(flat)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, vid = connected_components(graph, directed=False)
    first = np.full(vid.max() + 1, n)
    np.minimum.at(first, vid, np.arange(n))
    corner_id = vid.reshape(corners.shape)
    points = flat[first]
    nc = len(points)
    cid = nc + np.arange(len(centres))
    nxt = np.roll(corner_id, -1, axis=1)
    faces = np.stack([np.repeat(cid, p), corner_id.ravel(), nxt.ravel()], 1)
    pos = np.r_[points, centres]
    radii = np.r_[np.full(nc, a / 2), np.full(len(centres), big_r - a / 2)]
    cx = make_complex(
        np.asarray(faces, np.int64),
        np.stack([pos.real, pos.imag], 1),
        source=f"regular({p},{q},{rings})",
    )
    return dataclasses.replace(cx, disk_radii=radii)
