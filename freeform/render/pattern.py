"""The pattern layer: strands, crossings and faces drawn from one point table per frame.

Everything combinatorial is fixed per structure and uploaded once: the straight runs of the
strands (``runs.py``) with their joints and cuts as point ids, and the faces with their
triangulation and colours. A frame supplies only the point table (``(T,) complex128``, the
engine's ``geometry.points``); ``_PreparedPattern.set_points`` gathers the coordinates each run
and each face vertex needs (float32, relative to the scene's anchor) and uploads them, nothing
else.

Drawing, first to last, straight onto the target (no intermediate buffers, which cost more
than the drawing itself on a software renderer):

1. faces: triangles in their colours (``fill.vert`` / ``fill.frag``). Their edges lie on the
   strands, so the strokes drawn next cover them and no multisampling is needed. Faces whose
   colour is fully transparent (a palette class equal to the background) are not drawn at all.
2. strokes: one instance per run (``pattern.vert`` / ``pattern.frag``), lines or interlaced
   bands. A joint is split exactly between its two runs, so nothing is drawn twice.

Triangulations. Faces keep their vertices while τ and θ move, but a triangulation made for one
shape may fold over for another (a concave face whose reflex corner moves). ``FaceTriangles``
keeps a fixed number of triangles per face (m − 2), checks their orientation each frame in one
vectorised pass and re-triangulates only the faces that folded (a fan from the first vertex when
that works, else mapbox_earcut).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Literal

import moderngl
import numpy as np

from freeform.render.errors import RenderError
from freeform.render.gpu import Renderer, _Frame, set_uniform
from freeform.render.runs import (
    CLIP_SLOTS,
    Runs,
    StrandNet,
    bent_vertices,
    build_runs,
)
from freeform.render.scene import CAPS, Color, premultiplied, rgba

#: fill colours a band layer can hold (pattern.frag's MAX_FILLS)
MAX_FILLS = 64
#: bands with a half-width below this many pixels are drawn as lines in their mean colour
LOD_BAND_PX = 0.75


@dataclass(frozen=True)
class StrokeStyle:
    """How the strands are stroked (all lengths in world units).

    kind : 'lines' (one colour, ``cap`` at open ends) or 'bands' (interlaced bands: a fill
           colour per strand, an outline on both long sides, under-crossings cut back)
    half_width : half the line width / the band half-width w
    color : line colour ('lines')
    cap : open ends of lines: 'butt', 'round' or 'square' (bands are always butt)
    outline : outline width on each long side of a band, inside it
    gap : how far the under band stops short of the over band, perpendicular to it
    gap_fill : 'under' shows what lies beneath in the gap; 'outline' paints it in the outline
               colour (then the outline must be about a pixel wide to hide the overlap)
    fills : band fill colours, chosen per strand by the layer's ``strand_fill`` (cycled)
    outline_color : band outline colour
    miter_limit : SVG's limit on mitre length / half-width; sharper joints are round
    """

    kind: Literal["lines", "bands"] = "lines"
    half_width: float = 0.01
    color: Color = "#202020"
    cap: Literal["butt", "round", "square"] = "round"
    outline: float = 0.0
    gap: float = 0.0
    gap_fill: Literal["under", "outline"] = "outline"
    fills: tuple[Color, ...] = ("#f7f1e1",)
    outline_color: Color = "#1b2450"
    miter_limit: float = 4.0

    def __post_init__(self) -> None:
        if self.kind not in ("lines", "bands"):
            raise ValueError(f"stroke kind must be 'lines' or 'bands', not {self.kind!r}")
        if not (np.isfinite(self.half_width) and self.half_width > 0):
            raise ValueError(f"half_width must be positive, got {self.half_width}")
        if not (0 <= self.outline <= self.half_width) or self.gap < 0:
            raise ValueError("outline must be in [0, half_width] and gap >= 0")
        if self.gap_fill not in ("under", "outline"):
            raise ValueError(f"gap_fill must be 'under' or 'outline', got {self.gap_fill!r}")
        if self.cap not in CAPS:
            raise ValueError(f"cap must be one of {list(CAPS)}, got {self.cap!r}")
        if self.miter_limit < 1:
            raise ValueError(f"miter_limit must be >= 1, got {self.miter_limit}")
        if not 1 <= len(self.fills) <= MAX_FILLS:
            raise ValueError(f"bands take 1 to {MAX_FILLS} fill colours, got {len(self.fills)}")
        for c in (self.color, self.outline_color, *self.fills):
            rgba(c)

    @property
    def band_cut(self) -> float:
        """Half-width of the strip cut from the *band* (not its core) at an under-crossing."""
        w = self.half_width
        if self.gap_fill == "under":
            return w + self.gap
        # inside the over band's outline: hidden whichever band is drawn first
        return w - 0.5 * self.outline if self.outline > 0 else w


@dataclass(frozen=True, eq=False)
class FaceFill:
    """Faces over the point table and their colours.

    ptr : (G+1,) int64 — face g is ``ids[ptr[g]:ptr[g+1]]``, counter-clockwise
    ids : (F,) int64 — point-table ids of the face vertices
    colors : (G, 4) float64 — straight-alpha colour of each face (alpha 0: not drawn)
    """

    ptr: np.ndarray
    ids: np.ndarray
    colors: np.ndarray

    def __post_init__(self) -> None:
        ptr = np.asarray(self.ptr, dtype=np.int64)
        ids = np.asarray(self.ids, dtype=np.int64)
        col = np.asarray(self.colors, dtype=np.float64).reshape(-1, 4)
        if ptr[0] != 0 or ptr[-1] != len(ids) or np.any(np.diff(ptr) < 0):
            raise ValueError("faces: ptr must be non-decreasing from 0 to len(ids)")
        if len(col) != len(ptr) - 1:
            raise ValueError("faces: one colour per face")
        for name, v in (("ptr", ptr), ("ids", ids), ("colors", col)):
            object.__setattr__(self, name, v)

    @property
    def count(self) -> int:
        """Number of faces G."""
        return int(len(self.ptr) - 1)

    def visible(self) -> FaceFill:
        """Only the faces with a colour (alpha > 0) and at least three vertices."""
        keep = (self.colors[:, 3] > 0) & (np.diff(self.ptr) >= 3)
        if keep.all():
            return self
        sizes = np.diff(self.ptr)[keep]
        ptr = np.concatenate([[0], np.cumsum(sizes)])
        pick = np.repeat(keep, np.diff(self.ptr))
        return FaceFill(ptr, self.ids[pick], self.colors[keep])


@dataclass(frozen=True, eq=False)
class PatternLayer:
    """Strands (as ``StrandNet`` + ``Runs``), optional faces, and this frame's point table.

    points : (T,) complex128 — the point table all ids index
    stroke : how strands are drawn (None: faces only)
    faces : filled faces under the strokes (None: none)
    strand_fill : (S,) int64 band fill index per strand (None: 0 for all)
    """

    net: StrandNet
    runs: Runs
    points: np.ndarray
    stroke: StrokeStyle | None = None
    faces: FaceFill | None = None
    strand_fill: np.ndarray | None = None
    needs_msaa = False

    def bounds(self) -> tuple[float, float, float, float] | None:
        """World bounds of the strands grown by the stroke's half-width (None when empty)."""
        ids = self.net.ids
        if self.faces is not None:
            ids = np.concatenate([ids, self.faces.ids])
        if not len(ids):
            return None
        z = self.points[ids]
        grow = self.stroke.half_width if self.stroke is not None else 0.0
        return (
            float(z.real.min() - grow),
            float(z.imag.min() - grow),
            float(z.real.max() + grow),
            float(z.imag.max() + grow),
        )

    def pad_px(self) -> float:
        """No pixel padding: widths are world units."""
        return 0.0

    def with_points(self, points: np.ndarray) -> PatternLayer:
        """The same layer for another frame's point table."""
        return replace(self, points=np.asarray(points, dtype=np.complex128))


