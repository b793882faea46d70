"""The viewer's globe: a design on the sphere seen in perspective, turned by dragging, zoomed by
the wheel, turning slowly by itself in an exhibition.

:class:`GlobeCamera` is the globe's camera, a small frozen value like ``camera.Camera`` (the
picture is redrawn when it changes): a base rotation (world → view), a zoom, and the turn of
the exhibition's slow spin about the globe's axis (by the clock, so every machine shows the
same frames). ``view(size)`` is the ``render.globe.view.GlobeView`` the drawing takes; nothing is
uploaded when it changes (the view is uniforms). Dragging turns the globe as a trackball: a
drag of d pixels turns it by d / k radians about the axis in the screen plane perpendicular to
the drag, k = f / (D − 1) the pixels per radian at the centre of the disk, so the point at the
centre follows the cursor.

:class:`GlobeLive` is the drawing the picture keeps for a sphere structure (the calls of
``render.plane.live.LiveDrawing``: ``update(design)``, ``draw(view, target)``, ``release()``), and
:func:`drawing_for` chooses between the two. ``camera.fit`` and ``camera.zoom_about`` /
``camera.pan`` hand a globe's bounds (:class:`GlobeBounds`) and camera to the functions here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from freeform.render.globe.view import DEFAULT_DISTANCE, GlobeView, axis_rotation, view_rotation

#: the exhibition's spin: degrees per second about the globe's axis (a turn in two minutes)
SPIN_DEG_PER_S = 3.0
#: the view a globe opens with: (longitude, latitude) facing the eye, degrees
START_LONLAT = (30.0, 20.0)
#: limits on the globe's zoom
MIN_ZOOM, MAX_ZOOM = 0.3, 8.0


class GlobeBounds(tuple):
    """The fit bounds of a globe (the unit disk, ``(-1, -1, 1, 1)``): ``camera.fit`` makes a
    :class:`GlobeCamera` from them."""


def is_globe(design) -> bool:
    """Whether a design is on the sphere (its geometry has unit vectors ``points3``)."""
    return getattr(design, "is_globe", False)


def fit_bounds(design, look):
    """What the viewer fits: a globe's :class:`GlobeBounds`, or the plane drawing's bounds."""
    if is_globe(design):
        return GlobeBounds((-1.0, -1.0, 1.0, 1.0))
    from freeform.render.scene.compose import drawing_bounds

    return drawing_bounds(design, look)


@dataclass(frozen=True)
class GlobeCamera:
    """``rotation`` (9 floats, row-major world → view, before the spin), ``zoom`` (1: the globe
    fills the window's height with the look's margin), ``spin`` (radians turned about the
    globe's axis), ``left_px`` (a panel's width: the globe is centred right of it)."""

    rotation: tuple = tuple(view_rotation(*(math.radians(v) for v in START_LONLAT)).ravel())
    zoom: float = 1.0
    fitted: bool = True
    spin: float = 0.0
    left_px: float = 0.0
    margin: float = 0.04
    distance: float = DEFAULT_DISTANCE

    fit_scale = 1.0  # camera.Camera's field, for code that reads it

    def matrix(self) -> np.ndarray:
        """(3, 3) world → view rotation, spin included."""
        base = np.array(self.rotation, dtype=np.float64).reshape(3, 3)
        return base @ axis_rotation(np.array([0.0, 0.0, 1.0]), self.spin)

    def view(self, size: tuple[int, int]) -> GlobeView:
        w, h = max(int(size[0]), 1), max(int(size[1]), 1)
        left = min(max(self.left_px, 0.0), 0.8 * w)
        radius = self.zoom * (0.5 - min(self.margin, 0.45)) * min(w - left, h)
        return GlobeView(
            (w, h),
            self.matrix(),
            self.distance,
            max(radius, 1.0),
            (left + 0.5 * (w - left), 0.5 * h),
        )

    def zoomed(self, factor: float) -> GlobeCamera:
        z = min(max(self.zoom * float(factor), MIN_ZOOM), MAX_ZOOM)
        return replace(self, zoom=z, fitted=False)

    def dragged(self, delta_px: tuple[float, float], size: tuple[int, int]) -> GlobeCamera:
        """Turned by a drag of ``delta_px`` (array pixels: +u right, +v down)."""
        dx, dy = (float(v) for v in delta_px)
        d = math.hypot(dx, dy)
        if d == 0 or not math.isfinite(d):
            return self
        v = self.view(size)
        # px per radian at the centre of the disk: f / (D − 1) in perspective
        k = v.focal_px / (v.distance - 1.0) if not v.orthographic else v.radius_px
        # right: about the view's +y (the front moves toward +x); down: about +x (toward −y)
        turn = axis_rotation(np.array([dy, dx, 0.0]) / d, d / k)
        base = np.array(self.rotation).reshape(3, 3)
        return replace(self, rotation=tuple((turn @ base).ravel()), fitted=False)

    def spun(self, clock_s: float) -> GlobeCamera:
        """The exhibition's spin at ``clock_s`` seconds."""
        return replace(self, spin=math.radians(SPIN_DEG_PER_S * float(clock_s)) % (2 * math.pi))


