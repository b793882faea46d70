"""The viewer's edit mode: mouse and keys → edits of the design on screen.

Pressing E (or the panel's "edit" checkbox) starts editing the complex on screen: its drawing
becomes an :class:`~freeform.engine.complex.edits.Edited` record, the first of a
:class:`~freeform.engine.complex.edits.History`. Every edit is a pure operation of
``engine/complex/edits.py`` that makes a new record; this module only turns input into those
operations and the records into builds:

- a finished edit (a click, a drag released, a tuning committed) is validated here
  (``edits.to_complex``: a few milliseconds), pushed onto the history and sent to the builder
  thread as a build of that complex; an invalid one is refused with a one-line message in the
  window and changes nothing;
- while a point is dragged, each move makes a *preview* record (not in the history) whose
  complex is made, packed and built on the builder thread (latest wins; an edit's build that
  is newer than the one on screen is shown even when a newer one waits): the old design stays
  on screen until a newer one is ready, so the drag itself stays smooth. An interior point of a
  hand-made complex moved without folding a face needs no preview (the packing depends only on
  the combinatorics there); the release builds it.

The points are shown on their circles: the drawing is mapped piecewise linearly onto the
triangulation of the circles' centres of the design on screen (``viewer/edit/carrier.py``), and
the cursor is mapped back through it, so a click lands in the face under it.

Tools (``state.edit_tool``): ``points`` (click: add; drag a point: move; right-click or Delete:
remove), ``keep`` (click a rosette: drop it, or keep it again), ``square`` (click a vertex: mark
or unmark a square gadget), ``bowtie`` (click an edge: mark or unmark a bowtie gadget), ``tune``
(click a rosette: pick it; the panel's sliders set its τ, α and colour). The middle button pans
in every tool, the wheel zooms. Picking is in screen pixels (:data:`PICK_PX`).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
from imgui_bundle import imgui

from freeform.engine.complex import edits
from freeform.engine.complex.edits import Edited, EditError, History
from freeform.engine.errors import FreeformError
from freeform.viewer import camera as cam
from freeform.viewer import globe
from freeform.viewer.edit.carrier import forward as carrier_forward
from freeform.viewer.edit.carrier import make_carrier, to_drawing

log = logging.getLogger("freeform.viewer")

TOOLS = ("points", "keep", "square", "bowtie", "tune")
#: how near the cursor (framebuffer pixels) a point must be to be picked
PICK_PX = 12.0
#: overlay colours (RGBA 0..255)
_POINT = (20, 20, 20, 230)
_EDGE = (40, 40, 40, 110)
_PICKED = (220, 40, 30, 255)
_MARK = (30, 110, 220, 255)
_RING = (255, 255, 255, 220)  # kept circles' centres (the rosette tools): light on dark stars


@dataclass(frozen=True, eq=False)
class EditTag:
    """A build request's tag for edits: the record it builds (``preview``: not in the
    history, a drag under way)."""

    record: Edited
    preview: bool = False


@dataclass
class _Drag:
    vertex: int
    start: Edited  # the record when the drag began
    gap: float  # its spacing (the gap check of every move uses it)
    interior: bool = False  # the point is an interior vertex of the start's complex
    moved: bool = False


class Editor:
    """Edit mode of one application (``app.editor``); see the module docstring."""

    def __init__(self) -> None:
        self.history: History | None = None
        self.preview: Edited | None = None  # a drag's record, drawn and built, not yet done
        self.shown: Edited | None = None  # the record of the design on screen
        self.drag: _Drag | None = None
        self.panning = False
        self.number = 0  # the builder's number of the build on screen
        self.carrier = None  # drawing ↔ picture (viewer/edit/carrier.py), from the design on screen
        self._mapped = None  # (points, carrier, their picture positions): the last overlay's
        self._edges = None  # (record, its edges) for the overlay

    # -- life -------------------------------------------------------------------------------

    @property
    def record(self) -> Edited | None:
        """The record being edited (a drag's preview while one is under way)."""
        if self.preview is not None:
            return self.preview
        return None if self.history is None else self.history.current

    def start(self, app) -> bool:
        """Begin editing the design on screen; False (and a message) when it cannot be."""
        st = app.state
        if app.model is None:
            st.say("nothing to edit yet", error=True)
            st.editing = False
            return False
        cx = app.model.complex
        if globe.is_globe(app.model.design):  # the editor works in the plane
            st.say("a globe cannot be edited: edit a plane or disk design", error=True)
            st.editing = False
            return False
        try:
            first = edits.from_complex(cx, coords=app.model.packing.centers)
        except EditError as e:
            st.say(str(e), error=True)
            st.editing = False
            return False
        self.history, self.preview, self.drag = History((first,)), None, None
        self._shown(first, app.model)
        st.editing = True
        st.camera = cam.Camera(st.camera.scale, st.camera.center, False, st.camera.fit_scale)
        self._sync(st)
        st.say(f"editing {cx.n_vertices} points: click to add, drag to move, right-click to remove")
        return True

    def stop(self, app) -> None:
        app.state.editing = False
        self.preview = self.drag = None

    def toggle(self, app) -> None:
        if app.state.editing:
            self.stop(app)
        else:
            self.start(app)

    def shows(self, result) -> bool:
        """Whether a build that is not the latest goes on screen all the same: an edit's,
        newer than the one shown (while a point is dragged, every build finishes after the
        next move asked for another; showing none until the drag stops would freeze it)."""
        return isinstance(result.request.tag, EditTag) and result.number > self.number

    def installed(self, app, result) -> bool:
        """A build was put on screen: an edit's (its record is shown) or another design's
        (editing follows the new complex). True when the editor has said what happened (the
        application's "built ..." line would hide it)."""
        self.number = result.number
        tag = result.request.tag
        if isinstance(tag, EditTag):
            self._shown(tag.record, app.model)
            return True
        if app.state.editing:
            self.start(app)
            return True
        return False

    # -- edits ------------------------------------------------------------------------------

    def commit(self, app, new: Edited, what: str) -> bool:
        """Validate ``new``, make it the current record and build it; a refused edit leaves
        everything as it was and says why."""
        try:
            cx = edits.to_complex(new)
        except EditError as e:
            app.state.say(f"{what} refused: {e}", error=True)
            return False
        except FreeformError as e:  # the complex's own message names the gadget or face
            app.state.say(f"refused: {e}", error=True)
            return False
        self.history = self.history.push(new)
        self.preview = None
        self._build(app, new, cx)
        app.state.say(what)
        self._sync(app.state)
        return True

    def apply(self, app, op, *args, what: str) -> bool:
        """Run the edit ``op(record, *args)`` and commit it (its EditError refuses it)."""
        if self.history is None:
            return False
        try:
            new = op(self.history.current, *args)
        except EditError as e:
            app.state.say(f"{what} refused: {e}", error=True)
            return False
        return self.commit(app, new, what)

    def undo(self, app) -> None:
        self._walk(app, "undo")

    def redo(self, app) -> None:
        self._walk(app, "redo")

    def _walk(self, app, which: str) -> None:
        if self.history is None:
            return
        try:
            self.history = getattr(self.history, which)()
        except EditError as e:
            app.state.say(str(e), error=True)
            return
        self.preview = self.drag = None
        rec = self.history.current
        self._build(app, rec, edits.to_complex(rec))  # every record in the history is valid
        app.state.say(f"{which}: {len(self.history.done) - 1} steps back to the start")
        self._sync(app.state)

    def save(self, app, path: str) -> None:
        """Write the current record as a complex file (atomically), with the parameters."""
        from freeform.engine.io.atomic import atomic_write

        if self.history is None:
            app.state.say("not editing: nothing to save", error=True)
            return
        p = app.state.params
        params = {"tau": p.tau, "theta_deg": p.theta_deg, "layers": p.layers, "solver": p.solver}
        atomic_write(path, edits.complex_file_text(self.history.current, params))
        app.state.say(f"wrote {path}")

    def tune(self, app, v: int, entry: dict) -> None:
        self.apply(app, edits.tune, v, entry, what=f"tuned rosette {v}")

    def _build(self, app, rec: Edited, cx=None, preview: bool = False) -> None:
        from freeform.viewer.builder import BuildRequest

        st = app.state
        tag = EditTag(rec, preview)
        if cx is not None:
            req = BuildRequest(st.source, st.params, complex=cx, tag=tag)
        else:  # the complex is made on the builder thread (a drag: latest wins)
            req = BuildRequest(st.source, st.params, make=lambda: edits.to_complex(rec), tag=tag)
        app.request(req)

    def _sync(self, st) -> None:
        """What the panel shows of the editor."""
        rec = self.record
        h = self.history
        st.edit_counts = (
            0 if rec is None else rec.n,
            0 if h is None else len(h.done) - 1,
            0 if h is None else len(h.undone),
        )
        v = st.edit_selected
        if rec is not None and rec.tuning is not None and 0 <= v < rec.n:
            st.edit_tuning = rec.tuning.entry(v)
        elif rec is None or not 0 <= v < rec.n:
            st.edit_selected, st.edit_tuning = -1, {}
        else:
            st.edit_tuning = {}

    # -- input ------------------------------------------------------------------------------

    def _shown(self, rec: Edited, model) -> None:
        """``rec`` is on screen: map its drawing onto the circles' centres (the packing is
        not the drawing: see ``viewer/edit/carrier.py``)."""
        self.shown = rec
        c = model.packing.centers if model is not None else None
        if c is None or len(c) != rec.n or rec.n < 3:
            return
        self.carrier = make_carrier(model.complex.faces, rec.points, c)

    def to_picture(self, points) -> np.ndarray:
        """(n, 2) the drawing's points in the picture's (world) coordinates."""
        if self.carrier is None:
            return np.asarray(points, np.float64).reshape(-1, 2)
        m = self._mapped
        if m is not None and m[0] is points and m[1] is self.carrier:
            return m[2]
        out = carrier_forward(self.carrier, points)
        self._mapped = (points, self.carrier, out)
        return out

    def world(self, app, fb, px) -> np.ndarray:
        """The drawing's coordinates under the pixel ``px``."""
        (w,) = app.state.camera.view(fb).pixel_to_world([px])
        return w if self.carrier is None else to_drawing(self.carrier, w)

    def _pick(self, app, fb, px) -> int:
        """The point within :data:`PICK_PX` of the cursor, or -1."""
        rec = self.record
        if rec is None or rec.n == 0:
            return -1
        pix = app.state.camera.view(fb).world_to_pixel(self.to_picture(rec.points))
        d = np.hypot(pix[:, 0] - px[0], pix[:, 1] - px[1])
        v = int(np.argmin(d))
        return v if d[v] <= PICK_PX else -1

    def _rosette_at(self, app, fb, px) -> int:
        """The circle under the cursor on the design on screen (its index in the current
        record when that is what is shown), or -1."""
        if app.model is None or self.shown is not self.record:
            return self._pick(app, fb, px)
        pk = app.model.packing
        (w,) = app.state.camera.view(fb).pixel_to_world([px])
        d = np.hypot(pk.centers[:, 0] - w[0], pk.centers[:, 1] - w[1])
        v = int(np.argmin(d))
        return v if d[v] <= pk.radii[v] else -1

    def mouse(self, app, fb, px, over_picture: bool) -> None:
        """Mouse input in edit mode (``px``: framebuffer pixels); ``over_picture``: not over
        the panel. The middle button pans; a drag goes on; a click goes to the tool."""
        self._pan(app, over_picture)
        if self.drag is not None:
            self._dragging(app, fb, px)
            return
        if not over_picture or self.history is None:
            return
        left = imgui.is_mouse_clicked(imgui.MouseButton_.left)
        right = imgui.is_mouse_clicked(imgui.MouseButton_.right)
        tool = app.state.edit_tool
        if tool == "points" and (left or right):
            self._click_points(app, fb, px, left, right)
        elif left and tool in CLICKS:
            CLICKS[tool](self, app, fb, px)

    def _pan(self, app, over_picture: bool) -> None:
        """The middle button held down pans the camera (started over the picture)."""
        io = imgui.get_io()
        if over_picture and imgui.is_mouse_clicked(imgui.MouseButton_.middle):
            self.panning = True
        if not self.panning:
            return
        if imgui.is_mouse_down(imgui.MouseButton_.middle):
            d = io.mouse_delta
            sx, sy = io.display_framebuffer_scale.x, io.display_framebuffer_scale.y
            if d.x or d.y:
                app.state.camera = cam.pan(app.state.camera, (d.x * sx, d.y * sy))
        else:
            self.panning = False

    def _click_points(self, app, fb, px, left: bool, right: bool) -> None:
        """Points: right-click removes the point; left-click on one starts dragging it, left
        elsewhere adds one."""
        st = app.state
        v = self._pick(app, fb, px)
        if right and v >= 0:
            self.apply(app, edits.delete_point, v, what=f"removed point {v}")
        elif left and v >= 0:
            rec = self.history.current
            inner = rec.faces is not None and not edits.to_complex(rec).topology.boundary[v]
            self.drag = _Drag(v, rec, edits.spacing(rec), inner)
            st.edit_selected = v
        elif left:
            w = self.world(app, fb, px)
            self.apply(app, edits.add_point, w, what=f"added a point at ({w[0]:.3g}, {w[1]:.3g})")

    def _click_keep(self, app, fb, px) -> None:
        """Keep: a rosette clicked is dropped, or kept again."""
        v = self._rosette_at(app, fb, px)
        if v < 0:
            app.state.say("no rosette there", error=True)
            return
        kept = self._kept(app, v)
        verb = "dropped" if kept else "kept"
        self.apply(app, edits.set_kept, v, not kept, what=f"{verb} rosette {v}")

    def _click_square(self, app, fb, px) -> None:
        """Square: a square gadget at the vertex clicked (paper §5), or none again."""
        v = self._pick(app, fb, px)
        if v < 0:
            app.state.say("click on a vertex to mark a square gadget", error=True)
            return
        self.apply(app, edits.toggle_square, v, what=f"square gadget at vertex {v}")

    def _click_bowtie(self, app, fb, px) -> None:
        """Bowtie: a bowtie gadget at the edge nearest the click (paper §5), or none again."""
        try:
            cx = edits.to_complex(self.history.current)
        except FreeformError as e:
            app.state.say(str(e), error=True)
            return
        a, b, _ = edits.nearest_edge(cx, self.world(app, fb, px))
        self.apply(app, edits.toggle_bowtie, a, b, what=f"bowtie gadget at edge ({a}, {b})")

    def _click_tune(self, app, fb, px) -> None:
        """Tune: the rosette clicked is the one the panel tunes."""
        st = app.state
        v = self._rosette_at(app, fb, px)
        if v < 0:
            st.say("click on a rosette to tune it", error=True)
            return
        st.edit_selected = v
        self._sync(st)
        st.say(f"tuning rosette {v}")

    def delete_selected(self, app, px=None, fb=None) -> None:
        """Delete: the point under the cursor, else the selected one."""
        v = -1
        if px is not None and fb is not None:
            v = self._pick(app, fb, px)
        if v < 0:
            v = app.state.edit_selected
        if v < 0 or self.history is None:
            app.state.say("no point under the cursor or selected", error=True)
            return
        app.state.edit_selected = -1
        self.apply(app, edits.delete_point, v, what=f"removed point {v}")

    def _kept(self, app, v: int) -> bool:
        if app.model is not None and self.shown is self.history.current:
            return bool(app.model.structure.kept[v])
        keep = self.history.current.keep
        return True if keep is None else bool(keep[v])

    def _dragging(self, app, fb, px) -> None:
        g = self.drag
        if imgui.is_mouse_down(imgui.MouseButton_.left):
            w = self.world(app, fb, px)
            if np.allclose(w, (self.preview or g.start).points[g.vertex]):
                return
            try:
                rec = edits.move_point(g.start, g.vertex, w, gap=g.gap)
            except EditError as e:
                app.state.say(str(e), error=True)
                return
            g.moved = True
            self.preview = rec
            # An interior point of a hand-made complex, moved without folding a face, changes
            # nothing the packing depends on (radii come from the combinatorics and, on the
            # boundary, from the boundary's drawing): the design on screen stays right, up to
            # the similarity that aligns it, and the release builds it. Else: a preview build.
            same = g.interior and rec.faces is g.start.faces and self.shown is g.start
            if not same:
                self._build(app, rec, preview=True)
            return
        self.drag = None
        if g.moved and self.preview is not None:
            rec, self.preview = self.preview, None
            if not self.commit(app, rec, f"moved point {g.vertex}"):
                self._build(app, g.start, edits.to_complex(g.start))  # back to before the drag

    # -- overlay ----------------------------------------------------------------------------

    def _edges_of(self, rec: Edited) -> np.ndarray:
        """(E, 2) the record's edges, kept for the record (a Delaunay triangulation per frame
        would cost milliseconds at 1,000 points)."""
        if self._edges is not None and self._edges[0] is rec:
            return self._edges[1]
        try:
            f = edits.triangulate(rec)
            e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
            e = np.unique(np.sort(e, axis=1), axis=0)
        except EditError:
            e = np.zeros((0, 2), np.int64)
        self._edges = (rec, e)
        return e

    def overlay(self, app, fb) -> None:
        """The record's points and edges over the picture (imgui's background draw list,
        under the panel); with the rosette tools, rings at the kept circles' centres too.
        The drawing is mapped onto the packing's carrier, so every point sits on its circle's
        centre (viewer/edit/carrier.py)."""
        rec = self.record
        if rec is None or not app.state.editing:
            return
        io = imgui.get_io()
        sx, sy = io.display_framebuffer_scale.x, io.display_framebuffer_scale.y
        view = app.state.camera.view(fb)
        pix = view.world_to_pixel(self.to_picture(rec.points)) / [sx, sy]
        dl = imgui.get_background_draw_list()
        col = imgui.IM_COL32
        e = self._edges_of(rec)
        if len(e) < 60000:
            c = col(*_EDGE)
            for a, b in pix[e].tolist():
                dl.add_line(tuple(a), tuple(b), c, 1.0)
        c = col(*_POINT)
        for x, y in pix.tolist():
            dl.add_circle_filled((x, y), 2.5, c)
        m = col(*_MARK)
        for v in rec.square.tolist():
            x, y = pix[v]
            dl.add_rect((x - 6, y - 6), (x + 6, y + 6), m, 0.0, 2.0)
        for a, b in rec.bowtie.tolist():
            dl.add_line(tuple(pix[a]), tuple(pix[b]), m, 3.0)
        v = app.state.edit_selected
        rosettes = app.state.edit_tool in ("keep", "tune")
        if rosettes and app.model is not None and self.shown is rec:
            # rosette tools pick circles of the packing, which sit near (not on) the points
            pk = app.model.packing
            cp = view.world_to_pixel(pk.centers) / [sx, sy]
            kept = app.model.structure.kept
            ring = col(*_RING)
            for i, (x, y) in enumerate(cp.tolist()):
                if kept[i]:
                    dl.add_circle((x, y), 5.0, ring, 0, 1.5)
            if 0 <= v < len(cp):
                dl.add_circle(tuple(cp[v]), 9.0, col(*_PICKED), 0, 2.5)
        elif 0 <= v < rec.n:
            dl.add_circle(tuple(pix[v]), 8.0, col(*_PICKED), 0, 2.0)


#: tool → what a left click does with it (the points tool takes both buttons: ``mouse``)
CLICKS = {
    "keep": Editor._click_keep,
    "square": Editor._click_square,
    "bowtie": Editor._click_bowtie,
    "tune": Editor._click_tune,
}
