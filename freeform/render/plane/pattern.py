"""The pattern layer on the GPU: strands, crossings and faces drawn from one point table per frame.

Everything combinatorial is fixed per structure and uploaded once: the straight runs of the
strands (``runs.py``) with their joints and cuts as point ids, and the faces with their
triangulation and colours. A frame supplies only the point table (``(T,) complex128``, the
engine's ``geometry.points``); ``PreparedPattern.set_frame`` gathers the coordinates each run
and each face vertex needs (float32, relative to the scene's anchor) and uploads them, nothing
else.

A ``PreparedPattern`` joins three parts, each owning its GL objects:

- ``StrokeBuffers``: one instance row per run (``instances.run_gather``, ``run_flags``), the
  stroke program and, for thin bands, the line pass (``thin_bands.ThinBands``); it follows the
  frames' bends (strands split where the engine's filler fallback bent them, ``split_rows``);
- ``FaceBuffers``: the visible faces' vertices, colours and triangles (``scene.faces``);
- how the layer is instanced (``copies``): drawn once, or a wallpaper's period once per copy.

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

The layer record: ``layer.py``; faces and their triangulation: ``scene/faces.py``; the runs'
instance tables: ``instances.py``, computed before the upload by ``tables.py``.
"""

from __future__ import annotations

from contextlib import contextmanager
from dataclasses import replace
from functools import partial

import numpy as np

from freeform.render.errors import RenderError
from freeform.render.gl.target import Frame, set_uniform
from freeform.render.plane.copies import DrawnOnce, PeriodCopies
from freeform.render.plane.instances import quad_indices, split_rows
from freeform.render.plane.layer import PatternLayer
from freeform.render.plane.runs import CLIP_SLOTS, bent_vertices
from freeform.render.plane.tables import layer_tables, width_factors, write_by_rows, write_triangles
from freeform.render.plane.thin_bands import ThinBands
from freeform.render.scene.faces import FaceFill, FaceTriangles
from freeform.render.scene.records import CAPS, premultiplied
from freeform.render.style.stroke import MAX_FILLS, StrokeStyle

_BAND_DYN = "4f 4f " + " ".join(["4f"] * CLIP_SLOTS) + "/i"
_BAND_ATTRS = ("a_ab", "a_nbr", *(f"a_clip{k}" for k in range(CLIP_SLOTS)))
_LINE_DYN = "4f 4f/i"
_LINE_ATTRS = ("a_ab", "a_nbr")
#: bent-vertex splits of the run tables kept per layer (a frame's fallback set comes and goes)
BENT_TABLES = 8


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


