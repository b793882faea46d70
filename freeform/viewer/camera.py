"""Pan and zoom: the viewer's world → pixel map as a small value with pure update rules.

A :class:`Camera` is either *fitted* (it follows the design's bounds and the window size; the
state after start-up, a new design, or the fit key) or *free* (the user panned or zoomed; it
keeps its scale and centre through resizes). The fitted scale is computed once per design at
the parameters it was built with, not per frame, so the picture does not breathe while τ and θ
are animated.

Pixel positions are framebuffer pixels, u right and v down from the top-left corner (the
*array pixels* of ``freeform.render.scene.view``); on a HiDPI screen the caller multiplies cursor
positions by the framebuffer scale first.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from freeform.render.scene.view import View, fit_view
from freeform.render.style.band_widths import band_line_below_px
from freeform.render.style.resolved import resolve_style
from freeform.viewer import globe

#: limits on zooming, relative to the fitted scale
MIN_ZOOM, MAX_ZOOM = 0.05, 400.0
#: the least scale the viewer opens a design with bands at, as a multiple of the scale below
#: which a band is drawn as a plain line (``render.style.band_widths``): at 1.6 times it the
#: default band (0.4 ℓ across, a one-pixel outline) is a ribbon of an outline, a two-pixel core
#: and an outline, about 8 px per ℓ; a 300-point design fitted into 1280×720 has 4.7 and its
#: bands were dark lines
LEGIBLE_BANDS = 1.6


@dataclass(frozen=True)
class Camera:
    """``scale`` pixels per world unit and the world ``center`` of the window; ``fitted`` as
    described in the module docstring; ``fit_scale`` the scale that fits the design."""

    scale: float = 1.0
    center: tuple[float, float] = (0.0, 0.0)
    fitted: bool = True
    fit_scale: float = 1.0

    def view(self, size: tuple[int, int]) -> View:
        """The render view for a framebuffer of ``size = (W, H)`` pixels."""
        return View(max(int(size[0]), 1), max(int(size[1]), 1), self.scale, self.center)


def fit(
    bounds: tuple[float, float, float, float],
    size: tuple[int, int],
    margin: float,
    left_px: float = 0.0,
    least_scale: float = 0.0,
) -> Camera:
    """The fitted camera: the map the headless renderer uses for these bounds and margin,
    fitted into the part of the window right of ``left_px`` pixels (a panel's width), and
    zoomed in about the drawing's centre to ``least_scale`` where that is larger (a design too
    dense to read whole at the window's size: :func:`legible_scale`).

    >>> c = fit((0.0, 0.0, 1.0, 1.0), (300, 100), 0.0, left_px=200.0)
    >>> c.scale, c.center
    (100.0, (-0.5, 0.5))

    A globe's bounds (``viewer.globe.GlobeBounds``) give its camera (``globe.fit``).
    """
    if isinstance(bounds, globe.GlobeBounds):
        return globe.fit(size, margin, left_px)
    w, h = max(int(size[0]), 1), max(int(size[1]), 1)
    left = min(max(float(left_px), 0.0), 0.8 * w)
    v = fit_view(bounds, (max(int(round(w - left)), 1), h), margin)
    cx, cy = v.center
    scale = max(v.scale, float(least_scale))
    return Camera(scale, (cx - 0.5 * left / scale, cy), True, v.scale)


def legible_scale(design, look) -> float:
    """The least scale (px per world unit) at which ``design``'s bands read as bands under
    ``look`` (``LEGIBLE_BANDS`` times the scale below which they become lines); 0 for a style
    without bands, a globe, or bands without an outline minimum."""
    if globe.is_globe(design) or look.style != "interlaced":
        return 0.0
    stroke = resolve_style(look, design.structure).stroke
    below = band_line_below_px(stroke.min_px)
    if stroke.kind != "bands" or below <= 0 or stroke.half_width <= 0:
        return 0.0
    return LEGIBLE_BANDS * below / stroke.half_width


def zoom_about(cam: Camera, size: tuple[int, int], pixel: tuple[float, float], factor: float):
    """Zoom by ``factor`` keeping the world point under ``pixel`` where it is.

    >>> c = zoom_about(Camera(10.0, (0.0, 0.0)), (100, 100), (100.0, 50.0), 2.0)
    >>> c.scale, c.center
    (20.0, (2.5, 0.0))
    """
    if isinstance(cam, globe.GlobeCamera):
        return cam.zoomed(factor)
    lo, hi = MIN_ZOOM * cam.fit_scale, MAX_ZOOM * cam.fit_scale
    new = min(max(cam.scale * factor, lo), hi)
    v = cam.view(size)
    ((px, py),) = v.pixel_to_world([pixel]).tolist()
    k = cam.scale / new
    cx, cy = cam.center
    center = (px - (px - cx) * k, py - (py - cy) * k)
    return replace(cam, scale=new, center=center, fitted=False)


def pan(cam: Camera, delta_px: tuple[float, float], size=(1, 1)) -> Camera:
    """Move the picture by ``delta_px`` (array pixels: +u right, +v down) with the cursor (a
    globe turns: ``globe.GlobeCamera.dragged`` in a window of ``size``)."""
    if isinstance(cam, globe.GlobeCamera):
        return cam.dragged(delta_px, size)
    dx, dy = delta_px
    cx, cy = cam.center
    return replace(cam, center=(cx - dx / cam.scale, cy + dy / cam.scale), fitted=False)
