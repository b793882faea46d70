"""A design on the sphere drawn as a globe on the GPU: the pattern layer's runs and faces
projected in the vertex shader (``pattern.vert`` with ``GLOBE 1``, ``globe_fill.vert``).

What is fixed per structure is made and uploaded once, as in the plane
(``render/plane/pattern.py``): the strands' runs with their joints and cuts as point ids, the faces
and their colours. A τ/θ frame takes the unit vectors (``update(points3)``: float32, 12 bytes a
coordinate; the faces' are uploaded then); a view (``render.globe.view.GlobeView``: rotation, eye
distance, zoom) is a handful of uniforms plus, per pass, the instances of the runs that show in it.

Runs are the plane's: strands are geodesic through edge midpoints and star crossings, so a
run (the stretch between two turns) is one great-circle arc, drawn as its chord (on a coarse
globe, where chords would sag by more than a pixel or two at the view's scale, long runs and
large faces are divided first: ``dense``, ``fill``). Its sag,
1 − cos(α/2) for an arc of α radians, was measured on ``sphere --points 300``: at most 0.98 px
(99 % under 0.59 px) on a globe of radius 331 px (1280×720); 0.30 px for 1,000 rosettes. A
zoom multiplies it; the segments themselves sag 0.02 px. (Every vertex a run end would cost
2.6 times as many instances, and the instances' triangles are what a software renderer pays
for.) Faces are triangulated in the tangent plane at their centroid (a chart that keeps their
orientation seen from outside) and drawn as flat chords too.

Drawing order (``draw``): the background; the back hemisphere (skipped when the look hides it,
and behind opaque faces, which cover the front hemisphere whole: filled, interlaced) as lines
only, in the line colour, a faint hint of the far side, drawn at half resolution into its own
texture with the strokes' ink (``back``: GL lines where they are thin, as in every live
view, the strokes where they are wide); the translucent body disk, which dims what lies behind
it and brings the back texture in under it (globe_body.frag), or, behind opaque faces, only its
ring at the rim; the front hemisphere in the look's style, lit a little less toward the horizon
(``SHADE``). Each pass is sent only the runs and face triangles with pixels on its side
(``cull``: the CPU picks them per view, a few hundred kilobytes of instances a frame),
keeps the pixels of its own side per fragment, and of the silhouette's disk (globe_side.glsl).
No multisampling (``globe_samples``). Lines are drawn straight onto the target (a translucent
line colour is not united first, as it is in the plane: crossings of a translucent globe darken;
the palettes' colours are opaque). The ``deviation`` style is drawn as ``filled`` with the face
colours a frame hands ``update`` (``render.globe.deviation.globe_face_colors``: the fillers'
faces by deviation).

Measured on llvmpipe (2 cores, ``sphere --points 300``, 1280×720, median of 40 turning frames,
before → after on the same quiet machine): lines with the back dimmed 37.7 → 17–19 ms (the cull
and the half-resolution back: 24.6; GL lines there: the rest), back hidden 17.6 → 12.5–13,
interlaced 32.2 → 24.5–27 (the cull), filled with 4× MSAA 43.8 → 20.5–23 without it (``freeform
bench``'s ``globe`` rows).
"""

from __future__ import annotations

from dataclasses import replace

import moderngl
import numpy as np

from freeform.engine.geometry import arc
from freeform.render.gl.target import Target, set_uniform
from freeform.render.globe.back import GlobeBack
from freeform.render.globe.cull import run_sides
from freeform.render.globe.dense import dense_strands, stroke_level
from freeform.render.globe.fill import GlobeFill, grown
from freeform.render.globe.view import GlobeView
from freeform.render.plane.instances import run_flags, run_gather
from freeform.render.plane.pattern import stroke_uniforms
from freeform.render.plane.runs import StrandNet, build_runs
from freeform.render.scene.faces import FaceFill
from freeform.render.scene.records import premultiplied
from freeform.render.style.look import Look
from freeform.render.style.resolved import ResolvedStyle, look_of, resolve_globe_style