def fit(size: tuple[int, int], margin: float, left_px: float = 0.0) -> GlobeCamera:
    """The fitted globe camera of a window (``left_px``: the panel's width)."""
    del size  # the view follows the window's size itself
    return GlobeCamera(left_px=float(left_px), margin=float(margin))


class GlobeLive:
    """The viewer's drawing of a sphere structure (``render.globe.draw.GlobeDrawing``) with
    the calls of ``render.plane.live.LiveDrawing``."""

    window = None  # a periodic design's stamped window (never, on a globe)

    def __init__(self, ctx, structure, look) -> None:
        from freeform.render.globe.draw import GlobeDrawing, globe_straight

        self.structure = structure
        self.inner = GlobeDrawing(ctx, structure.strands, look, straight=globe_straight(structure))
        self.design = None

    def update(self, design) -> None:
        from freeform.export.globe import globe_points
        from freeform.render.globe.deviation import globe_face_colors

        p3 = globe_points(design)[1]
        style = self.inner.style_for(p3)  # the look resolved at the first frame, read after
        self.inner.update(p3, globe_face_colors(design, style))
        self.design = design

    def draw(self, view, target) -> None:
        if not isinstance(view, GlobeView):  # a plane camera, before the globe was fitted
            view = GlobeCamera().view(target.size)
        self.inner.draw(view, target)

    def release(self) -> None:
        self.inner.release()


def drawing_for(ctx, structure, look, plane):
    """The drawing of ``structure``: a globe's for a structure on the sphere, else ``plane``."""
    if structure.is_globe:
        return GlobeLive(ctx, structure, look)
    return plane(ctx, structure, look)


def samples_for(look, requested, app, plane) -> int:
    """The pattern texture's MSAA: a globe's (``render.globe.draw.globe_samples``) unless the
    command line asked, else the plane's rule (``plane``: ``viewer.drawing.samples_for``). In
    an exhibition too: a change of samples remakes only the current texture, and the previous
    one keeps the picture a cross-fade is fading out (``drawing.Picture.ensure_textures``)."""
    design = None if app.model is None else app.model.design
    if requested is None and is_globe(design):
        from freeform.render.globe.draw import globe_samples

        return globe_samples(look)
    return plane(look, requested)


def spin(app) -> None:
    """The exhibition turns a globe slowly (not while it is dragged)."""
    st = app.state
    if isinstance(st.camera, GlobeCamera) and app.exhibition is not None and not app.dragging:
        st.camera = st.camera.spun(st.clock_s)


__all__ = [
    "GlobeBounds",
    "GlobeCamera",
    "GlobeLive",
    "drawing_for",
    "fit",
    "fit_bounds",
    "is_globe",
    "spin",
]
