"""The drawing commands' globe path: ``freeform render`` of a sphere complex (or of any design
with ``--view LON,LAT``: lifted onto the sphere, see ``export.globe``), PNG or SVG. Kept apart
from ``cli/main.py``, which calls :func:`wants_globe` and :func:`render_globe_command`."""

from __future__ import annotations

from pathlib import Path

from freeform.engine.errors import ParameterError
from freeform.render.globe.view import GlobeView, parse_view
from freeform.sources import is_sphere

#: the view of a globe when --view is not given: (longitude, latitude) in degrees
DEFAULT_VIEW = (30.0, 20.0)
#: the largest side of a globe image (drawn in one framebuffer, not in tiles)
MAX_GLOBE_PX = 4096


def wants_globe(a, src) -> bool:
    """Whether the command line asks for a globe: a sphere complex (``src``, the command line's
    ``Source``), or ``--view`` given."""
    return getattr(a, "view", None) is not None or is_sphere(src)


def view_from_args(a, size: tuple[int, int]) -> GlobeView:
    """The ``--view LON,LAT`` (degrees) of the command line as a view of ``size``."""
    lonlat = DEFAULT_VIEW
    if getattr(a, "view", None) is not None:
        try:
            lonlat = parse_view(a.view)
        except ValueError as e:
            raise ParameterError(f"--view: {e}") from None
    return GlobeView.looking_at(size, *lonlat)


def globe_design_from_args(a, src, design_from_args, params_from_args):
    """The design a globe draws: a sphere complex's design on the sphere (a file's params, then
    the flags: ``sources.export_sphere``), else the command line's plane or disk design
    (lifted). The last two arguments are ``freeform.cli.main``'s builders (passed in: the command
    line imports this module)."""
    from freeform.sources import export_sphere

    return export_sphere(a, src, params_from_args) or design_from_args(a)


def render_globe_command(a, look, size: tuple[int, int], out: Path, design, summary) -> int:
    """``freeform render`` of a globe: the PNG of the view, or the SVG of its visible side;
    ``design()`` builds the design (:func:`globe_design_from_args`), ``summary(d)`` is the
    command line's one-line account of it."""
    from freeform.engine.io.atomic import atomic_write
    from freeform.export.globe import globe_svg, write_globe_png

    if look.tile:
        raise ParameterError("--tile needs a periodic design, not a globe")
    if getattr(a, "window", None) is not None:
        raise ParameterError("--window is for periodic designs; a globe takes --view LON,LAT")
    view = view_from_args(a, size)
    if max(size) > MAX_GLOBE_PX:
        raise ParameterError(
            f"--size {size[0]}x{size[1]}: a globe is drawn in one piece, at most "
            f"{MAX_GLOBE_PX} pixels a side"
        )
    d = design()
    if out.suffix.lower() == ".svg":
        atomic_write(out, globe_svg(d, look, view))
    else:
        write_globe_png(d, look, out, view)
    lon, lat = parse_view(a.view) if a.view else DEFAULT_VIEW
    print(f"wrote {out}: a globe seen from longitude {lon:g}°, latitude {lat:g}°; {summary(d)}")
    from freeform.engine.pattern.fallbacks import warn_fallbacks

    warn_fallbacks(d)
    return 0


__all__ = ["globe_design_from_args", "render_globe_command", "view_from_args", "wants_globe"]
