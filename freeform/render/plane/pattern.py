"""The pattern layer: strands, crossings and faces drawn from one point table per frame.

Everything combinatorial is fixed per structure and uploaded once: the straight runs of the
strands (``runs.py``) with their joints and cuts as point ids, and the faces with their
triangulation and colours. A frame supplies only the point table (``(T,) complex128``, the
engine's ``geometry.points``); ``_PreparedPattern.set_frame`` gathers the coordinates each run
and each face vertex needs (float32, relative to the scene's anchor) and uploads them, nothing
else.

Drawing, first to last, straight onto the target (no intermediate buffers, which cost more
than the drawing itself on a software renderer):

1. faces: triangles in their colours (``fill.vert`` / ``fill.frag``). Their edges lie on the
   strands, which cover them where the strokes are wide, but not where a line is a pixel and
   a face is the line's colour (a star in the outline colour): a layer with faces asks for
   multisampling (``needs_msaa``), which smooths their edges; faces sharing an edge split its
   samples exactly, so nothing shows between them. Faces whose colour is fully transparent (a
   palette class equal to the background) are not drawn at all.
2. strokes: one instance per run (``pattern.vert`` / ``pattern.frag``), lines or interlaced
   bands. A joint is split exactly between its two runs, so nothing is drawn twice. Lines whose
   strands overlap one another or whose colour is translucent (``StrokeStyle.united``) are
   drawn into the coverage buffer first (``COVERAGE 1``, MAX blending) and coloured onto the
   target once (``composite.frag``): a second pass, only where it is needed.

A frame of the ``deviation`` style also brings new face colours (``set_frame``): one float32
buffer write, like the coordinates.

Faces and their triangulation: ``faces.py``; the runs' instance tables: ``instances.py``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import partial
from typing import Literal

import moderngl
import numpy as np

from freeform.render.errors import RenderError
from freeform.render.gl.target import Frame, set_uniform
from freeform.render.plane.copies import Copies
from freeform.render.plane.instances import quad_indices, split_rows
from freeform.render.plane.runs import CLIP_SLOTS, Runs, StrandNet, bent_vertices, build_runs
from freeform.render.plane.tables import layer_tables, width_factors, write_by_rows, write_triangles
from freeform.render.plane.thin_bands import ThinBands
from freeform.render.scene.faces import FaceFill
from freeform.render.scene.records import CAPS, Color, premultiplied, rgba
from freeform.render.style.band_widths import band_widths_px

#: fill colours a band layer can hold (pattern.frag's MAX_FILLS)
MAX_FILLS = 64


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
    units : 'world' (every length above in world units) or 'px' (lines only: ``half_width`` in
            pixels, the same at every zoom)
    unite : lines only: unite the layer's strokes before colouring them (a coverage pass), as
            for a translucent colour; for strands that overlap one another (lone segments,
            outlines of neighbouring polygons), whose edges would otherwise darken where they
            pile up. Strands of a design meet only at crossings and need not.
    min_px : the thinnest a band's outline or a line is drawn, in device pixels, at any zoom
             (a look's ``min_outline_px``): an outline of 0.05 ℓ is under a pixel at the
             default size and would fade to a grey; it keeps its width in world units above.
             A band narrower than the ribbon this needs is widened or drawn as a line
             (``band_widths_px``).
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
    units: Literal["world", "px"] = "world"
    unite: bool = False
    min_px: float = 0.0

    def __post_init__(self) -> None:
        if self.units not in ("world", "px") or (self.units == "px" and self.kind != "lines"):
            raise ValueError(f"units must be 'world' (or 'px' for lines), not {self.units!r}")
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
        if not (np.isfinite(self.min_px) and self.min_px >= 0):
            raise ValueError(f"min_px must be >= 0, got {self.min_px}")
        if not 1 <= len(self.fills) <= MAX_FILLS:
            raise ValueError(f"bands take 1 to {MAX_FILLS} fill colours, got {len(self.fills)}")
        for c in (self.color, self.outline_color, *self.fills):
            rgba(c)

    def half_width_px(self, px_per_world: float) -> float:
        """The half-width in pixels under a view's scale (a line: at least ``min_px / 2``)."""
        hw = self.half_width if self.units == "px" else self.half_width * px_per_world
        return max(hw, 0.5 * self.min_px) if self.kind == "lines" else hw

    def band_px(self, px_per_world: float) -> tuple[float, float, float]:
        """A band's ``(half_width, outline, gap)`` as drawn, in pixels, under a view's scale
        (``band_widths_px``: a ribbon with an outline of at least ``min_px``, or a line)."""
        s = px_per_world
        return band_widths_px(self.half_width * s, self.outline * s, self.gap * s, self.min_px)

    def outline_px(self, px_per_world: float) -> float:
        """A band's outline width in pixels under a view's scale (``band_px``): at least
        ``min_px`` (none stays none), at most the drawn half-width."""
        return self.band_px(px_per_world)[1]

    def band_cut_px(self, px_per_world: float) -> float:
        """``band_cut`` in pixels, at the drawn widths (``band_px``)."""
        w, o, gap = self.band_px(px_per_world)
        if self.gap_fill == "under":
            return w + gap
        return w - 0.5 * o if o > 0 else w

    def at_scale(self, px_per_world: float) -> StrokeStyle:
        """The style with the widths drawn at this scale, in world units (an SVG at its nominal
        size: the same widths as a PNG of that size); lines: at least ``min_px`` wide."""
        s = px_per_world
        if self.units == "px" or s <= 0 or not np.isfinite(s):
            return self
        if self.kind == "lines":
            return replace(self, half_width=self.half_width_px(s) / s)
        w, o, gap = self.band_px(s)
        return replace(self, half_width=w / s, outline=min(o / s, w / s), gap=gap / s)

    @property
    def united(self) -> bool:
        """Whether the strokes are united before they are coloured: lines with ``unite`` or in a
        colour with alpha < 1 (crossings of different strands would otherwise blend twice)."""
        return self.kind == "lines" and (self.unite or rgba(self.color)[3] < 1.0)

    @property
    def band_cut(self) -> float:
        """Half-width of the strip cut from the *band* (not its core) at an under-crossing."""
        w = self.half_width
        if self.gap_fill == "under":
            return w + self.gap
        # inside the over band's outline: hidden whichever band is drawn first
        return w - 0.5 * self.outline if self.outline > 0 else w