def pattern_layer(
    net: StrandNet,
    points: np.ndarray,
    stroke: StrokeStyle | None,
    faces: FaceFill | None = None,
    strand_fill: np.ndarray | None = None,
    runs: Runs | None = None,
) -> PatternLayer:
    """A ``PatternLayer``, building the runs if not given (the GPU layer splits runs where the
    points bend them; ``vector.strand_pieces`` callers use ``runs.split_bent``)."""
    points = np.asarray(points, dtype=np.complex128).reshape(-1)
    runs = runs if runs is not None else build_runs(net)
    return PatternLayer(net, runs, points, stroke, faces, strand_fill)


def _xy(z: np.ndarray) -> np.ndarray:
    return np.stack([z.real, z.imag], axis=-1)


# ------------------------------------------------------------------------ triangulation ---


class FaceTriangles:
    """A triangulation of every face with a fixed slot of m − 2 triangles per face.

    ptr : (G+1,) face CSR over face vertices 0 … F−1 (indices are face-vertex indices, not
    point ids). ``tri`` is ``(sum(m−2), 3) int64``; a face that earcut cannot fill completely
    (a self-touching polygon) pads its slot with degenerate triangles.
    """

    def __init__(self, ptr: np.ndarray, z: np.ndarray) -> None:
        self.ptr = np.asarray(ptr, dtype=np.int64)
        m = np.diff(self.ptr)
        self.slot = np.concatenate([[0], np.cumsum(np.maximum(m - 2, 0))])
        self.face_of_tri = np.repeat(np.arange(len(m)), np.maximum(m - 2, 0))
        # the fan from each face's first vertex, in every slot
        j = np.arange(int(self.slot[-1])) - self.slot[self.face_of_tri]
        first = self.ptr[self.face_of_tri]
        self.fan = np.stack([first, first + j + 1, first + j + 2], axis=1)
        self.tri = self.fan.copy()
        self.stuck = np.zeros(len(m), dtype=bool)  # faces no triangulation fills cleanly
        self.update(z)

    def folded(self, z: np.ndarray) -> np.ndarray:
        """Faces with a triangle of negative area for face-vertex positions ``z (F,) complex``
        (complex64 is enough: the tolerance follows the precision)."""
        t = self.tri
        e1 = z[t[:, 1]] - z[t[:, 0]]
        e2 = z[t[:, 2]] - z[t[:, 0]]
        a2 = (e1.conjugate() * e2).imag
        eps = 1e-5 if z.dtype == np.complex64 else 1e-9
        bad = a2 < -eps * ((e1 * e1.conjugate()).real + (e2 * e2.conjugate()).real)
        out = np.zeros(len(self.ptr) - 1, dtype=bool)
        out[self.face_of_tri[bad]] = True
        return out

    def update(self, z: np.ndarray, exact=None) -> bool:
        """Re-triangulate the faces that folded for positions ``z``; whether any changed.

        exact : optional callable giving the float64 positions (``z`` itself by default), used
        only when something must be re-triangulated.
        """
        bad = self.folded(z) & ~self.stuck
        if not bad.any():
            return False
        z = exact() if exact is not None else z
        rows = np.isin(self.face_of_tri, np.flatnonzero(bad))
        self.tri[rows] = self.fan[rows]  # the fan first: right for every convex face
        still = self.folded(z) & bad
        for g in np.flatnonzero(still):
            self.tri[self.slot[g] : self.slot[g + 1]] = self._earcut(g, z)
        self.stuck = self.folded(z)  # self-intersecting faces: retried when they come good
        return True

    def _earcut(self, g: int, z: np.ndarray) -> np.ndarray:
        try:
            import mapbox_earcut  # imported here: only filled faces need it
        except ImportError as exc:
            raise RenderError(
                "filling faces needs mapbox_earcut: pip install mapbox-earcut"
            ) from exc
        a, b = int(self.ptr[g]), int(self.ptr[g + 1])
        m = b - a
        xy = _xy(z[a:b])
        idx = mapbox_earcut.triangulate_float64(xy, np.array([m], dtype=np.uint32))
        idx = np.asarray(idx, dtype=np.int64).reshape(-1, 3)[: m - 2] + a
        if len(idx) < m - 2:
            pad = np.full((m - 2 - len(idx), 3), a, dtype=np.int64)
            idx = np.concatenate([idx, pad])
        return idx

    def release_stuck(self) -> None:
        """Forget which faces could not be filled cleanly (call when the shape changed a lot)."""
        self.stuck[:] = False


