"""Where a design meets its appearance: engine records + a :class:`Look` → a render scene.

Sizes of lines and bands are fractions of the design's typical strand segment length ℓ (its
median), so that a pattern looks the same at any scale, in a PNG of any size and in its SVG.
ℓ comes from the structure at the default parameters, so it does not jitter while τ and θ
are animated.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field, fields

import numpy as np

from .engine.design import Design, Structure
from .engine.errors import ParameterError
from .engine.motifs import evaluate as evaluate_motifs
from .engine.params import Params

STYLES = ("lines", "filled", "interlaced", "deviation")  # deviation: quality branch


def _opt(default, help, lo=None, hi=None, choices=None):
    return field(default=default, metadata=dict(help=help, lo=lo, hi=hi, choices=choices))


@dataclass(frozen=True)
class Look:
    """How a design is drawn. Widths are fractions of the median strand segment length ℓ."""

    style: str = _opt("interlaced", "drawing style", choices=STYLES)
    palette: str = _opt("ivory-indigo", "colour scheme")
    background: str | None = _opt(None, "background colour (#rrggbb; default: the palette's)")
    line_width: float = _opt(0.06, "line width (lines, filled), in ℓ", 0.001, 1.0)
    band_width: float = _opt(0.12, "band half-width (interlaced), in ℓ", 0.001, 1.0)
    outline: float = _opt(0.024, "band outline width, in ℓ", 0.0, 0.5)
    gap: float = _opt(0.032, "gap around an over band at a crossing, in ℓ", 0.0, 0.5)
    margin: float = _opt(0.04, "margin around the design, fraction of its size", 0.0, 1.0)
    color_by: str = _opt("kind", "colour faces by kind or by parity", choices=("kind", "parity"))

    def validated(self) -> Look:
        from .render.palettes import PALETTES

        for f in fields(self):
            v, m = getattr(self, f.name), f.metadata
            flag = "--" + f.name.replace("_", "-")
            if m.get("choices") and v not in m["choices"]:
                raise ParameterError(f"{flag}: {v!r} is not one of {', '.join(m['choices'])}")
            if m.get("lo") is not None and not (m["lo"] <= v <= m["hi"]):
                raise ParameterError(
                    f"{flag} must be between {m['lo']:g} and {m['hi']:g} (got {v:g})"
                )
        if self.palette not in PALETTES:
            raise ParameterError(
                f"--palette: no palette {self.palette!r}; choose one of "
                f"{', '.join(sorted(PALETTES))}"
            )
        if self.background is not None:
            from .render.scene import rgba

            try:
                rgba(self.background)
            except ValueError as e:
                raise ParameterError(f"--background: {e}") from None
        return self


@functools.lru_cache(maxsize=8)
def _ell(structure: Structure) -> float:
    geo = evaluate_motifs(structure.motifs, Params().tau, Params().theta, structure.cache)
    st = structure.strands
    z = geo.points[st.ids]
    d = np.abs(np.diff(z))
    inner = np.ones(len(d), bool)
    inner[st.ptr[1:-1] - 1] = False  # steps between strands are not segments
    d = d[inner & (d > 0)]
    return float(np.median(d)) if len(d) else 1.0


def ell(design: Design) -> float:
    """Median strand segment length of the design at the default τ and θ (world units)."""
    return _ell(design.structure)


def engine_arrays(design: Design):
    """The design's strands, crossings and faces as the renderer's records."""
    from .render.interlace import Crossings, Faces
    from .render.strokes import Polylines

    st = design.structure.strands
    pts = design.geometry.points

    def xy(z):
        return np.stack([z.real, z.imag], 1)

    strands = Polylines(st.ptr, xy(pts[st.ids]), st.closed)
    crossings = Crossings(xy(pts[st.cross_id]), st.over, st.under)
    faces = Faces(st.face_ptr, xy(pts[st.face_ids]), st.face_kind, st.face_parity)
    return strands, crossings, faces


def scene_for(design: Design, look: Look):
    """The render scene of a design drawn with a look."""
    from .render.api import design_scene
    from .render.scene import Background, Scene

    # --- quality branch: fillers coloured by their deviation from regularity (paper §8)
    if look.style == "deviation":
        from .quality.draw import deviation_scene

        return deviation_scene(design, look)
    # --- end quality branch

    strands, crossings, faces = engine_arrays(design)
    scale = ell(design)
    scene = design_scene(
        look.style,
        strands=strands,
        crossings=crossings,
        faces=faces if look.style != "lines" else None,
        palette=look.palette,
        band_half_width=look.band_width * scale,
        band_gap=look.gap * scale,
        band_outline=look.outline * scale,
        color_faces_by=look.color_by,
        bounds=design.bounds(),
    )
    scene = _world_lines(scene, look.line_width * scale)
    if look.background is not None:
        scene = Scene(scene.layers, Background(look.background), scene.bounds)
    return scene


def _world_lines(scene, width: float):
    """Give line layers a width in world units (design_scene uses pixels)."""
    from dataclasses import replace

    from .render.scene import LineLayer, Scene

    layers = tuple(
        replace(layer, style=replace(layer.style, width=width, units="world"))
        if isinstance(layer, LineLayer)
        else layer
        for layer in scene.layers
    )
    return Scene(layers, scene.background, scene.bounds)


def render_image(design: Design, look: Look, size: tuple[int, int], **kw) -> np.ndarray:
    """The design as an (H, W, 4) uint8 image (headless, through EGL)."""
    from .render.offscreen import render

    return render(scene_for(design, look), size, margin=look.margin, **kw)


def write_png(design: Design, look: Look, path, size: tuple[int, int], **kw) -> None:
    """Render to a PNG file, tiled beyond the GPU's limits and written atomically."""
    from .render.offscreen import render_png

    render_png(scene_for(design, look), path, size, margin=look.margin, **kw)