#: how much darker the front hemisphere is at the horizon than at its centre (globe_side.glsl)
SHADE = 0.22
#: alpha of the body disk over the back hemisphere (look ``globe_back`` 'dim'); 'hide': opaque
BODY_ALPHA = 0.8
#: the body's ring where opaque faces cover the front (globe_body.vert): its width inside the
#: rim in px (the faces' chords fall short of the silhouette by their sag, under a pixel), and
#: its vertices (the shader's RING)
RING_PX, RING = 4.0, 256

_LINE_FMT, _LINE_ATTRS = "3f 3f 3f 3f/i", ("a_a3", "a_b3", "a_prev3", "a_next3")
_BAND_FMT, _BAND_ATTRS = "3f 3f 3f 3f 3f 3f/i", (*_LINE_ATTRS, "a_o03", "a_o13")


def globe_samples(look: Look) -> int:
    """MSAA samples of a globe in ``look``: none. Every face's edge is a strand, and the strands
    are drawn over the faces at least a pixel wide (thinner ones a pixel wide and fainter), so
    no face edge shows its staircase: a filled globe of 300 rosettes drawn with 4× MSAA and
    without looked the same side by side at 4× zoom, also with lines of 0.02 ℓ, and
    multisampling doubled its frame time on llvmpipe (44 ms against 22)."""
    del look
    return 0


def globe_ell(strands, points3: np.ndarray) -> float:
    """Median strand segment length (chord, in sphere radii) of a design on the sphere: the ℓ
    that the look's widths are fractions of."""
    p = np.asarray(points3)[strands.ids]
    d = np.linalg.norm(np.diff(p, axis=0), axis=1)
    inner = np.ones(len(d), bool)
    inner[np.asarray(strands.ptr)[1:-1] - 1] = False  # steps between strands
    d = d[inner & (d > 0)]
    return float(np.median(d)) if len(d) else 0.05


def globe_straight(structure) -> np.ndarray | None:
    """(P,) bool: the strand vertices a design's strands pass straight through (the plane's
    ``wallpaper.strand_straight``, by the point table's blocks: sphere designs keep them), or
    None for a structure without the motif tables."""
    from freeform.engine.pattern.wallpaper import strand_straight

    try:
        s = np.asarray(strand_straight(structure), dtype=bool)
    except AttributeError:
        return None
    return s if s.shape == (len(structure.strands.ids),) else None