# --------------------------------------------------------------------------------- GPU ---

_BAND_DYN = "4f 4f " + " ".join(["4f"] * CLIP_SLOTS) + "/i"
_BAND_ATTRS = ("a_ab", "a_nbr", *(f"a_clip{k}" for k in range(CLIP_SLOTS)))
_LINE_DYN = "4f 4f/i"
_LINE_ATTRS = ("a_ab", "a_nbr")


def run_gather(runs: Runs, bands: bool) -> np.ndarray:
    """``(R, 4 + 2·CLIP_SLOTS)`` (bands) or ``(R, 4)`` point ids whose coordinates each run
    instance needs: a, b, prev, next, then the cut pairs (unused ones repeat a)."""
    a = runs.a
    cols = [
        a,
        runs.b,
        np.where(runs.prev >= 0, runs.prev, a),
        np.where(runs.next >= 0, runs.next, a),
    ]
    if bands:
        for k in range(CLIP_SLOTS):
            on = runs.clips[:, k, 0] >= 0
            cols += [np.where(on, runs.clips[:, k, 0], a), np.where(on, runs.clips[:, k, 1], a)]
    return np.ascontiguousarray(np.stack(cols, axis=1), dtype=np.int64)


def run_flags(runs: Runs, strand_fill: np.ndarray | None, nfill: int) -> np.ndarray:
    """``(R,) int32`` pattern.vert flags: open ends, cuts present, fill index << 8."""
    flags = (runs.prev < 0).astype(np.int32) | ((runs.next < 0).astype(np.int32) << 1)
    for k in range(CLIP_SLOTS):
        flags |= (runs.clips[:, k, 0] >= 0).astype(np.int32) << (2 + k)
    if strand_fill is not None:
        fill = np.asarray(strand_fill, dtype=np.int64)[runs.strand] % nfill
        flags |= (fill.astype(np.int32)) << 8
    return flags