@dataclass(frozen=True, eq=False)
class PatternLayer:
    """Strands (as ``StrandNet`` + ``Runs``), optional faces, and this frame's point table.

    points : (T,) complex128 — the point table all ids index
    stroke : how strands are drawn (None: faces only)
    faces : filled faces under the strokes (None: none)
    strand_fill : (S,) int64 band fill index per strand (None: 0 for all)
    width_scale : (T,) float64 bands: a factor on the half-width, outline and gap at every
                  point of the table, interpolated along each run (``--band-width local``;
                  None: 1 everywhere). Fixed per structure, like the ids.
    copies : (K,) complex128 a wallpaper's period drawn once per lattice translation, as GL
             instances (``render.wallpaper.stamped``; the prepared layer's ``set_copies`` changes
             them per tile); None: drawn once, as it is
    """

    net: StrandNet
    runs: Runs
    points: np.ndarray
    stroke: StrokeStyle | None = None
    faces: FaceFill | None = None
    strand_fill: np.ndarray | None = None
    width_scale: np.ndarray | None = None
    copies: np.ndarray | None = None

    @property
    def needs_msaa(self) -> bool:
        """Faces are triangles whose edges only multisampling smooths: a layer with visible
        faces asks for it (strokes compute their own exact coverage either way)."""
        return self.faces is not None and bool(self.faces.visible_mask().any())

    def bounds(self) -> tuple[float, float, float, float] | None:
        """World bounds of the strands grown by the stroke's half-width (None when empty)."""
        ids = self.net.ids
        if self.faces is not None:
            ids = np.concatenate([ids, self.faces.ids])
        if not len(ids):
            return None
        z = self.points[ids]
        st = self.stroke
        grow = st.half_width if st is not None and st.units == "world" else 0.0
        return (
            float(z.real.min() - grow),
            float(z.imag.min() - grow),
            float(z.real.max() + grow),
            float(z.imag.max() + grow),
        )

    def pad_px(self) -> float:
        """Pixels to keep free around the bounds: a half-width given in pixels."""
        st = self.stroke
        return st.half_width if st is not None and st.units == "px" else 0.0

    def with_points(self, points: np.ndarray) -> PatternLayer:
        """The same layer for another frame's point table."""
        return replace(self, points=np.asarray(points, dtype=np.complex128))

    def with_frame(self, points: np.ndarray, colors: np.ndarray | None = None) -> PatternLayer:
        """The same layer for another frame's point table and (if given) face colours."""
        faces = self.faces
        if colors is not None and faces is not None:
            faces = FaceFill(faces.ptr, faces.ids, colors)
        return replace(self, points=np.asarray(points, dtype=np.complex128), faces=faces)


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


