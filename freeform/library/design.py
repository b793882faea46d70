"""The library's design: :func:`design` makes one from the command line's design options,
:func:`load` reads a design file, and :class:`Design` hands out its geometry as numpy arrays,
draws it, saves it and makes cheap variants (docs/library.md walks through it).
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
import io
from pathlib import Path
from typing import Any

import numpy as np

from freeform.engine.design import arrays
from freeform.engine.errors import FreeformError, ParameterError
from freeform.engine.model import Model
from freeform.engine.params import Params
from freeform.export.formats import PICTURES
from freeform.library import options as _options
from freeform.library.options import LOOK_NAMES, named, params, source, split, unknown
from freeform.render.style.look import Look, look_for_geometry
from freeform.sources.generators import Source

#: the side of the picture a notebook shows (``_repr_png_``, ``_repr_svg_``), in pixels
PREVIEW_PX = 480
#: the point of a globe that faces the eye by default (longitude, latitude in degrees), as
#: ``freeform render``'s ``--view``
DEFAULT_VIEW = (30.0, 20.0)


class Design:
    """A finished design: its geometry (numpy arrays), its parameters and how it is drawn.

    Made by :func:`design` or :func:`load`, never directly. The geometry is read-only and
    computed once, on first use:

    ============  ============================================================================
    rosettes      (R,) structured array: ``vertex``, ``order``, ``center`` (D,), ``radius``
    strands       :class:`~freeform.engine.design.arrays.Strands`: ``points`` (P, D),
                  ``ptr`` (S + 1,), ``closed`` (S,); ``design.strands[i]``: strand i's (m, D)
    crossings     (C,) structured array: ``point`` (D,), ``over`` and ``under`` ([strand, k])
    faces         :class:`~freeform.engine.design.arrays.Faces`: ``points``, ``ptr``,
                  ``kind`` ("star", "petal", "other"), ``parity`` (0 or 1)
    polygons      :class:`~freeform.engine.design.arrays.Polygons`: ``points``, ``ptr``,
                  ``kind`` ("cyclic", "pentagon", "hexagon"), ``vertex`` (-1 for a filler)
    segments      (K, 4) float64 [x0, y0, x1, y1]; on the sphere (K, 2, 3) unit vectors
    ============  ============================================================================

    D is 2 in the plane and the Poincaré disk, 3 on the sphere (unit vectors). ``params`` are
    the :class:`~freeform.engine.params.Params` it was made with, ``look`` the
    :class:`~freeform.render.style.look.Look` that :meth:`render` and :meth:`save` draw with
    (each takes changes to it as keyword arguments), ``model`` the engine's
    :class:`~freeform.engine.model.Model` behind it and ``engine`` the engine's design record.
    """

    def __init__(self, model: Model, source: Source | None = None, look: Look | None = None):
        self.model = model
        self.engine = model.design
        self.source = source
        self.look = look or Look()

    # -- what it is ------------------------------------------------------------------------

    @property
    def params(self) -> Params:
        """The parameters it was made with (τ, θ in degrees, layers, solver, ...)."""
        return self.engine.params

    @property
    def geometry(self) -> str:
        """Where it lies: "plane" (flat tori too), "disk" (the Poincaré disk) or "sphere"."""
        return self.engine.geometry_kind

    @property
    def periodic(self) -> bool:
        """Whether it repeats under a lattice (a torus complex: a wallpaper)."""
        return self.engine.periodic

    @functools.cached_property
    def rosettes(self) -> np.ndarray:
        """(R,) structured array, one row per drawn rosette: ``vertex`` (int64), ``order``
        (int64, its star points), ``center`` (float64 (D,)), ``radius`` (float64; on the
        sphere, radians)."""
        return _sealed(arrays.rosettes(self.engine))

    @functools.cached_property
    def strands(self) -> arrays.Strands:
        """The strands: ``points`` (P, D) float64, ``ptr`` (S + 1,) int64, ``closed`` (S,)
        bool; ``len()``, indexing and iteration give each strand's (m, D) points."""
        return arrays.strands(self.engine)

    @functools.cached_property
    def crossings(self) -> np.ndarray:
        """(C,) structured array: ``point`` (float64 (D,)), ``over`` and ``under`` (int64 (2,):
        [strand, k], the strand and the index of the crossing among its points)."""
        return _sealed(arrays.crossings(self.engine))

    @functools.cached_property
    def faces(self) -> arrays.Faces:
        """The faces of the strands' arrangement: ``points`` (P, D), ``ptr`` (F + 1,),
        ``kind`` (F,) str ("star", "petal", "other"), ``parity`` (F,) int64."""
        return arrays.faces(self.engine)

    @functools.cached_property
    def polygons(self) -> arrays.Polygons:
        """The patch's drawn polygons at τ: ``points`` (P, D), ``ptr`` (N + 1,), ``kind`` (N,)
        str ("cyclic", "pentagon", "hexagon"), ``vertex`` (N,) int64 (-1: a filler)."""
        return arrays.polygons(self.engine)

    @property
    def segments(self) -> np.ndarray:
        """The drawn motif segments: (K, 4) float64 [x0, y0, x1, y1]; on the sphere (K, 2, 3)
        unit vectors."""
        return _sealed(np.array(self.engine.segments))

    @property
    def broken_fillers(self) -> int:
        """How many fillers fall back (their strands bend: the motif's rays do not meet)."""
        return int(self.engine.broken_fillers)

    # -- variants --------------------------------------------------------------------------

    def with_params(self, **changes: Any) -> Design:
        """The same complex with other parameters (``tau``, ``theta_deg``, ``layers``, ...;
        ``tau="auto"``). τ and θ reuse the structure (coordinates only, a few vectorised
        passes); layers keep the packing; solver, boundary and geometry pack again."""
        if "tau" in changes and isinstance(changes["tau"], str):
            if changes.pop("tau").strip().lower() != "auto":
                raise ParameterError("tau must be a number or 'auto'")
            changes["tau_auto"] = True
        for k in changes:
            if k not in Params.__dataclass_fields__:
                raise unknown(k, tuple(Params.__dataclass_fields__), "parameter")
        try:
            new = dataclasses.replace(self.params, **changes)
        except FreeformError as e:
            raise named(e) from None
        # Model.rebuilt shares what the changes leave: the structure for τ and θ (LIVE_FIELDS),
        # the packing for layers
        return Design(self.model.rebuilt(new), self.source, self.look)

    def with_look(self, **changes: Any) -> Design:
        """The same design, drawn with these changes to its look (``style``, ``palette``,
        ``band_width``, ...)."""
        return Design(self.model, self.source, self._look(changes))

    # -- pictures and files ----------------------------------------------------------------

    def render(
        self,
        size: int | tuple[int, int] = 1600,
        view: tuple[float, float] | None = None,
        **look: Any,
    ) -> np.ndarray:
        """The design drawn headlessly, as an (H, W, 4) uint8 image (row 0 at the top).

        size : pixels, one number for a square or (W, H)
        view : a globe's (longitude, latitude) facing the eye, in degrees (the sphere's
               designs only; default (30, 20))
        look : changes to :attr:`look`, by field name (``style="filled"``, ...)
        """
        w, h = _size(size)
        lk = self._look(look)
        if self.engine.is_globe:
            from freeform.export.globe import globe_image

            return globe_image(self.engine, lk, self._view((w, h), view))
        from freeform.export.png import render_image

        return render_image(self.engine, lk, (w, h))

    def save(
        self,
        path: str | Path,
        size: int | tuple[int, int] = 1600,
        with_geometry: bool = False,
        **look: Any,
    ) -> Path:
        """Write the design to ``path``, by its suffix: ``.png`` (drawn at ``size``), ``.svg``
        (vectors, ``size`` its nominal pixels), ``.json`` or ``.json.gz`` (the design file,
        docs/formats.md: a recipe, plus the derived geometry with ``with_geometry``). Written
        atomically (a temporary file renamed); returns the path."""
        from freeform.engine.io.atomic import atomic_write, check_output

        out = Path(path)
        kind = _kind(out)
        check_output(out)
        lk = self._look(look)
        w, h = _size(size)
        if kind == "json":
            from freeform.engine.io.encode import encode

            gz = out.name.lower().endswith(".gz")
            origin = None if self.source is None else self.source.provenance()
            data = encode(self.engine, gz=gz, with_geometry=with_geometry, source=origin)
            atomic_write(out, data)
        elif self.engine.is_globe:
            from freeform.export.globe import globe_svg, write_globe_png

            if kind == "svg":
                atomic_write(out, globe_svg(self.engine, lk, self._view((w, h), None)))
            else:
                write_globe_png(self.engine, lk, out, self._view((w, h), None))
        elif kind == "svg":
            from freeform.export.svg import design_svg

            atomic_write(out, design_svg(self.engine, lk, (w, h)))
        else:
            from freeform.export.png import write_png

            write_png(self.engine, lk, out, (w, h))
        return out

    def _look(self, changes: dict[str, Any]) -> Look:
        for k in changes:
            if k not in LOOK_NAMES:
                raise unknown(k, LOOK_NAMES, "look option")
        lk = dataclasses.replace(self.look, **changes) if changes else self.look
        given = [f.name for f in dataclasses.fields(Look) if getattr(lk, f.name) != f.default]
        return look_for_geometry(lk, self.engine.structure.packing.geometry, given)

    def _view(self, size: tuple[int, int], view):
        from freeform.render.globe.view import GlobeView

        lon, lat = DEFAULT_VIEW if view is None else view
        return GlobeView.looking_at(size, float(lon), float(lat))

    # -- in a notebook ---------------------------------------------------------------------

    def _repr_png_(self) -> bytes:
        """A PREVIEW_PX picture, for Jupyter."""
        from freeform.render.png import PngWriter

        img = self.render(PREVIEW_PX)
        buf = io.BytesIO()
        writer = PngWriter(buf, img.shape[1], img.shape[0], 4)
        writer.write_rows(np.ascontiguousarray(img))
        writer.close()
        return buf.getvalue()

    def _repr_svg_(self) -> str:
        """The drawing as SVG, PREVIEW_PX pixels, for Jupyter."""
        size = (PREVIEW_PX, PREVIEW_PX)
        if self.engine.is_globe:
            from freeform.export.globe import globe_svg

            return globe_svg(self.engine, self.look, self._view(size, None))
        from freeform.export.svg import design_svg

        return design_svg(self.engine, self._look({}), size)

    def __repr__(self) -> str:
        orders = np.unique(self.rosettes["order"])
        n = len(self.rosettes)
        span = f"{orders[0]}–{orders[-1]}" if len(orders) > 1 else str(orders[0]) if n else "-"
        p = self.params
        tau = "auto" if p.tau_auto else f"{p.tau:g}"
        where = "" if self.geometry == "plane" and not self.periodic else f", {self._where()}"
        return (
            f"<Design: {n} rosette{'' if n == 1 else 's'}, order{'s' if len(orders) > 1 else ''} "
            f"{span}, τ {tau}, θ {p.theta_deg:g}°{where}>"
        )

    def _where(self) -> str:
        if self.periodic:
            return "periodic"
        return {"disk": "Poincaré disk", "sphere": "sphere"}.get(self.geometry, self.geometry)


