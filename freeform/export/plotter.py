"""Plot mode: what a pen draws, as few long strokes in an order that keeps the pen down.

A pen plotter lifts its pen between strokes and travels in the air to the next; every lift
costs time and leaves a blot where the pen lands. So the drawing is taken as a graph and drawn
as a pen would draw it by hand:

1. **The lines.** The lines style (and filled, deviation): the strands' centre lines. Interlaced:
   the bands' outlines, those of the cut mode (``export.cut``: every hole's and the piece's
   outline) and the over band's edges across the under band at every crossing. With a frame,
   the lines stop at the border's inner edge, and the border's two edges are drawn; a periodic
   design's lines stop at its window.
2. **The graph** (``join_strokes``): the lines are noded (shapely's union splits them where
   they meet or cross); the pieces are its edges, their ends its vertices. A crossing is a
   vertex of degree four, a strand's free end one of degree one.
3. **Euler trails.** A connected graph whose vertices all have even degree is drawn in one
   stroke; one with 2k odd vertices in k strokes, and no fewer. The odd vertices are paired,
   nearest first, by virtual edges (pen-up moves); a circuit through every edge (Hierholzer's
   algorithm, iterative) is cut at them. At every vertex the circuit goes on along the edge that
   continues its direction most nearly, so strokes run straight through crossings as strands do.
4. **The order** (``order_strokes``): greedily the stroke whose end (or, for a closed stroke,
   any point) is nearest to where the pen is, reversed or turned as needed.

``plot_linework`` returns the strokes as linework (one ``plot`` layer) with their counts and the
pen-up travel (``PlotStats``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PlotStats:
    """A plot's strokes: ``strokes`` (pen-downs), ``pen_down`` and ``pen_up`` lengths (world
    units; the pen starts and ends at the origin of the drawing's bounds)."""

    strokes: int
    pen_down: float
    pen_up: float


def plot_linework(design, style, window=None):
    """The plot mode's linework of a design drawn with ``style`` (a look or its resolved style):
    one ``plot`` layer of joined, ordered strokes, the pen's width the stroke's (see the module
    docstring)."""
    from freeform.export.linework import LineLayer, Linework

    lines, pen = plot_lines(design, style, window)
    strokes = join_strokes(lines)
    ordered, _ = order_strokes(strokes, start=_corner(lines))
    return Linework((LineLayer("plot", tuple(ordered), pen=pen),))


def _corner(lines) -> complex:
    """The lower left corner of the lines' bounds: where the pen starts and parks."""
    z = np.concatenate([p for p, _ in lines]) if lines else np.zeros(1, complex)
    return complex(z.real.min(), z.imag.min())


def plot_lines(design, style, window=None) -> tuple[list, float]:
    """The lines a pen draws (``(points (n,) complex, closed)`` pairs, world) and its width."""
    import shapely

    from freeform.export.cut import cut_plan, drawn_layers, polygons_of
    from freeform.render.style.resolved import resolve_style

    style = resolve_style(style, design.structure)
    named, pattern, inside, _ = drawn_layers(design, style, window)
    st = pattern.stroke
    if st.kind == "bands":  # the bands' outlines and the weave
        plan = cut_plan(design, style, window)
        rings = [(o.ring, True) for o in plan.outlines()]
        pen = 2 * st.outline if st.outline > 0 else 0.2 * st.half_width
        return rings + _snapped(plan.engrave, plan.material, st.half_width), pen
    out = _strand_lines(pattern)
    if inside is not None:
        border = named["frame"].stroke.half_width if "frame" in named else 0.0
        inner = shapely.buffer(inside, -border, join_style="mitre") if border else inside
        out = _clipped(out, inner)
        if border:
            outer = shapely.buffer(inside, border, join_style="mitre")
            for g in polygons_of(outer) + polygons_of(inner):
                out += [(_ring(r), True) for r in (g.exterior, *g.interiors)]
    return out, 2 * st.half_width


