"""The library: freeform rosettes from Python (docs/library.md walks through it).

``import freeform as ff`` gives these names (the package imports this one on first use):

- :func:`design` (``ff.design(points=300, tau=0.7)``) and :func:`load` (a design file) make a
  :class:`Design`: its geometry as numpy arrays (``rosettes``, ``strands``, ``crossings``,
  ``faces``, ``polygons``, ``segments``), ``render`` (an (H, W, 4) uint8 image), ``save`` (PNG,
  SVG, the design file), ``with_params`` (a cheap variant) and pictures in a notebook;
- the records the options fill: :class:`Params` (τ, θ, layers, ...), :class:`Look` (how it is
  drawn), :class:`Source` (where the complex comes from), and :class:`Model`, the engine's
  stateful cache behind a design;
- the errors: :class:`FreeformError` (bad input of any kind) and its :class:`ParameterError`
  (a parameter out of range, naming it);
- what the options may name: :func:`generators`, :func:`styles`, :func:`palettes`.

It sits above the writers (``freeform.export``) and below the viewer and the command line.
"""

from __future__ import annotations

from freeform.engine.errors import FreeformError, ParameterError
from freeform.engine.model import Model
from freeform.engine.params import Params
from freeform.library.design import Design, design, load
from freeform.render.style.look import STYLES, Look
from freeform.sources.generators import GENERATORS, Source

__all__ = [
    "Design",
    "FreeformError",
    "Look",
    "Model",
    "ParameterError",
    "Params",
    "Source",
    "design",
    "generators",
    "load",
    "palettes",
    "styles",
]


def generators() -> dict[str, str]:
    """Every generator ``design(complex=…)`` takes: name → what it makes (one line)."""
    return {name: f"{g.doc} ({g.kind})" for name, g in GENERATORS.items()}


def styles() -> tuple[str, ...]:
    """The drawing styles ``Look(style=…)`` takes."""
    return STYLES


def palettes() -> tuple[str, ...]:
    """The built-in palettes ``Look(palette=…)`` takes by name."""
    from freeform.render.style.palettes import PALETTES

    return tuple(sorted(PALETTES))