def design(complex: str = "delaunay", **options: Any) -> Design:
    """A design from a generator (``complex="delaunay"``, ``"torus-hex"``, ``"sphere"``, ...;
    ``freeform.generators()`` lists them) or a design or complex file (``"x.json"``), with the
    command line's design options as keyword arguments: the generator's (``points``, ``seed``,
    ``grid``, ...), the parameters (``tau``, ``theta_deg``, ``layers``, ``solver``, ``boundary``,
    ``geometry``) and the look it is drawn with (``style``, ``palette``, ...). Every value is
    checked first; an error names the parameter.

    >>> # d = design(points=300, tau=0.7)
    """
    src_opts, par_opts, look_opts = split(options)
    try:
        src = source(complex=complex, **src_opts)
        look = Look(**look_opts)
        if src.is_file:
            return _from_file(src, par_opts, look)
        from freeform.sources.load import load_any

        cx, stored = load_any(src)
        return Design(Model(cx, params(src, **par_opts)), src, look)
    except FreeformError as e:
        raise named(e) from None


# help(design) and a notebook's completion list every option, with its default
design.__signature__ = _options.signature(
    inspect.Parameter("complex", inspect.Parameter.POSITIONAL_OR_KEYWORD, default="delaunay")
)


def load(path: str | Path, **options: Any) -> Design:
    """The design a design file (``.json``, ``.json.gz``; docs/formats.md) describes, rebuilt
    from its recipe; ``options`` override its parameters or set the look."""
    return design(str(path), **options)