def _snapped(marks: np.ndarray, material, w: float) -> list:
    """The weave's marks, their ends moved onto the material's outline corners they were made
    at (``export.cut.crossing_marks`` computes them; the union computed the corners), so that
    the graph joins them (open ``(points, False)`` pairs)."""
    import shapely

    if not len(marks):
        return []
    boundary = shapely.boundary(material)
    lines = shapely.linestrings(np.stack([marks.real, marks.imag], axis=-1))
    snapped = shapely.snap(lines, boundary, 1e-6 * w)
    return [
        (xy[:, 0] + 1j * xy[:, 1], False)
        for xy in (shapely.get_coordinates(g) for g in snapped)
        if len(xy) >= 2
    ]


def _strand_lines(layer) -> list:
    """Every strand of a stroked layer as ``(points, closed)`` (world)."""
    net, z = layer.net, layer.points
    return [
        (z[net.ids[net.ptr[s] : net.ptr[s + 1]]], bool(net.closed[s]))
        for s in range(len(net.ptr) - 1)
        if net.ptr[s + 1] - net.ptr[s] >= 2
    ]


def _clipped(lines: list, region) -> list:
    """The parts of the lines inside ``region`` (open polylines; a ring wholly inside stays
    closed)."""
    import shapely

    out = []
    for z, closed in lines:
        q = np.r_[z, z[:1]] if closed else z
        line = shapely.LineString(np.c_[q.real, q.imag])
        if closed and shapely.contains(region, line):
            out.append((z, True))
            continue
        for part in shapely.get_parts(shapely.intersection(line, region)):
            if part.geom_type == "LineString" and part.length > 0:
                xy = np.asarray(part.coords)
                out.append((xy[:, 0] + 1j * xy[:, 1], False))
    return out


def _ring(r) -> np.ndarray:
    xy = np.asarray(r.coords)[:-1]
    return xy[:, 0] + 1j * xy[:, 1]


# ------------------------------------------------------------------------------ the graph ---


def join_strokes(lines: list) -> list[tuple[np.ndarray, bool]]:
    """Lines (``(points (n,) complex, closed)`` pairs) as the fewest strokes that draw every
    piece once: Euler trails of their graph (see the module docstring), as ``(points,
    closed)`` pairs."""
    edges = _noded_edges(lines)
    if not edges:
        return []
    ends = np.array([[e[0], e[-1]] for e in edges])
    scale = max(float(np.ptp(ends.real)), float(np.ptp(ends.imag)), 1e-300)
    key = np.round(np.stack([ends.real, ends.imag], -1).reshape(-1, 2) / (1e-9 * scale))
    _, vid = np.unique(key, axis=0, return_inverse=True)
    vid = vid.reshape(-1, 2)
    n = int(vid.max()) + 1
    pos = np.zeros(n, complex)
    pos[vid[:, 0]], pos[vid[:, 1]] = ends[:, 0], ends[:, 1]
    virtual = _pair_odd_vertices(vid, pos, n)
    return _trails(edges, vid, virtual, pos)


def _noded_edges(lines: list) -> list[np.ndarray]:
    """The pieces of the lines between the points where they meet (shapely's union nodes
    them), each ``(m,) complex``."""
    import shapely

    geoms = []
    for z, closed in lines:
        q = np.r_[z, z[:1]] if closed else z
        if len(q) >= 2:
            geoms.append(shapely.LineString(np.c_[q.real, q.imag]))
    if not geoms:
        return []
    out = []
    for part in shapely.get_parts(shapely.union_all(geoms)):
        xy = shapely.get_coordinates(part)
        if len(xy) >= 2:
            out.append(xy[:, 0] + 1j * xy[:, 1])
    return out


