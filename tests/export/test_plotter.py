"""The plot mode (``export.plotter``): every line drawn once, in as few strokes as a graph's odd
vertices allow (Euler), straight through the crossings, in an order that keeps pen-up travel
short."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design
from freeform.export.plotter import join_strokes, order_strokes, plot_lines
from freeform.render.style.look import Look
from freeform.render.style.resolved import resolve_style


@pytest.fixture(scope="module")
def design():
    return build_design(delaunay(60, 8, "blue"))


LOOKS = [
    Look(style="lines", finish="none"),
    Look(style="lines", finish="frame", frame="circle"),
    Look(style="interlaced", finish="frame", frame="rect"),
]


def _length(paths) -> float:
    return sum(float(np.abs(np.diff(np.r_[z, z[:1]] if c else z)).sum()) for z, c in paths)


def _fewest_strokes(lines) -> int:
    """The fewest strokes that draw the lines, each edge once: for every connected part of the
    graph they make once noded (shapely), half its odd vertices, or one."""
    noded = shapely.union_all([shapely.LineString(np.c_[z.real, z.imag]) for z, _ in lines])
    ends = []
    for g in getattr(noded, "geoms", [noded]):
        xy = np.asarray(g.coords)
        ends.append((xy[0], xy[-1]))
    ends = np.array(ends).reshape(-1, 2)
    _, vid = np.unique(np.round(ends / 1e-9), axis=0, return_inverse=True)
    vid = vid.reshape(-1, 2)
    n = vid.max() + 1
    degree = np.bincount(vid.ravel(), minlength=n)
    graph = coo_matrix((np.ones(len(vid)), (vid[:, 0], vid[:, 1])), shape=(n, n))
    k, label = connected_components(graph, directed=False)
    odd = np.bincount(label, weights=degree % 2, minlength=k)
    return int(np.maximum(odd // 2, 1).sum())


def _closed_lines(lines):
    """Closed paths as open ones that return to their start (shapely's rings of the noding)."""
    return [(np.r_[z, z[:1]], False) if c else (z, False) for z, c in lines]


@pytest.mark.parametrize("look", LOOKS, ids=["lines", "lines-circle", "interlaced-rect"])
def test_every_line_once_in_the_fewest_strokes(design, look) -> None:
    style = resolve_style(look, design.structure)
    lines, pen = plot_lines(design, style)
    assert pen > 0 and len(lines) > 10
    strokes = join_strokes(lines)
    assert np.isclose(_length(strokes), _length(lines), rtol=1e-9)
    # every piece of every line lies on a stroke
    dense = np.concatenate(
        [np.r_[z, z[:1]] if c else z for z, c in strokes]
        + [(z[:-1] + z[1:]) / 2 for z, _ in strokes]
    )
    probe = np.concatenate([(z[:-1] + z[1:]) / 2 for z, _ in _closed_lines(lines)])
    stroke_lines = shapely.MultiLineString(
        [np.c_[z.real, z.imag] for z, _ in _closed_lines(strokes)]
    )
    gap = shapely.distance(stroke_lines, shapely.points(probe.real, probe.imag))
    assert gap.max() < 1e-9 and len(dense)
    assert len(strokes) == _fewest_strokes(_closed_lines(lines))


def _turns(z: np.ndarray, closed: bool) -> tuple[np.ndarray, np.ndarray]:
    """A path's inner points (every point, closed) and its turning angle at each (radians)."""
    zz = np.r_[z[-1:], z, z[:1]] if closed else z
    a, b, c = zz[:-2], zz[1:-1], zz[2:]
    return b, np.abs(np.angle((c - b) / (b - a)))


def _bends(z: np.ndarray, closed: bool) -> np.ndarray:
    b, turn = _turns(z, closed)
    return np.r_[b[turn > 1e-9], z[:1], z[-1:]]


def test_straight_through_the_crossings(design) -> None:
    style = resolve_style(Look(style="lines", finish="none"), design.structure)
    lines, _ = plot_lines(design, style)
    strokes = join_strokes(lines)
    # the crossings inside the strands' straight runs (not at a bend of either)
    bends = np.concatenate([_bends(z, c) for z, c in lines])
    crossings = np.array([complex(*x["point"]) for x in design.crossings()])
    gap, _ = cKDTree(np.c_[bends.real, bends.imag]).query(np.c_[crossings.real, crossings.imag])
    crossings = crossings[gap > 1e-9]
    assert len(crossings) > 50
    on = cKDTree(np.c_[crossings.real, crossings.imag])
    turns, found = [], 0
    for z, closed in strokes:
        b, turn = _turns(z, closed)
        at = on.query(np.c_[b.real, b.imag])[0] < 1e-9
        found += int(at.sum())
        turns += list(turn[at])
    # every such crossing is passed twice (one strand, then the other), each straight on
    assert found == 2 * len(crossings)
    # a strand runs straight across another, and the stroke goes on along it, but where the
    # circuit comes back to a crossing whose straight way on it has drawn already: there it
    # turns onto the other strand (2 of this design's 620 passes; 4 of 15,550 at 400 points)
    turned = np.degrees(np.array(turns)) > 1e-6
    assert turned.mean() < 0.01, (turned.sum(), len(turns))


@pytest.mark.parametrize("look", LOOKS, ids=["lines", "lines-circle", "interlaced-rect"])
def test_the_order_shortens_pen_up_travel(design, look) -> None:
    style = resolve_style(look, design.structure)
    lines, _ = plot_lines(design, style)
    strokes = join_strokes(lines)
    start = complex(min(z.real.min() for z, _ in lines), min(z.imag.min() for z, _ in lines))
    ordered, stats = order_strokes(strokes, start)
    assert stats.strokes == len(strokes) and np.isclose(stats.pen_down, _length(strokes))
    # the pen-up travel measured on the ordered strokes (from the start and back)
    ends = [(z[0], z[0] if c else z[-1]) for z, c in ordered]
    pen, up = start, 0.0
    for a, b in ends:
        up, pen = up + abs(a - pen), b
    up += abs(start - pen)
    assert np.isclose(stats.pen_up, up)
    # the same strokes in random orders (as they start): the greedy order travels far less
    rng = np.random.default_rng(0)
    travel = []
    for _ in range(5):
        pen, raw = start, 0.0
        for k in rng.permutation(len(strokes)):
            z, c = strokes[k]
            raw, pen = raw + abs(z[0] - pen), z[0] if c else z[-1]
        travel.append(raw + abs(start - pen))
    assert up < 0.3 * np.mean(travel), (up, np.mean(travel))
