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
    split_bent,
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
    """A ``PatternLayer``, building the runs if not given (and splitting any that bend)."""
    points = np.asarray(points, dtype=np.complex128).reshape(-1)
    runs = runs if runs is not None else build_runs(net)
    runs = split_bent(net, runs, points)
    return PatternLayer(net, runs, points, stroke, faces, strand_fill)


def _xy(z: np.ndarray) -> np.ndarray:
    return np.stack([z.real, z.imag], axis=-1)


# ------------------------------------------------------------------------ triangulation ---


def _signed_area2(z: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """Twice the signed area of triangles ``tri (n, 3)`` over complex points ``z``."""
    a, b, c = z[tri[:, 0]], z[tri[:, 1]], z[tri[:, 2]]
    return ((b - a).conjugate() * (c - a)).imag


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
        """Faces with a triangle of negative area for face-vertex positions ``z (F,) complex``."""
        a2 = _signed_area2(z, self.tri)
        scale = np.abs(z[self.tri[:, 1]] - z[self.tri[:, 0]]) + np.abs(
            z[self.tri[:, 2]] - z[self.tri[:, 0]]
        )
        bad = a2 < -1e-9 * scale * scale
        out = np.zeros(len(self.ptr) - 1, dtype=bool)
        out[self.face_of_tri[bad]] = True
        return out

    def update(self, z: np.ndarray) -> bool:
        """Re-triangulate the faces that folded for positions ``z``; whether any changed."""
        bad = self.folded(z) & ~self.stuck
        if not bad.any():
            return False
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
        self._bent_runs: dict[bytes, Runs] = {}
        self._tables: dict[int, tuple] = {}  # id(runs) -> (runs, gather, flags)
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
        self.set_points(layer.points, check=False)

    def _own(self, obj):
        self._objs.append(obj)
        return obj

    def _make_runs(self, runs: Runs) -> None:
        """Use ``runs``: their gather table and flags (cached per runs object), and buffers
        large enough (kept when they are)."""
        self.runs = runs
        bands = self.stroke.kind == "bands"
        cached = self._tables.get(id(runs))
        if cached is None or cached[0] is not runs:
            gather = run_gather(runs, bands)
            nfill = len(self.stroke.fills)
            flags = run_flags(runs, self.layer.strand_fill if bands else None, nfill)
            cached = (runs, gather, flags)
            self._tables[id(runs)] = cached
        _, self.gather, flags = cached
        self.count = runs.count
        need = max(8 * self.gather.size, 8)
        if self.run_buf is None or self.run_buf.size < need:
            for obj in (self.run_vao, self.run_buf, self.flag_buf):
                if obj is not None:
                    self._objs.remove(obj)
                    obj.release()
            self.run_buf = self._own(self.ctx.buffer(reserve=need))
            self.flag_buf = self._own(self.ctx.buffer(reserve=max(4 * len(flags), 4)))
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
            if check:  # bends where the layer's runs go straight: other runs (cached per set)
                base = self.layer.runs
                bent = np.flatnonzero(bent_vertices(base, self.layer.net.ids, points))
                key = bent.tobytes()
                if key != self._bent_key:
                    runs = self._bent_runs.get(key)
                    if runs is None:
                        extra = base.boundary.copy()
                        extra[bent] = True
                        runs = build_runs(self.layer.net, extra) if len(bent) else base
                        if len(self._bent_runs) >= 8:
                            old = self._bent_runs.pop(next(iter(self._bent_runs)))
                            self._tables.pop(id(old), None)
                        self._bent_runs[key] = runs
                    self._bent_key = key
                    self._make_runs(runs)
            if self.count:
                self.run_buf.write(np.take(rel, self.gather).tobytes())
        if self.faces is not None:
            z = points[self.faces.ids]
            if self.triangles.update(z):
                self.fill_ibo.write(self.triangles.tri.astype(np.uint32).tobytes())
            self.fill_pos.write(rel[self.faces.ids].tobytes())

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
