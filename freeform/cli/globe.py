"""The globe's options, shared by ``render`` and ``video``: which designs are drawn as globes
(a sphere complex, or any design given ``--view``: lifted onto the sphere, see
``export.globe``), the design a globe draws, and ``--view LON,LAT``."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from freeform.cli.args import design_from_args, sphere_design_from_args
from freeform.engine.errors import ParameterError
from freeform.sources.generators import Source

if TYPE_CHECKING:
    from freeform.engine.design.planar import Design
    from freeform.engine.design.sphere import SphereDesign
    from freeform.render.globe.view import GlobeView

#: the view of a globe when --view is not given: (longitude, latitude) in degrees
DEFAULT_VIEW = (30.0, 20.0)


def wants_globe(a: argparse.Namespace, src: Source) -> bool:
    """Whether the command line asks for a globe: a sphere complex (``src``, the command line's
    ``Source``), or ``--view`` given."""
    from freeform.sources.load import is_sphere

    return getattr(a, "view", None) is not None or is_sphere(src)


def view_lonlat(a: argparse.Namespace) -> tuple[float, float]:
    """``--view LON,LAT`` in degrees (``DEFAULT_VIEW`` when not given)."""
    from freeform.render.globe.view import parse_view

    if getattr(a, "view", None) is None:
        return DEFAULT_VIEW
    try:
        return parse_view(a.view)
    except ValueError as e:
        raise ParameterError(f"--view: {e}") from None


def view_from_args(a: argparse.Namespace, size: tuple[int, int]) -> GlobeView:
    """The ``--view LON,LAT`` (degrees) of the command line as a view of ``size``."""
    from freeform.render.globe.view import GlobeView

    return GlobeView.looking_at(size, *view_lonlat(a))


def globe_design_from_args(a: argparse.Namespace, src: Source) -> Design | SphereDesign:
    """The design a globe draws: a sphere complex's design on the sphere (a file's params, then
    the flags), else the command line's plane or disk design (lifted)."""
    return sphere_design_from_args(a, src) or design_from_args(a, src)