class StrokeBuffers:
    """A layer's strokes on the GPU: the run rows in use (``gather (R, C)`` point ids, ``count``
    runs), their buffers and vertex array, the stroke program, and the thin-band pass.

    ``use_tables`` switches to other rows (keeping the buffers while they are large enough),
    ``follow_bends`` to the rows split where a frame bends strands, ``upload`` writes a frame's
    coordinates and ``draw`` draws. ``base``: the layer's own rows ``(gather, flags)`` that bends
    are split from (None: drawn for one frame only).
    """

    def __init__(self, renderer, layer: PatternLayer, instancing, rows, base, bent_key: bytes):
        self.ctx = renderer.ctx
        self.layer = layer
        self.stroke = layer.stroke
        self.instancing = instancing
        self.thin = ThinBands()
        self.united = self.stroke.united
        variant = {"BANDS": int(self.bands), "COVERAGE": int(self.united), **instancing.defines}
        self.prog = renderer.program("pattern.vert", "pattern.frag", variant)
        self.comp = None
        if self.united:
            self.comp = renderer.program("fullscreen.vert", "composite.frag", {})
        self.vao = self.buf = self.flag_buf = self.k_buf = self.ibo = None
        self.gather: np.ndarray | None = None
        self.count = 0
        self.base = base
        self.bent_key = bent_key  # the bent vertices (beyond the layer's runs) of the rows in use
        self._bent_tables: dict[bytes, tuple] = {}  # bent vertices -> (gather, flags)
        self.use_tables(*rows)

    @property
    def bands(self) -> bool:
        return self.stroke.kind == "bands"

    def use_tables(self, gather: np.ndarray, flags: np.ndarray, k=None) -> None:
        """Draw these instance rows from now on (``k``: their local width factors, bands;
        None: computed)."""
        self.gather = gather
        self.count = len(gather)
        need = max(8 * gather.size, 8)
        # every buffer is sized per vertex row (rows_per_run of them a run), so the room is
        # the id buffer's size over that: comparing it with ``need`` alone let split runs
        # outgrow the flag and width buffers beside it
        if self.buf is None or self.buf.size < self.instancing.rows_per_run * need:
            self._allocate(need, gather.shape[1])
        per_vertex = self.instancing.per_vertex
        if len(flags):
            self.flag_buf.write(per_vertex(flags))
        if self.ibo is not None and len(flags):
            self.ibo.write(quad_indices(len(flags)))
        if self.bands and len(gather):
            k = width_factors(self.layer, gather) if k is None else k
            self.k_buf.write(per_vertex(k))

    def _allocate(self, need: int, cols: int) -> None:
        """Buffers and a vertex array for about ``need`` bytes of rows of ``cols`` ids, with
        room for a few split runs, so that fallbacks coming and going do not reallocate."""
        for obj in (self.vao, self.buf, self.flag_buf, self.k_buf, self.ibo):
            if obj is not None:
                obj.release()
        need = int(need * 1.02) + 8 * cols * 64
        per, d = self.instancing.rows_per_run, self.instancing.divisor
        self.buf = self.ctx.buffer(reserve=per * need)
        self.flag_buf = self.ctx.buffer(reserve=per * need // (2 * cols))
        fmt, attrs = (_BAND_DYN, _BAND_ATTRS) if self.bands else (_LINE_DYN, _LINE_ATTRS)
        buffers = [(self.buf, fmt.replace("/i", d), *attrs), (self.flag_buf, "1i" + d, "a_flags")]
        if self.bands:  # the local width factor at each run's ends
            self.k_buf = self.ctx.buffer(reserve=per * need // cols)
            buffers.append((self.k_buf, "2f" + d, "a_k"))
        ibo = {}
        if per == 4:  # two triangles a run over its 4 vertex rows
            self.ibo = self.ctx.buffer(reserve=6 * need // cols)
            ibo = {"index_buffer": self.ibo, "index_element_size": 4}
        attributes = buffers + self.instancing.attributes()
        self.vao = self.ctx.vertex_array(self.prog, attributes, **ibo)

    def follow_bends(self, points: np.ndarray) -> None:
        """Split the runs where ``points`` bend strands that should run straight (the rows of
        each set of bent vertices made once and kept, the last ``BENT_TABLES``)."""
        base = self.layer.runs
        bent = np.flatnonzero(bent_vertices(base, self.layer.net.ids, points))
        key = bent.tobytes()
        if key == self.bent_key:
            return
        tables = self._bent_tables.get(key)
        if tables is None:
            tables = split_rows(self.layer.net, base, *self.base, bent)
            if len(self._bent_tables) >= BENT_TABLES:
                self._bent_tables.pop(next(iter(self._bent_tables)))
            self._bent_tables[key] = tables
        self.bent_key = key
        self.use_tables(*tables)

    def upload(self, rel: np.ndarray) -> None:
        """The coordinates of the rows in use (``rel (T,) complex64``: the point table
        relative to the anchor), gathered a slice at a time."""
        per_vertex = self.instancing.per_vertex
        rows = lambda lo, hi: per_vertex(np.take(rel, self.gather[lo:hi]))  # noqa: E731
        step = 1 << 20 if self.instancing.rows_per_run == 1 else self.count
        write_by_rows(self.buf, rows, self.count, step)

    def draw(self, renderer, frame: Frame) -> None:
        """The strokes onto the target: thin bands as lines, else the stroke program, united
        in the coverage buffer first for a translucent colour (crossings do not darken)."""
        st, scale, inst = self.stroke, frame.view.scale, self.instancing
        if self.thin.wanted(st, self.layer.width_scale, scale):
            self.thin.draw(renderer, frame, self)
            return
        renderer.set_view_uniforms(self.prog, frame)
        stroke_uniforms(self.prog, st, scale)
        if not self.united:
            inst.draw_runs(self.vao, self.count, scale)
            return
        renderer.begin_coverage(frame, 1)
        inst.draw_runs(self.vao, self.count, scale)
        renderer.begin_composite(frame)
        set_uniform(self.comp, "u_color", premultiplied(st.color))
        renderer.composite(self.comp, frame)

    @contextmanager
    def finer(self, k: float):
        """Draw ``k`` times finer than the image's pixels while inside (a period texture): a
        width held at a device pixel is ``k`` texels, bands are lines where the image's are."""
        st = self.stroke
        self.stroke = replace(
            st,
            min_px=k * st.min_px,
            half_width=k * st.half_width if st.units == "px" else st.half_width,
        )
        self.thin.fineness = k
        try:
            yield
        finally:
            self.stroke, self.thin.fineness = st, 1.0

    def drop_frame_tables(self) -> None:
        self.gather = self.base = None
        self._bent_tables = {}

    def objects(self) -> list:
        """The GL objects it owns (programs are the renderer's)."""
        own = [self.vao, self.buf, self.flag_buf, self.k_buf, self.ibo]
        return [o for o in own if o is not None] + self.thin.objects()

    def release(self) -> None:
        self.thin.release()
        for obj in reversed(self.objects()):
            obj.release()
        self.vao = self.buf = self.flag_buf = self.k_buf = self.ibo = None


class FaceBuffers:
    """A layer's visible faces on the GPU: ``fill`` (their ``FaceFill``), the face of every face
    vertex, a triangulation that follows the points (``FaceTriangles``), and the buffers of
    vertex positions (``pos``), premultiplied colours and triangle indices (``ibo``)."""

    def __init__(self, renderer, fill: FaceFill, face_of_vertex, triangles, instancing) -> None:
        ctx = renderer.ctx
        self.fill = fill
        self.instancing = instancing
        self.prog = renderer.program("fill.vert", "fill.frag", instancing.defines)
        self.face_of_vertex = face_of_vertex
        self.col = ctx.buffer(reserve=max(16 * len(face_of_vertex), 16))
        write_by_rows(self.col, partial(self._vertex_colors, fill.colors), len(face_of_vertex))
        self.triangles: FaceTriangles | None = triangles
        self.tri_count = len(triangles.tri)  # fixed: m − 2 slots a face
        self.pos = ctx.buffer(reserve=max(8 * len(fill.ids), 8))
        self.ibo = ctx.buffer(reserve=max(12 * len(triangles.tri), 12))
        write_triangles(self.ibo, triangles.tri)
        self.vao = ctx.vertex_array(
            self.prog,
            [(self.pos, "2f", "a_pos"), (self.col, "4f", "a_color"), *instancing.attributes()],
            index_buffer=self.ibo,
            index_element_size=4,
        )

    def _vertex_colors(self, colors: np.ndarray, lo: int = 0, hi: int | None = None):
        """Premultiplied float32 colour of every face vertex (faces premultiplied first: one
        row per face, then gathered), or of face vertices ``lo … hi − 1``."""
        col = np.asarray(colors, dtype=np.float32).reshape(-1, 4).copy()
        col[:, :3] *= col[:, 3:]
        return np.take(col, self.face_of_vertex[lo:hi], axis=0)

    def recolor(self, colors: np.ndarray) -> None:
        """New colours ``(G', 4)`` straight alpha, one per visible face."""
        self.col.write(self._vertex_colors(colors))

    def upload(self, rel: np.ndarray, points: np.ndarray) -> None:
        """The face vertices of a frame (``rel``: relative to the anchor, complex64;
        ``points``: float64, for faces that fold and are triangulated anew)."""
        ids = self.fill.ids
        zf = rel[ids]
        if self.triangles.update(zf, lambda: points[ids]):
            write_triangles(self.ibo, self.triangles.tri)
        self.pos.write(zf)

    def draw(self, renderer, frame: Frame) -> None:
        renderer.set_view_uniforms(self.prog, frame)
        self.instancing.draw_faces(self.vao, 3 * self.tri_count, frame.view.scale)

    def drop_frame_tables(self) -> None:
        self.triangles = self.face_of_vertex = None

    def objects(self) -> list:
        return [self.col, self.pos, self.ibo, self.vao]

    def release(self) -> None:
        for obj in reversed(self.objects()):
            obj.release()


class PreparedPattern:
    """A ``PatternLayer`` on the GPU; ``set_frame`` / ``set_points`` upload another frame's
    coordinates (and face colours), nothing else.

    tables : the layer's ``render.plane.tables.LayerTables``, computed beforehand (off the
    render thread) or None (computed here); one_frame : an image of the layer's own points
    only (see ``drop_frame_tables``). ``strokes`` / ``faces``: its ``StrokeBuffers`` and
    ``FaceBuffers`` (None: no stroke, no visible face); ``instancing``: ``copies.DrawnOnce``
    or, for a layer with ``copies``, ``copies.PeriodCopies``.
    """

    def __init__(
        self,
        renderer,
        layer: PatternLayer,
        anchor: tuple[float, float],
        tables=None,
        one_frame: bool = False,
    ):
        own = tables is None  # tables made here: their triangulation is ours (no copy)
        tables = layer_tables(layer) if own else tables
        rows = None if layer.stroke is None else _first_rows(layer, tables, one_frame)
        fill, keep, fov = tables.faces, tables.keep, tables.face_of_vertex
        triangles = None if fill is None else tables.triangulation(copy=not own)
        del tables  # (one frame: the base rows go as soon as they are split, before any buffer)
        self.layer = layer
        self.anchor = complex(anchor[0], anchor[1])
        self._dropped = False
        self.instancing = DrawnOnce()
        if layer.copies is not None:
            self.instancing = PeriodCopies(renderer.ctx, layer.copies)
        self.strokes = None
        if rows is not None:
            self.strokes = StrokeBuffers(renderer, layer, self.instancing, *rows)
        self._face_keep = keep  # which of the layer's faces are drawn (a frame's colours)
        self.faces = None
        if fill is not None:
            self.faces = FaceBuffers(renderer, fill, fov, triangles, self.instancing)
        del rows, fill, fov, triangles  # on the GPU now (and in the parts' tables)
        if not one_frame:
            return self.set_points(layer.points, check=True)
        self._upload(np.asarray(layer.points, dtype=np.complex128))  # (split above)
        self.drop_frame_tables()

    @property
    def stroke(self) -> StrokeStyle | None:
        """The stroke drawn (None: faces only)."""
        return None if self.strokes is None else self.strokes.stroke

    @property
    def count(self) -> int:
        """Run instances drawn (0 without a stroke)."""
        return 0 if self.strokes is None else self.strokes.count

    @property
    def triangles(self) -> FaceTriangles | None:
        """The faces' triangulation, following the points (None: no visible face)."""
        return None if self.faces is None else self.faces.triangles

    @property
    def copies(self) -> np.ndarray | None:
        """(K,) complex the lattice translations drawn (None: a layer drawn once)."""
        return self.instancing.copies

    def set_copies(self, copies: np.ndarray) -> None:
        """Draw the layer once per lattice translation in ``copies`` ((K,) complex) from now on
        (a layer prepared with ``copies``)."""
        if not isinstance(self.instancing, PeriodCopies):
            raise RenderError("set_copies: this layer was prepared without copies")
        self.instancing.set(copies)

    @contextmanager
    def finer(self, k: float):
        """Draw ``k`` times finer than an image's pixels while inside (``StrokeBuffers.finer``:
        the period texture of ``render.wallpaper.period_texture``)."""
        if self.strokes is None:
            yield
            return
        with self.strokes.finer(k):
            yield

    def drop_frame_tables(self) -> None:
        """Free the tables only another frame's upload needs (gather rows, bent splits, the
        triangulation following the points; ~0.9 GB at 100,000 points): no set_frame after."""
        self._dropped = True
        for part in (self.strokes, self.faces):
            if part is not None:
                part.drop_frame_tables()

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
                self.faces.recolor(colors[keep])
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
        if self.strokes is not None and (check or self.strokes.bent_key):
            self.strokes.follow_bends(points)  # bends where the runs go straight: split
        self._upload(points, rel)

    def _upload(self, points: np.ndarray, rel: np.ndarray | None = None) -> None:
        """The coordinates of the runs in use and of the faces, to their buffers."""
        if rel is None:
            rel = (points - self.anchor).astype(np.complex64)
        if self.strokes is not None and self.strokes.count:  # numpy arrays go to GL as they are
            self.strokes.upload(rel)
        if self.faces is not None:
            self.faces.upload(rel, points)

    def draw(self, renderer, frame: Frame) -> None:
        renderer.begin_composite(frame)
        if self.faces is not None:
            self.faces.draw(renderer, frame)
        if self.strokes is not None and self.strokes.count:
            self.strokes.draw(renderer, frame)

    def gl_objects(self) -> list:
        """Every GL object the layer owns (its parts' buffers and vertex arrays)."""
        parts = (self.instancing, self.strokes, self.faces)
        return [obj for part in parts if part is not None for obj in part.objects()]

    def release(self) -> None:
        for part in (self.faces, self.strokes, self.instancing):
            if part is not None:
                part.release()
        self.faces = self.strokes = None
        self.instancing = DrawnOnce()


def _first_rows(layer: PatternLayer, tables, one_frame: bool):
    """``((gather, flags, k), base, bent_key)``: the rows a layer's strokes start with. For one
    frame, its runs already split where its own points bend them and no base kept; else the
    layer's rows, which ``set_points`` splits as each frame asks."""
    gather, flags, k = tables.gather, tables.flags, tables.k
    if not one_frame:
        return (gather, flags, k), (gather, flags), b""
    bent = np.flatnonzero(bent_vertices(layer.runs, layer.net.ids, layer.points))
    if len(bent):  # (k: made for the split rows)
        gather, flags = split_rows(layer.net, layer.runs, gather, flags, bent)
        k = None
    return (gather, flags, k), None, bent.tobytes()


__all__ = ["FaceBuffers", "PreparedPattern", "StrokeBuffers", "stroke_uniforms"]