class GlobeDrawing:
    """One design on the sphere (its ``Strands`` and a ``(P, 3)`` point table per frame) drawn
    with one look on one context. ``look``: a ``Look``, resolved once at the first frame (ℓ,
    ``ell``, measured from it unless given: ``globe_ell``), or its ``ResolvedStyle``
    (``render.style.resolved.resolve_globe_style``, whose ℓ it then takes); ``style``: the
    record drawn. ``straight (P,) bool``: the strand vertices passed straight through
    (``globe_straight``; None: every vertex a run end).

    >>> # drawing = GlobeDrawing(ctx, structure.strands, Look(style="interlaced"))
    >>> # drawing.update(points3); drawing.draw(GlobeView.looking_at((1280, 720), 30, 20), target)
    """

    def __init__(
        self,
        ctx: moderngl.Context,
        strands,
        look: Look | ResolvedStyle,
        ell: float | None = None,
        straight: np.ndarray | None = None,
    ):
        self.ctx = ctx
        self.strands = strands
        self.style = style = look if isinstance(look, ResolvedStyle) else None
        self.look = look = look_of(look)
        # ℓ: from the first frame unless given (fixed after, so τ/θ do not jitter)
        self.ell = style.ell if style is not None else ell
        self._objs: list = []
        self._ready = False
        self._frame = 0
        self.points3: np.ndarray | None = None
        st = strands
        if straight is None:
            straight = np.zeros(len(st.ids), bool)
        self.net = StrandNet(st.ptr, st.ids, st.closed, st.over, st.under, straight)
        self.runs = build_runs(self.net)
        self.want_faces = look.style in ("filled", "interlaced", "deviation") and look.fill_faces
        self.bands = look.style == "interlaced"

    # -- static tables --------------------------------------------------------------------------

    def style_for(self, points3: np.ndarray) -> ResolvedStyle:
        """The resolved look drawn, resolved at the first frame ``points3 (P, 3)`` (its ℓ)."""
        if self.style is None:
            if self.ell is None:
                self.ell = globe_ell(self.strands, points3)
            self.style = resolve_globe_style(self.look, self.strands, self.ell)
        return self.style

    def _prepare(self, points3: np.ndarray, colors: np.ndarray | None) -> None:
        from freeform.render.gl.offscreen import renderer_for

        lib, ctx = renderer_for(self.ctx), self.ctx
        style = self.style_for(points3)
        self.stroke = style.stroke
        self.prog = lib.program(
            "pattern.vert", "pattern.frag", {"BANDS": int(self.bands), "COVERAGE": 0, "GLOBE": 1}
        )
        self.gather, self.flags = self._run_tables(self.runs)
        self.count = n = len(self.gather)
        self._dense: dict = {None: (None, self.gather, self.flags)}  # level → (Virtual, tables)
        self._rows_key = None
        self.longest = float(arc(points3[self.runs.a], points3[self.runs.b]).max()) if n else 0.0
        fmt, attrs = (_BAND_FMT, _BAND_ATTRS) if self.bands else (_LINE_FMT, _LINE_ATTRS)
        # each pass has its own instance buffers, filled per view with the runs that show in
        # it (cull.py)
        self.front_buf = self._own(ctx.buffer(reserve=max(12 * self.gather.size, 12)))
        self.front_flags = self._own(ctx.buffer(reserve=max(4 * n, 4)))
        buffers = [(self.front_buf, fmt, *attrs), (self.front_flags, "1i/i", "a_flags")]
        self.run_vao = self._own(ctx.vertex_array(self.prog, buffers))
        # the back hemisphere, seen through the body, as lines only (no faces, no bands): a
        # faint hint of the far side at a third of the cost of drawing it all again
        self.back_stroke = style.lines()
        if self.bands:
            self.back_stroke = replace(self.back_stroke, color=self.stroke.outline_color)
        self.back = GlobeBack(ctx, lib, self.back_stroke, n, self._view_uniforms)
        self.faces = self.fill = None
        if self.want_faces:
            self._prepare_faces(lib, points3, style.face_colors if colors is None else colors)
        # opaque faces of the whole arrangement cover the front hemisphere, whose horizon is the
        # silhouette: nothing of the back would show, so it is not drawn
        self.covered = (
            self.faces is not None
            and len(self.faces.colors) == len(self.strands.face_kind)
            and bool((self.faces.colors[:, 3] >= 1.0).all())
        )
        self.body_prog = lib.program("globe_body.vert", "globe_body.frag", {})
        self.body_vao = self._own(ctx.vertex_array(self.body_prog, []))
        self._ready = True

    def _prepare_faces(self, lib, points3: np.ndarray, colors: np.ndarray) -> None:
        """The faces in ``colors (G, 4)``: the style's, where faces in the background's colour
        are drawn too (the plane leaves them out): on a globe they hide the far side as the rest
        of the surface does; or a frame's (the deviation style's)."""
        st = self.strands
        f = FaceFill(st.face_ptr, st.face_ids, colors)
        keep = f.visible_mask()  # which faces a frame's colours go to
        f = f.visible()
        if f.count:
            self.faces = f
            self.fill = GlobeFill(self.ctx, lib, f, keep, points3)

    def _run_tables(self, runs) -> tuple[np.ndarray, np.ndarray]:
        """The instance tables (point ids, flags) of ``runs``."""
        gather = run_gather(runs, self.bands)
        if not self.bands:
            gather = gather[:, :4]
        fill = np.zeros(self.strands.n_strands, np.int64) if self.bands else None
        return gather, run_flags(runs, fill, len(self.stroke.fills)).astype(np.int32)

    def _tables(self, view: GlobeView):
        """``(Virtual or None, gather, flags)`` of the runs as ``view``'s scale divides them
        (``dense.stroke_level``; made once per level)."""
        lv = stroke_level(self.longest, float(view.radius_px))
        if lv not in self._dense:
            _, virtual, runs = dense_strands(self.net, self.runs, self.points3, lv)
            self._dense[lv] = (virtual, *self._run_tables(runs))
        return lv, self._dense[lv]

    def _own(self, obj):
        self._objs.append(obj)
        return obj

    # -- frames ---------------------------------------------------------------------------------

    def update(self, points3: np.ndarray, colors: np.ndarray | None = None) -> None:
        """Take another τ/θ frame: ``points3 (P, 3)`` unit vectors (the table the strands' and
        faces' ids index) and, optionally, ``colors (G, 4)`` straight-alpha for every face of
        the strands in place of the look's (the ``deviation`` style's, which change with τ; the
        faces drawn are those the first frame's colours showed). The faces' vertices are
        uploaded here; the runs, with the view's cull, by ``draw``."""
        points3 = np.asarray(points3, dtype=np.float64).reshape(-1, 3)
        if not self._ready:
            self._prepare(points3, colors)
        elif colors is not None and self.fill is not None:
            self.fill.set_colors(colors)
        self.points3 = points3
        self._frame += 1
        if self.fill is not None:
            self.fill.update(points3)

    def _view_uniforms(self, prog, view: GlobeView) -> None:
        set_uniform(prog, "u_rot", tuple(np.asarray(view.rotation, np.float64).T.reshape(-1)))
        set_uniform(prog, "u_eye", view.eye)
        set_uniform(prog, "u_focal_px", float(view.focal_px))
        set_uniform(prog, "u_center_px", tuple(float(v) for v in view.center_px))
        set_uniform(prog, "u_tile_origin", (0.0, 0.0))
        set_uniform(prog, "u_tile_size", (float(view.size[0]), float(view.size[1])))
        set_uniform(prog, "u_radius_px", float(view.radius_px))
        set_uniform(prog, "u_facing_max", 1.0 if view.orthographic else 1.0 - 1.0 / view.eye)
        set_uniform(prog, "u_shade", 0.0)  # the front pass sets its own

    def _rows(self, view: GlobeView) -> None:
        """``self.rows (R, 4 or 6, 3)`` float32 and ``self.flags``: the runs' points of the
        last frame as ``view`` divides them."""
        lv, (virtual, gather, flags) = self._tables(view)
        if self._rows_key != (lv, self._frame):
            p = self.points3 if virtual is None else virtual.points(self.points3)
            self.rows = np.take(p.astype(np.float32), gather, axis=0)
            self.flags = flags
            self._rows_key = (lv, self._frame)

    def sides(self, view: GlobeView) -> tuple[np.ndarray, np.ndarray]:
        """The runs (indices into ``rows``) with pixels in the front and in the back pass of
        ``view``."""
        if not self.count:
            return np.zeros(0, np.int64), np.zeros(0, np.int64)
        self._rows(view)
        return run_sides(view.facing(self.rows[:, 0]), view.facing(self.rows[:, 1]))

    def _front(self, view: GlobeView, runs: np.ndarray) -> None:
        if self.fill is not None:
            self.fill.draw(view, self._view_uniforms, SHADE)
        if not len(runs):
            return
        rows = np.ascontiguousarray(self.rows[runs])
        grown(self.front_buf, rows.nbytes).write(rows.tobytes())
        grown(self.front_flags, 4 * len(runs)).write(self.flags[runs].tobytes())
        st, prog, scale = self.stroke, self.prog, float(view.radius_px)
        self._view_uniforms(prog, view)
        set_uniform(prog, "u_side", 1)
        set_uniform(prog, "u_shade", SHADE)
        stroke_uniforms(prog, st, scale)
        self.run_vao.render(moderngl.TRIANGLE_STRIP, vertices=4, instances=len(runs))

    def body_colors(self) -> tuple[tuple, tuple]:
        """Premultiplied body colours at the centre and at the rim: the background's colour,
        a little deeper toward the rim; translucent unless the back hemisphere is hidden."""
        r, g, b, _ = self.style.background_rgba
        alpha = 1.0 if self.look.globe_back == "hide" else BODY_ALPHA
        a_rim = min(1.0, alpha + 0.15)
        rim = tuple(0.82 * v * a_rim for v in (r, g, b)) + (a_rim,)
        return (r * alpha, g * alpha, b * alpha, alpha), rim

    def _body(self, view: GlobeView, back: bool) -> None:
        """The body disk, with the back hemisphere's texture under it (``back``), or, where
        opaque faces cover the front hemisphere (``covered``), only its ring at the rim."""
        body, rim = self.body_colors()
        prog = self.body_prog
        w, h = view.size
        set_uniform(prog, "u_tile_origin", (0.0, 0.0))
        set_uniform(prog, "u_tile_size", (float(w), float(h)))
        set_uniform(prog, "u_center_px", tuple(float(v) for v in view.center_px))
        set_uniform(prog, "u_radius_px", float(view.radius_px))
        set_uniform(prog, "u_body", body)
        set_uniform(prog, "u_rim", rim)
        set_uniform(prog, "u_back_on", int(back))
        inner = max(float(view.radius_px) - RING_PX, 0.0) if self.covered else -1.0
        set_uniform(prog, "u_inner_px", inner)
        if back:
            self.back.bind(prog)
        vertices = 4 if inner < 0.0 else 2 * (RING + 1)
        self.body_vao.render(moderngl.TRIANGLE_STRIP, vertices=vertices)

    def draw(self, view: GlobeView, target: Target) -> None:
        """Draw the last frame (background included) into ``target`` (its size: ``view.size``)."""
        if not self._ready:
            raise RuntimeError("GlobeDrawing.draw before update")
        ctx = self.ctx
        w, h = view.size
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.enable(moderngl.BLEND)
        ctx.blend_equation = moderngl.FUNC_ADD
        ctx.blend_func = (moderngl.ONE, moderngl.ONE_MINUS_SRC_ALPHA)
        front, back_runs = self.sides(view)
        back = self.look.globe_back != "hide" and not self.covered and len(back_runs) > 0
        if back:
            self.back.draw(view, self.rows, self.flags, back_runs)
        target.fbo.use()
        ctx.viewport = (0, 0, w, h)
        target.fbo.clear(*premultiplied(self.style.background), viewport=(0, 0, w, h))
        self._body(view, back)
        self._front(view, front)
        ctx.disable(moderngl.BLEND)

    def release(self) -> None:
        """Free the GPU buffers (safe to call twice)."""
        if self._ready:
            self.back.release()
            if self.fill is not None:
                self.fill.release()
        for obj in reversed(self._objs):
            obj.release()
        self._objs = []
        self._ready = False

    def __enter__(self) -> GlobeDrawing:
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()


def render_globe(
    strands,
    points3: np.ndarray,
    look: Look | ResolvedStyle,
    view: GlobeView,
    ctx=None,
    samples: int | None = None,
    straight: np.ndarray | None = None,
    colors: np.ndarray | None = None,
) -> np.ndarray:
    """The globe as an ``(H, W, 4) uint8`` image, row 0 the top, straight alpha (headless);
    ``samples``: MSAA (None: ``globe_samples``, as the viewer); ``colors``: the faces'
    colours in place of the look's (``GlobeDrawing.update``)."""
    from freeform.render.gl.context import headless_context
    from freeform.render.gl.offscreen import unpremultiply

    ctx = ctx or headless_context()
    w, h = view.size
    target = Target.offscreen(ctx, (w, h), globe_samples(look) if samples is None else samples)
    try:
        with GlobeDrawing(ctx, strands, look, straight=straight) as drawing:
            drawing.update(points3, colors)
            drawing.draw(view, target)
            return unpremultiply(target.read(w, h))
    finally:
        target.release()


__all__ = ["globe_straight", "GlobeDrawing", "globe_ell", "render_globe"]