# --------------------------------------------------------------------------------- GPU ---

_BAND_DYN = "4f 4f " + " ".join(["4f"] * CLIP_SLOTS) + "/i"
_BAND_ATTRS = ("a_ab", "a_nbr", *(f"a_clip{k}" for k in range(CLIP_SLOTS)))
_LINE_DYN = "4f 4f/i"
_LINE_ATTRS = ("a_ab", "a_nbr")


def stroke_uniforms(prog, st: StrokeStyle, scale: float) -> None:
    """The stroke programs' uniforms for ``st`` at ``scale`` pixels per world unit (the plane's
    pattern layers and the globe's, ``render.globe.draw``)."""
    set_uniform(prog, "u_half_width_px", st.half_width_px(scale))
    set_uniform(prog, "u_miter_limit", float(st.miter_limit))
    if st.kind == "bands":
        set_uniform(prog, "u_cap", CAPS["butt"])
        set_uniform(prog, "u_outline_px", st.outline * scale)
        set_uniform(prog, "u_min_px", float(st.min_px))
        set_uniform(prog, "u_gap_px", st.gap * scale)
        set_uniform(prog, "u_gap_under", int(st.gap_fill == "under"))
        set_uniform(prog, "u_outline_color", premultiplied(st.outline_color))
        if "u_fills" in prog:
            fills = np.zeros((MAX_FILLS, 4), dtype=np.float32)
            fills[: len(st.fills)] = [premultiplied(c) for c in st.fills]
            prog["u_fills"].write(fills.tobytes())
        set_uniform(prog, "u_fill_count", len(st.fills))
    else:
        set_uniform(prog, "u_cap", CAPS[st.cap])
        set_uniform(prog, "u_color", premultiplied(st.color))