def split_rows(
    net: StrandNet, runs: Runs, gather: np.ndarray, flags: np.ndarray, bent: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The instance tables (``run_gather``, ``run_flags``) of ``runs`` with the strands split at
    the strand vertices ``bent`` (inside runs): what ``build_runs`` would give with those
    vertices as run ends, made locally in a few array passes (a frame's fallback set changes
    often; rebuilding every run is ten times slower)."""
    bent = np.asarray(bent, dtype=np.int64)
    if not len(bent):
        return gather, flags
    r = runs.interior_run[np.searchsorted(runs.interior, bent)]
    first = net.ptr[runs.strand[r]]
    n = np.diff(net.ptr)[runs.strand[r]]
    pos = (bent - runs.v0[r]) % n  # edges from the run's start
    order = np.lexsort((pos, r))
    r, pos, first, n = r[order], pos[order], first[order], n[order]
    aff, start = np.unique(r, return_index=True)
    count = np.diff(np.r_[start, len(r)])  # bends per affected run
    # piece boundaries per affected run: 0, the bends, nseg
    npiece = count + 1
    piece_run = np.repeat(aff, npiece)
    j = np.arange(len(piece_run)) - np.repeat(np.cumsum(npiece) - npiece, npiece)
    bpos = np.zeros(len(piece_run) + len(aff), dtype=np.int64)  # boundaries, run by run
    bstart = np.cumsum(npiece + 1) - (npiece + 1)
    bpos[bstart + npiece] = runs.nseg[aff]
    inner = np.repeat(bstart, count) + 1 + (np.arange(len(r)) - np.repeat(start, count))
    bpos[inner] = pos
    b0 = bpos[np.repeat(bstart, npiece) + j]
    b1 = bpos[np.repeat(bstart, npiece) + j + 1]
    s_first = net.ptr[runs.strand[piece_run]]
    s_n = np.diff(net.ptr)[runs.strand[piece_run]]
    vid = lambda p: net.ids[s_first + (runs.v0[piece_run] - s_first + p) % s_n]  # noqa: E731
    a, b = vid(b0), vid(b1)
    rows = gather[piece_run].copy()
    fl = flags[piece_run].copy()
    rows[:, 0], rows[:, 1] = a, b
    is_first, is_last = j == 0, j == np.repeat(npiece, npiece) - 1
    rows[~is_first, 2] = np.roll(a, 1)[~is_first]  # the previous piece's start
    rows[~is_last, 3] = np.roll(b, -1)[~is_last]  # the next piece's end
    fl[~is_first] &= ~1
    fl[~is_last] &= ~2
    # the cut goes with the piece(s) holding its crossing
    for k in range(CLIP_SLOTS):
        cp = runs.clip_pos[piece_run, k]
        keep = (cp >= 0) & (cp >= b0) & (cp <= b1)
        fl[~keep] &= ~(4 << k)
        rows[~keep, 4 + 2 * k : 6 + 2 * k] = a[~keep, None]
    # the new table: every run's pieces in its place, in order along the strand (the order a
    # rebuild gives, so that instances overlap and blend in the same order)
    counts = np.ones(runs.count, dtype=np.int64)
    counts[aff] = npiece
    new_first = np.cumsum(counts) - counts
    keep = np.ones(runs.count, dtype=bool)
    keep[aff] = False
    out = np.empty((int(counts.sum()), gather.shape[1]), dtype=gather.dtype)
    out_fl = np.empty(len(out), dtype=flags.dtype)
    out[new_first[keep]] = gather[keep]
    out_fl[new_first[keep]] = flags[keep]
    at = new_first[piece_run] + j
    out[at] = rows
    out_fl[at] = fl
    # neighbours across the split runs' ends see the new first / last pieces
    pr, nr = runs.prev_run[aff], runs.next_run[aff]
    last_of = new_first + counts - 1
    out[last_of[pr[pr >= 0]], 3] = rows[is_first][pr >= 0, 1]
    out[new_first[nr[nr >= 0]], 2] = rows[is_last][nr >= 0, 0]
    # cuts whose over strand was split: the line of the piece through the crossing, or, where
    # the over strand bends at the crossing itself, the chord of the vertices either side
    if gather.shape[1] < 4 + 2 * CLIP_SLOTS:  # lines: no cuts
        return np.ascontiguousarray(out), np.ascontiguousarray(out_fl)
    cross = np.repeat(runs.clip_cross, counts, axis=0)
    is_aff = np.zeros(runs.count, dtype=bool)
    is_aff[aff] = True
    run_of = np.full(len(net.ids), -1, dtype=np.int64)  # the run an inner vertex lies in
    run_of[runs.interior] = runs.interior_run
    for k in range(CLIP_SLOTS):
        rows_k = np.flatnonzero((cross[:, k] >= 0) & ((out_fl & (4 << k)) != 0))
        c = cross[rows_k, k]
        so, ko = net.over[c, 0], net.over[c, 1]
        ro = run_of[net.ptr[so] + ko]
        hit = (ro >= 0) & is_aff[np.maximum(ro, 0)]
        if not hit.any():
            continue
        rows_k, so, ko, ro = rows_k[hit], so[hit], ko[hit], ro[hit]
        no = np.diff(net.ptr)[so]
        p_over = (net.ptr[so] + ko - runs.v0[ro]) % no
        # the bends of the over run, as (run, position) pairs sorted like ``r, pos``
        lo = np.searchsorted(r, ro, side="left")
        hi = np.searchsorted(r, ro, side="right")
        for t in range(len(rows_k)):
            bends = pos[lo[t] : hi[t]]
            s0, kk = net.ptr[so[t]], ko[t]
            if np.any(bends == p_over[t]):
                i0, i1 = s0 + (kk - 1) % no[t], s0 + (kk + 1) % no[t]
            else:
                e = np.r_[0, bends, runs.nseg[ro[t]]]
                m = np.searchsorted(e, p_over[t]) - 1
                base = runs.v0[ro[t]] - s0
                i0 = s0 + (base + e[m]) % no[t]
                i1 = s0 + (base + e[m + 1]) % no[t]
            out[rows_k[t], 4 + 2 * k] = net.ids[i0]
            out[rows_k[t], 5 + 2 * k] = net.ids[i1]
    return np.ascontiguousarray(out), np.ascontiguousarray(out_fl)


class _PreparedPattern:
    """A ``PatternLayer`` on the GPU; ``set_points`` uploads another frame's coordinates."""

    def __init__(self, renderer: Renderer, layer: PatternLayer, anchor: tuple[float, float]):
        self.ctx = renderer.ctx
        self.layer = layer
        self.anchor = complex(anchor[0], anchor[1])
        self._objs: list = []
        self.stroke = layer.stroke
        self.run_vao = self.run_buf = self.flag_buf = None
        self.fill_vao = self.fill_pos = None
        self._thin_vao = self._thin_vao_for = None
        self.runs = layer.runs
        self._bent_key = b""  # the bent vertices (beyond the layer's runs) of the runs in use
        self._bent_tables: dict[bytes, tuple] = {}  # bent vertices -> (gather, flags)
        if self.stroke is not None:
            bands = self.stroke.kind == "bands"
            self.prog = renderer.program("pattern.vert", "pattern.frag", {"BANDS": int(bands)})
            self._make_runs(self.runs)
        faces = layer.faces.visible() if layer.faces is not None else None
        self.faces = faces if faces is not None and faces.count else None
        if self.faces is not None:
            self.fill_prog = renderer.program("fill.vert", "fill.frag")
            face_of_vertex = np.repeat(np.arange(self.faces.count), np.diff(self.faces.ptr))
            col = self.faces.colors[face_of_vertex]
            col = np.concatenate([col[:, :3] * col[:, 3:], col[:, 3:]], axis=1)
            self.fill_col = self._own(self.ctx.buffer(col.astype(np.float32).tobytes()))
            z = layer.points[self.faces.ids]
            self.triangles = FaceTriangles(self.faces.ptr, z)
            self.fill_pos = self._own(self.ctx.buffer(reserve=max(8 * len(z), 8)))
            self.fill_ibo = self._own(
                self.ctx.buffer(reserve=max(12 * len(self.triangles.tri), 12))
            )
            self.fill_ibo.write(self.triangles.tri.astype(np.uint32).tobytes())
            self.fill_vao = self._own(
                self.ctx.vertex_array(
                    self.fill_prog,
                    [(self.fill_pos, "2f", "a_pos"), (self.fill_col, "4f", "a_color")],
                    index_buffer=self.fill_ibo,
                    index_element_size=4,
                )
            )
        self.set_points(layer.points, check=True)

    def _own(self, obj):
        self._objs.append(obj)
        return obj

    def _make_runs(self, runs: Runs) -> None:
        """Draw the layer's ``runs`` (their gather table and flags), as at the start."""
        bands = self.stroke.kind == "bands"
        gather = run_gather(runs, bands)
        flags = run_flags(runs, self.layer.strand_fill if bands else None, len(self.stroke.fills))
        self._base = (gather, flags)
        self._use_tables(gather, flags)

    def _use_tables(self, gather: np.ndarray, flags: np.ndarray) -> None:
        """Draw these instance tables from now on (buffers kept while large enough)."""
        self.gather = gather
        self.count = len(gather)
        need = max(8 * gather.size, 8)
        if self.run_buf is None or self.run_buf.size < need:
            for obj in (self.run_vao, self.run_buf, self.flag_buf):
                if obj is not None:
                    self._objs.remove(obj)
                    obj.release()
            # room for a few split runs, so that fallbacks coming and going do not reallocate
            need = int(need * 1.02) + 8 * gather.shape[1] * 64
            self.run_buf = self._own(self.ctx.buffer(reserve=need))
            self.flag_buf = self._own(self.ctx.buffer(reserve=need // (2 * gather.shape[1])))
            bands = self.stroke.kind == "bands"
            fmt, attrs = (_BAND_DYN, _BAND_ATTRS) if bands else (_LINE_DYN, _LINE_ATTRS)
            self.run_vao = self._own(
                self.ctx.vertex_array(
                    self.prog, [(self.run_buf, fmt, *attrs), (self.flag_buf, "1i/i", "a_flags")]
                )
            )
        if len(flags):
            self.flag_buf.write(flags.tobytes())

    def set_points(self, points: np.ndarray, check: bool = True) -> None:
        """Upload the coordinates of another frame (``points (T,) complex128``).

        check : look for strands bent where they should run straight (call it when the engine
        reports filler fallbacks) and re-triangulate folded faces.
        """
        points = np.asarray(points, dtype=np.complex128)
        rel = (points - self.anchor).astype(np.complex64)
        if self.stroke is not None:
            if check or self._bent_key:  # bends where the runs go straight: split (on change)
                base = self.layer.runs
                bent = np.flatnonzero(bent_vertices(base, self.layer.net.ids, points))
                key = bent.tobytes()
                if key != self._bent_key:
                    tables = self._bent_tables.get(key)
                    if tables is None:
                        tables = split_rows(self.layer.net, base, *self._base, bent)
                        if len(self._bent_tables) >= 8:
                            self._bent_tables.pop(next(iter(self._bent_tables)))
                        self._bent_tables[key] = tables
                    self._bent_key = key
                    self._use_tables(*tables)
            if self.count:
                self.run_buf.write(np.take(rel, self.gather).tobytes())
        if self.faces is not None:
            zf = rel[self.faces.ids]
            if self.triangles.update(zf, lambda: points[self.faces.ids]):
                self.fill_ibo.write(self.triangles.tri.astype(np.uint32).tobytes())
            self.fill_pos.write(zf.tobytes())

    def draw(self, renderer: Renderer, frame: _Frame) -> None:
        renderer.begin_composite(frame)
        if self.faces is not None:
            renderer.set_view_uniforms(self.fill_prog, frame)
            self.fill_vao.render(moderngl.TRIANGLES, vertices=3 * len(self.triangles.tri))
        if self.stroke is None or not self.count:
            return
        st, scale = self.stroke, frame.view.scale
        if st.kind == "bands" and st.half_width * scale < LOD_BAND_PX and len(st.fills) == 1:
            self._draw_thin_bands(renderer, frame)
            return
        prog = self.prog
        renderer.set_view_uniforms(prog, frame)
        set_uniform(prog, "u_half_width_px", st.half_width * scale)
        set_uniform(prog, "u_miter_limit", float(st.miter_limit))
        if st.kind == "bands":
            set_uniform(prog, "u_cap", CAPS["butt"])
            set_uniform(prog, "u_outline_px", st.outline * scale)
            set_uniform(prog, "u_cut_px", (st.half_width + st.gap) * scale)
            set_uniform(prog, "u_cut_band_px", st.band_cut * scale)
            set_uniform(prog, "u_outline_color", premultiplied(st.outline_color))
            if "u_fills" in prog:
                fills = np.zeros((MAX_FILLS, 4), dtype=np.float32)
                fills[: len(st.fills)] = [premultiplied(c) for c in st.fills]
                prog["u_fills"].write(fills.tobytes())
            set_uniform(prog, "u_fill_count", len(st.fills))
        else:
            set_uniform(prog, "u_cap", CAPS[st.cap])
            set_uniform(prog, "u_color", premultiplied(st.color))
        self.run_vao.render(moderngl.TRIANGLE_STRIP, vertices=4, instances=self.count)

    def _draw_thin_bands(self, renderer: Renderer, frame: _Frame) -> None:
        """Bands thinner than ``2 · LOD_BAND_PX`` pixels: their outline, cuts and gaps are
        below a pixel, so they are drawn as lines (butt ends) in the band's mean colour (fill
        and outline mixed by area), which costs less than half as much per pixel."""
        if self._thin_vao is None or self._thin_vao_for is not self.run_vao:
            if self._thin_vao is not None:
                self._objs.remove(self._thin_vao)
                self._thin_vao.release()
            self.thin_prog = renderer.program("pattern.vert", "pattern.frag", {"BANDS": 0})
            pad = f"{16 * CLIP_SLOTS}x"
            self._thin_vao = self._own(
                self.ctx.vertex_array(
                    self.thin_prog,
                    [
                        (self.run_buf, f"4f 4f {pad}/i", "a_ab", "a_nbr"),
                        (self.flag_buf, "1i/i", "a_flags"),
                    ],
                )
            )
            self._thin_vao_for = self.run_vao
        st, prog, scale = self.stroke, self.thin_prog, frame.view.scale
        k = min(st.outline / st.half_width, 1.0)
        fill, line = np.array(premultiplied(st.fills[0])), np.array(premultiplied(st.outline_color))
        renderer.set_view_uniforms(prog, frame)
        set_uniform(prog, "u_half_width_px", st.half_width * scale)
        set_uniform(prog, "u_miter_limit", float(st.miter_limit))
        set_uniform(prog, "u_cap", CAPS["butt"])
        set_uniform(prog, "u_color", tuple(float(v) for v in (1 - k) * fill + k * line))
        self._thin_vao.render(moderngl.TRIANGLE_STRIP, vertices=4, instances=self.count)

    def release(self) -> None:
        for obj in reversed(self._objs):
            obj.release()
        self._objs = []


Renderer.layer_types[PatternLayer] = _PreparedPattern