def _from_file(src: Source, par_opts: dict, look: Look) -> Design:
    import warnings

    from freeform.engine.io.decode import rebuilt_check
    from freeform.engine.io.encode import params_from_dict
    from freeform.sources.load import load_any

    cx, stored = load_any(src)
    base = params_from_dict(stored, Params(), source=src.complex)
    p = dataclasses.replace(base, **par_opts) if par_opts else base
    d = Design(Model(cx, p), src, look)
    if not par_opts:  # the file's own parameters: the rebuilt packing must be the file's
        note = rebuilt_check(src.complex, d.engine)
        if note is not None:
            warnings.warn(note, stacklevel=3)
    return d


def _size(size) -> tuple[int, int]:
    if isinstance(size, (int, np.integer)) and not isinstance(size, bool):
        w = h = int(size)
    else:
        try:
            w, h = (int(v) for v in size)
        except (TypeError, ValueError):
            raise ParameterError(f"size must be pixels or (W, H) (got {size!r})") from None
    if not (1 <= w <= 65536 and 1 <= h <= 65536):
        raise ParameterError(f"size must be 1 to 65536 pixels a side (got {w}x{h})")
    return w, h


def _kind(path: Path) -> str:
    name = path.name.lower()
    kinds = {**{s: s[1:] for s in PICTURES}, ".json": "json", ".json.gz": "json"}
    for suffix, kind in kinds.items():
        if name.endswith(suffix):
            return kind
    raise ParameterError(f"{path}: save writes {', '.join(kinds)}")


def _sealed(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a