class _PreparedPattern(Copies, ThinBands):
    """A ``PatternLayer`` on the GPU; ``set_frame`` / ``set_points`` upload another frame's
    coordinates (and face colours), nothing else."""

    def __init__(
        self,
        renderer,
        layer: PatternLayer,
        anchor: tuple[float, float],
        tables=None,
        one_frame: bool = False,
    ):
        # tables: the ``render.plane.tables.LayerTables``, computed beforehand (off the render
        # thread) or None; one_frame: an image of the layer's own points only (see
        # drop_frame_tables)
        own = tables is None  # tables made here: their triangulation is ours (no copy)
        tables = layer_tables(layer) if own else tables
        gather, flags, k, faces = tables.gather, tables.flags, tables.k, tables.faces
        keep, fov = tables.keep, tables.face_of_vertex
        triangles = None if faces is None else tables._triangles if own else tables.triangles
        del tables  # (one frame: the base rows go as soon as they are split, before any buffer)
        self.ctx = renderer.ctx
        self.layer = layer
        self.anchor = complex(anchor[0], anchor[1])
        self._objs: list = []
        self._dropped = False
        self.stroke = layer.stroke
        self.run_vao = self.run_buf = self.flag_buf = self.k_buf = None
        self.fill_vao = self.fill_pos = None
        # instancing hooks (render.wallpaper.stamped): the copies' translations, drawn as GL
        # instances
        self.copies = self.copy_buf = self.run_ibo = None
        self._copies_px = None  # the view scale the copy buffer was written for
        copies = {}
        if layer.copies is not None:
            copies = {"COPIES": 1}
            self.copy_buf = self._own(self.ctx.buffer(reserve=8))
            self.set_copies(layer.copies)
        self.runs = layer.runs
        self._bent_key = b""  # the bent vertices (beyond the layer's runs) of the runs in use
        self._bent_tables: dict[bytes, tuple] = {}  # bent vertices -> (gather, flags)
        if self.stroke is not None:
            bands = self.stroke.kind == "bands"
            self.union = self.stroke.united
            variant = {"BANDS": int(bands), "COVERAGE": int(self.union), **copies}
            self.prog = renderer.program("pattern.vert", "pattern.frag", variant)
            if self.union:
                self.comp = renderer.program("fullscreen.vert", "composite.frag", {})
            self._base = (gather, flags)
            if one_frame:
                bent = np.flatnonzero(bent_vertices(layer.runs, layer.net.ids, layer.points))
                if len(bent):  # (k: made for the split rows)
                    gather, flags = split_rows(layer.net, layer.runs, gather, flags, bent)
                    k = None
                self._bent_key, self._base = bent.tobytes(), None
            self._use_tables(gather, flags, k)
        self.faces, self._face_keep = faces, keep
        if self.faces is not None:
            self.fill_prog = renderer.program("fill.vert", "fill.frag", copies)
            self._face_of_vertex = fov
            self.fill_col = self._own(self.ctx.buffer(reserve=max(16 * len(fov), 16)))
            write_by_rows(self.fill_col, partial(self._vertex_colors, faces.colors), len(fov))
            self.triangles = triangles
            self._tri_count = len(self.triangles.tri)  # fixed: m − 2 slots a face
            self.fill_pos = self._own(self.ctx.buffer(reserve=max(8 * len(self.faces.ids), 8)))
            self.fill_ibo = self._own(
                self.ctx.buffer(reserve=max(12 * len(self.triangles.tri), 12))
            )
            write_triangles(self.fill_ibo, self.triangles.tri)
            self.fill_vao = self._own(
                self.ctx.vertex_array(
                    self.fill_prog,
                    [
                        (self.fill_pos, "2f", "a_pos"),
                        (self.fill_col, "4f", "a_color"),
                        *self._copy_attr(),
                    ],
                    index_buffer=self.fill_ibo,
                    index_element_size=4,
                )
            )
        del gather, flags, k, faces, fov, triangles  # on the GPU now (and in self.gather ...)
        if not one_frame:
            return self.set_points(layer.points, check=True)
        self._upload(np.asarray(layer.points, dtype=np.complex128))  # (split above)
        self.drop_frame_tables()

    def drop_frame_tables(self) -> None:
        """Free the tables only another frame's upload needs (gather rows, bent splits, the
        triangulation following the points; ~0.9 GB at 100,000 points): no set_frame after."""
        self._dropped = True
        self.gather = self._base = self.triangles = self._face_of_vertex = None
        self._bent_tables = {}

    def _own(self, obj):
        self._objs.append(obj)
        return obj

    def _use_tables(self, gather: np.ndarray, flags: np.ndarray, k=None) -> None:
        """Draw these instance tables from now on (buffers kept while large enough)."""
        self.gather = gather
        self.count = len(gather)
        need = max(8 * gather.size, 8)
        if self.run_buf is None or self.run_buf.size < need:
            for obj in (self.run_vao, self.run_buf, self.flag_buf, self.k_buf):
                if obj is not None:
                    self._objs.remove(obj)
                    obj.release()
            # room for a few split runs, so that fallbacks coming and going do not reallocate
            need = int(need * 1.02) + 8 * gather.shape[1] * 64
            per = 1 if self.copy_buf is None else 4  # vertex rows a run (instanced: 4)
            self.run_buf = self._own(self.ctx.buffer(reserve=per * need))
            self.flag_buf = self._own(self.ctx.buffer(reserve=per * need // (2 * gather.shape[1])))
            bands = self.stroke.kind == "bands"
            fmt, attrs = (_BAND_DYN, _BAND_ATTRS) if bands else (_LINE_DYN, _LINE_ATTRS)
            d = "/i" if per == 1 else "/v"
            buffers = [
                (self.run_buf, fmt.replace("/i", d), *attrs),
                (self.flag_buf, "1i" + d, "a_flags"),
            ]
            if bands:  # the local width factor at each run's ends
                self.k_buf = self._own(self.ctx.buffer(reserve=per * need // gather.shape[1]))
                buffers.append((self.k_buf, "2f" + d, "a_k"))
            ibo = {}
            if per == 4:  # two triangles a run over its 4 vertex rows
                self.run_ibo = self._own(self.ctx.buffer(reserve=6 * need // gather.shape[1]))
                ibo = {"index_buffer": self.run_ibo, "index_element_size": 4}
            self.run_vao = self._own(
                self.ctx.vertex_array(self.prog, buffers + self._copy_attr(), **ibo)
            )
        if len(flags):
            self.flag_buf.write(self._per_vertex(flags))
        if self.run_ibo is not None and len(flags):
            self.run_ibo.write(quad_indices(len(flags)))
        if self.stroke.kind == "bands" and len(gather):
            k = width_factors(self.layer, gather) if k is None else k
            self.k_buf.write(self._per_vertex(k))

    def _vertex_colors(self, colors: np.ndarray, lo: int = 0, hi: int | None = None):
        """Premultiplied float32 colour of every face vertex (faces premultiplied first: one
        row per face, then gathered), or of face vertices ``lo … hi − 1``."""
        col = np.asarray(colors, dtype=np.float32).reshape(-1, 4).copy()
        col[:, :3] *= col[:, 3:]
        return np.take(col, self._face_of_vertex[lo:hi], axis=0)

    def set_frame(self, points: np.ndarray, colors=None, check: bool = True) -> bool:
        """Upload another frame: coordinates (``set_points``) and, if given, new face colours
        ``(G, 4)`` (one per face of the layer). False, with nothing uploaded, when the new
        colours hide or show other faces than the prepared ones (prepare the layer anew)."""
        if colors is not None and self._face_keep is not None:
            colors = np.asarray(colors, dtype=np.float64).reshape(-1, 4)
            keep = (colors[:, 3] > 0) & (np.diff(self.layer.faces.ptr) >= 3)
            if not np.array_equal(keep, self._face_keep):
                return False
            if self.faces is not None:
                self.fill_col.write(self._vertex_colors(colors[keep]))
        self.set_points(points, check)
        return True

    def set_points(self, points: np.ndarray, check: bool = True) -> None:
        """Upload the coordinates of another frame (``points (T,) complex128``).

        check : look for strands bent where they should run straight (call it when the engine
        reports filler fallbacks) and re-triangulate folded faces.
        """
        if self._dropped:
            raise RenderError("this layer was prepared for one frame (drop_frame_tables)")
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
        self._upload(points, rel)

    def _upload(self, points: np.ndarray, rel: np.ndarray | None = None) -> None:
        """The coordinates of the runs in use and of the faces, to their buffers."""
        if rel is None:
            rel = (points - self.anchor).astype(np.complex64)
        if self.stroke is not None and self.count:  # numpy arrays go to GL as they are
            rows = lambda lo, hi: self._per_vertex(np.take(rel, self.gather[lo:hi]))  # noqa: E731
            step = 1 << 20 if self.copy_buf is None else self.count  # (copies: per_vertex)
            write_by_rows(self.run_buf, rows, self.count, step)
        if self.faces is not None:
            zf = rel[self.faces.ids]
            if self.triangles.update(zf, lambda: points[self.faces.ids]):
                write_triangles(self.fill_ibo, self.triangles.tri)
            self.fill_pos.write(zf)

    def draw(self, renderer, frame: Frame) -> None:
        renderer.begin_composite(frame)
        if self.faces is not None:
            renderer.set_view_uniforms(self.fill_prog, frame)
            n = 3 * self._tri_count
            if self.copy_buf is None:
                self.fill_vao.render(moderngl.TRIANGLES, vertices=n)
            elif self._write_copies(frame.view.scale):
                self.fill_vao.render(moderngl.TRIANGLES, vertices=n, instances=len(self.copies))
        if self.stroke is None or not self.count:
            return
        st, scale = self.stroke, frame.view.scale
        if self._thin(scale):
            self._draw_thin_bands(renderer, frame)
            return
        prog = self.prog
        renderer.set_view_uniforms(prog, frame)
        stroke_uniforms(prog, st, scale)
        if not self.union:
            self._render_runs(self.run_vao, frame)
            return
        # a translucent colour: unite the strokes in the coverage buffer, colour them once
        renderer.begin_coverage(frame, 1)
        self._render_runs(self.run_vao, frame)
        renderer.begin_composite(frame)
        set_uniform(self.comp, "u_color", premultiplied(st.color))
        renderer.composite(self.comp, frame)

    def release(self) -> None:
        for obj in reversed(self._objs):
            obj.release()
        self._objs = []