def _pair_odd_vertices(vid: np.ndarray, pos: np.ndarray, n: int) -> list[tuple[int, int]]:
    """Virtual edges pairing the odd vertices of each connected component, nearest pairs
    first (a greedy matching)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    deg = np.bincount(vid.ravel(), minlength=n)
    odd = np.flatnonzero(deg % 2)
    if not len(odd):
        return []
    adj = coo_matrix((np.ones(len(vid)), (vid[:, 0], vid[:, 1])), shape=(n, n))
    _, comp = connected_components(adj, directed=False)
    tree = cKDTree(np.c_[pos[odd].real, pos[odd].imag])
    k = min(len(odd), 8)
    dist, nbr = tree.query(np.c_[pos[odd].real, pos[odd].imag], k=k)
    cand = [
        (d, i, j)
        for i in range(len(odd))
        for d, j in zip(np.atleast_1d(dist[i]), np.atleast_1d(nbr[i]), strict=True)
        if j > i and comp[odd[i]] == comp[odd[j]]
    ]
    cand.sort()
    taken = np.zeros(len(odd), bool)
    pairs = []
    for _, i, j in cand:
        if not taken[i] and not taken[j]:
            taken[i] = taken[j] = True
            pairs.append((int(odd[i]), int(odd[j])))
    for c in np.unique(comp[odd[~taken]]):  # the rest of each component, in order
        left = odd[~taken][comp[odd[~taken]] == c]
        pairs += [(int(left[m]), int(left[m + 1])) for m in range(0, len(left) - 1, 2)]
    return pairs


def _trails(edges: list, vid: np.ndarray, virtual: list, pos: np.ndarray) -> list:
    """Euler circuits of every component (real edges, then the virtual ones), cut at the
    virtual edges: the strokes."""
    n = len(pos)
    m = len(edges)
    ends = np.r_[vid, np.array(virtual, np.int64).reshape(-1, 2)]
    # the direction leaving each end of each edge (virtual edges: straight across)
    out_dir = np.zeros((len(ends), 2), complex)
    for e, z in enumerate(edges):
        out_dir[e] = (_unit(z[1] - z[0]), _unit(z[-2] - z[-1]))
    for e, (a, b) in enumerate(virtual, start=m):
        out_dir[e] = (_unit(pos[b] - pos[a]), _unit(pos[a] - pos[b]))
    incident: list[list[tuple[int, int]]] = [[] for _ in range(n)]
    for e, (a, b) in enumerate(ends):
        incident[a].append((e, 0))
        incident[b].append((e, 1))
    used = np.zeros(len(ends), bool)
    strokes = []
    for start in range(n):
        if not any(not used[e] for e, _ in incident[start]):
            continue
        circuit = _circuit(start, incident, ends, out_dir, used, m)
        strokes += _cut_circuit(circuit, edges, m)
    return strokes


def _unit(z: complex) -> complex:
    a = abs(z)
    return z / a if a > 0 else 1.0 + 0j


def _circuit(start, incident, ends, out_dir, used, m) -> list[tuple[int, int]]:
    """An Euler circuit from ``start`` through every unused edge of its component, as
    ``(edge, end it was entered from)`` steps (Hierholzer, iterative: a stack of the walk;
    at each vertex the unused edge that turns least, real edges before virtual ones)."""
    stack: list[tuple[int, int, int, complex]] = [(start, -1, 0, 0j)]  # vertex, edge, from, dir
    path = []
    while stack:
        v, e_in, frm, d_in = stack[-1]
        best, best_score = None, None
        for e, end in incident[v]:
            if used[e]:
                continue
            d = out_dir[e, end]
            score = (e < m, (d_in.conjugate() * d).real if e_in >= 0 else 0.0)
            if best_score is None or score > best_score:
                best, best_score = (e, end, d), score
        if best is None:
            stack.pop()
            if e_in >= 0:
                path.append((e_in, frm))
            continue
        e, end, _ = best
        used[e] = True
        w = ends[e, 1 - end]
        stack.append((int(w), e, end, -out_dir[e, 1 - end]))
    path.reverse()
    return path


def _cut_circuit(circuit: list, edges: list, m: int) -> list[tuple[np.ndarray, bool]]:
    """A circuit's real edges as strokes, cut where it takes a virtual edge; one closed stroke
    when it takes none."""
    runs: list[list[np.ndarray]] = [[]]
    for e, frm in circuit:
        if e >= m:
            runs.append([])
            continue
        z = edges[e]
        runs[-1].append(z if frm == 0 else z[::-1])
    if len(runs) > 1:  # the circuit's start lies inside a stroke: join its two halves
        runs[0] = runs.pop() + runs[0]
    out = []
    for run in runs:
        if not run:
            continue
        z = np.concatenate([run[0], *(r[1:] for r in run[1:])])
        closed = len(runs) == 1 and abs(z[0] - z[-1]) <= 1e-12 * max(1.0, float(np.abs(z).max()))
        out.append((z[:-1] if closed else z, closed))
    return out


# ------------------------------------------------------------------------------ the order ---


def order_strokes(strokes: list, start: complex = 0j) -> tuple[list, PlotStats]:
    """The strokes in a greedy order from ``start`` (each the nearest to the pen, an open one
    reversed, a closed one turned to begin nearest to the pen), and the plot's numbers; the
    pen ends back at ``start``."""
    from scipy.spatial import cKDTree

    if not strokes:
        return [], PlotStats(0, 0.0, 0.0)
    owner, index = [], []
    for s, (z, closed) in enumerate(strokes):
        idx = np.arange(len(z)) if closed else np.array([0, len(z) - 1])
        owner.append(np.full(len(idx), s))
        index.append(idx)
    owner, index = np.concatenate(owner), np.concatenate(index)
    pts = np.concatenate([z[i] for (z, _), i in zip(strokes, _split(index, owner), strict=True)])
    tree = cKDTree(np.c_[pts.real, pts.imag])
    done = np.zeros(len(strokes), bool)
    pen, up, down, out = start, 0.0, 0.0, []
    for _ in range(len(strokes)):
        k = _nearest_free(tree, pen, owner, done, len(pts))
        s, i = int(owner[k]), int(index[k])
        z, closed = strokes[s]
        if closed:
            z = np.roll(z, -i)
        elif i:
            z = z[::-1]
        up += abs(z[0] - pen)
        down += float(np.abs(np.diff(np.r_[z, z[:1]] if closed else z)).sum())
        pen = z[0] if closed else z[-1]
        done[s] = True
        out.append((z, closed))
    up += abs(start - pen)
    return out, PlotStats(len(out), down, up)


def _split(index: np.ndarray, owner: np.ndarray) -> list[np.ndarray]:
    cuts = np.flatnonzero(np.diff(owner)) + 1
    return np.split(index, cuts)


def _nearest_free(tree, pen: complex, owner, done, n: int) -> int:
    """The candidate point nearest to the pen whose stroke is not drawn yet."""
    k = 16
    while True:
        k = min(k, n)
        _, idx = tree.query([pen.real, pen.imag], k=k)
        idx = np.atleast_1d(idx)
        free = idx[~done[owner[idx]]]
        if len(free):
            return int(free[0])
        if k == n:
            raise AssertionError("order_strokes: no stroke left")  # the loop counts strokes
        k *= 4


def linework_stats(lw, start: complex | None = None) -> PlotStats:
    """The strokes, pen-down and pen-up lengths of linework drawn in its order (from and back
    to ``start``, default the lower left corner of its bounds)."""
    from freeform.export.linework import path_length

    if start is None:
        x0, y0, _, _ = lw.bounds()
        start = complex(x0, y0)
    pen, up, down, count = start, 0.0, 0.0, 0
    for g in lw.layers:
        for z, closed in g.paths:
            up += abs(z[0] - pen)
            down += path_length(z, closed)
            pen = z[0] if closed else z[-1]
            count += 1
    return PlotStats(count, down, up + abs(start - pen))


__all__ = [
    "PlotStats",
    "join_strokes",
    "linework_stats",
    "order_strokes",
    "plot_linework",
    "plot_lines",
]
