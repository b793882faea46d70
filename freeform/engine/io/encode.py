"""The design file (docs/formats.md, the README): JSON out, and complexes (with params) back in.

Writing is a pure function to a dict (:func:`design_to_dict`); the CLI writes it atomically.
Reading accepts a whole design file or just ``{"complex": {...}}`` with optional ``params`` and
a keep mask, and reports problems naming the file and the field.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from freeform.engine.complex.triangulation import Complex
from freeform.engine.design.planar import Design
from freeform.engine.design.sphere import SphereDesign
from freeform.engine.io.columns import geometry_columns, stats

# reading is designread's (re-exported: callers read and write through this module)
from freeform.engine.io.decode import FORMAT, VERSION, loads, params_from_dict, parse, read_file  # noqa: F401
from freeform.engine.io.sphere import encode_sphere
from freeform.engine.pattern.tuning import tuning_to_dict

#: Coordinates are written rounded to this fraction of the design's size: the float64 layout
#: is only good to about TANGENCY_TOL (1e-9) relative anyway, and fewer digits are a smaller,
#: faster file. Decimal places, not binary steps, so that each number prints short.
ROUND_REL = 1e-9


def _pairs(a: np.ndarray) -> list:
    return np.asarray(a, np.float64).reshape(-1, 2).tolist()


def coordinate_digits(d: Design) -> int:
    """Decimal places that keep every coordinate within ROUND_REL of the design's size (the
    larger side of the circles' bounding box): the smallest k with 10^-k <= ROUND_REL·size."""
    pk = d.structure.packing
    c, r = pk.centers, pk.radii
    size = 1.0
    if len(c):
        lo, hi = (c - r[:, None]).min(0), (c + r[:, None]).max(0)
        size = max(float((hi - lo).max()), 1e-300)
    return max(0, math.ceil(-math.log10(ROUND_REL * size) - 1e-12))


def design_to_dict(
    d: Design,
    extra: dict[str, Any] | None = None,
    *,
    digits: int | None = None,
    with_geometry: bool = False,
    source: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """The design file (version 2, docs/formats.md) as a dict: the recipe (what determines the
    design: the params, the complex with its keep mask, gadgets, region and per-rosette tuning,
    the geometry; ``source``, the generator and its options, as provenance) and the packing's
    radii as a check; with ``with_geometry`` the derived geometry too (:func:`geometry_columns`).

    ``digits=None``: JSON-ready lists at full precision (for tests and small uses). With
    ``digits`` (see :func:`coordinate_digits`): coordinates rounded to that many decimals and
    kept as numpy arrays, for :func:`encode` (orjson writes arrays without Python lists).
    """
    s = d.structure
    out: dict[str, Any] = {
        "format": FORMAT,
        "version": VERSION,
        "params": _params_dict(d),
        "complex": complex_to_dict(s.complex, arrays=digits is not None),
    }
    if d.params.geometry != "plane":  # before "packing": the reader's fast path stops there
        out["geometry"] = d.params.geometry
    if source:
        out["source"] = source
    packing = _packing_dict(s.packing, digits)
    out["packing"] = packing if with_geometry else {"radii": packing["radii"]}
    out["stats"] = stats(d)
    if d.auto_tau is not None:  # quality branch: how the per-circle τ was found
        out["stats"]["auto_tau"] = d.auto_tau.summary()
    if with_geometry:
        out.update(geometry_columns(d, digits))
        if d.auto_tau is not None:
            out["tau_field"] = d.auto_tau.tau.tolist()
    if extra:
        out.update(extra)
    return out


def _xy(a, n: int = 2, *, digits: int | None):
    """Rows of n coordinates: rounded to ``digits`` decimals as an array, or (None) lists."""
    a = np.asarray(a, np.float64).reshape(-1, n)
    return np.round(a, digits) if digits is not None else a.tolist()


def _packing_dict(pk, digits: int | None) -> dict[str, Any]:
    """The packing: centres and radii (rounded in the plane; in the disk every digit is kept,
    since its rim circles are ~1e-4 of the design's size and rounded to ROUND_REL of the size
    they would lose their tangency), the lattice and tile of a torus, and the errors."""
    arrays = digits is not None
    if pk.geometry == "plane":
        centers = _xy(pk.centers, digits=digits)
        radii = np.asarray(pk.radii, np.float64)
        radii = np.round(radii, digits) if arrays else radii.tolist()
    else:
        centers = np.asarray(pk.centers, np.float64).reshape(-1, 2)
        radii = np.asarray(pk.radii, np.float64).reshape(-1)
        centers, radii = (centers, radii) if arrays else (centers.tolist(), radii.tolist())
    return {
        "centers": centers,
        "radii": radii,
        "lattice": None if pk.lattice is None else _xy(pk.lattice, digits=digits),
        "tile": None if pk.lattice is None else _tile(pk.lattice),
        "angle_error": pk.angle_error,
        "tangency_error": pk.tangency_error,
    }


def _tile(lattice) -> dict[str, Any]:
    """How one period cell tiles (the renderer's ``export.tile``): the rectangle
    ``width × height`` repeats in rows shifted by ``row_offset`` (w2's x modulo w1, world
    units); after ``rect_rows`` rows (0: none within 16) the rows realign."""
    w1, w2 = complex(*lattice[0]), complex(*lattice[1])
    a = abs(w1)
    along = (np.conj(w1) * w2) / a
    h = abs(along.imag)
    offset = float((along.real * np.sign(along.imag)) % a)
    offset = 0.0 if min(offset, a - offset) <= 1e-9 * a else offset
    rows = next(
        (n for n in range(1, 17) if min((n * offset) % a, a - (n * offset) % a) <= 1e-6 * a), 0
    )
    return {"width": a, "height": h, "row_offset": offset, "rect_rows": rows}


def _params_dict(d: Design) -> dict[str, Any]:
    """params of the design file; a per-circle τ is written as tau "auto" with its start
    (the values themselves are the top-level ``tau_field``, one per circle)."""
    p = d.params
    out: dict[str, Any] = {
        "tau": p.tau,
        "theta_deg": p.theta_deg,
        "layers": p.layers,
        "solver": p.solver,
    }
    if p.boundary != "formula":  # files without the key pack by the formula
        out["boundary"] = p.boundary
    if d.auto_tau is not None:
        out["tau"] = "auto"
        out["tau_start"] = d.auto_tau.options.start
    return out


def complex_to_dict(cx: Complex, arrays: bool = False) -> dict[str, Any]:
    """The complex as the design file stores it. Its own drawing (``vertices``) is input, not
    layout: it is written at full precision. ``arrays``: numpy arrays instead of lists."""
    conv = (lambda a: a) if arrays else (lambda a: a.tolist())  # noqa: E731
    v = None if cx.vertices is None else np.asarray(cx.vertices, np.float64).reshape(-1, 2)
    out = {
        "vertices": None if v is None else conv(v),
        "n_vertices": cx.n_vertices,
        "faces": conv(np.asarray(cx.faces, np.int64)),
        "torus": cx.torus,
        "gadgets": {
            "square": conv(np.asarray(cx.gadgets.square, np.int64)),
            "bowtie": conv(np.asarray(cx.gadgets.bowtie, np.int64).reshape(-1, 2)),
        },
        "keep": None if cx.keep is None else conv(np.asarray(cx.keep, bool)),
        "rosettes": tuning_to_dict(cx.tuning),
    }
    if cx.region is not None:  # written only for region designs (full precision: input)
        out["region"] = [conv(np.asarray(r, np.float64)) for r in cx.region]
    if cx.symmetry is not None:  # the group and its frame; the permutation is found again
        sym = cx.symmetry
        out["symmetry"] = {
            "group": str(sym.group),
            "centre": [float(v) for v in sym.centre],
            "axis_deg": math.degrees(sym.axis),
        }
    if cx.disk_radii is not None:  # a regular tessellation's packing (full precision: input)
        out["disk_radii"] = conv(np.asarray(cx.disk_radii, np.float64))
    return out


def encode(
    d: Design | SphereDesign,
    extra: dict[str, Any] | None = None,
    gz: bool = False,
    *,
    with_geometry: bool = False,
    source: dict[str, Any] | None = None,
) -> bytes:
    """The design file's bytes: compact JSON (orjson, coordinates rounded by
    :func:`coordinate_digits`), gzip-compressed if ``gz`` (level 1: most of the gain, fast);
    the recipe, and the derived geometry with ``with_geometry`` (:func:`design_to_dict`)."""
    import orjson

    if d.is_globe:  # 3D points, "geometry": "sphere"
        return encode_sphere(d, extra, gz, with_geometry=with_geometry, source=source)
    data = design_to_dict(
        d, extra, digits=coordinate_digits(d), with_geometry=with_geometry, source=source
    )
    _check_finite(data)
    raw = orjson.dumps(data, option=orjson.OPT_SERIALIZE_NUMPY)
    if gz:
        import gzip

        return gzip.compress(raw, compresslevel=1, mtime=0)
    return raw


def _check_finite(data: dict) -> None:
    """orjson writes NaN as null; a design file never holds either (json.dumps refused NaN)."""
    for key in ("segments",):
        a = data.get(key)
        if isinstance(a, np.ndarray) and a.size and not np.isfinite(a).all():
            row = int(np.argmax(~np.isfinite(a).all(axis=1)))
            raise ValueError(f"design file: {key}[{row}] is not finite")
    c = data["packing"].get("centers", data["packing"]["radii"])
    if isinstance(c, np.ndarray) and c.size and not np.isfinite(c).all():
        raise ValueError("design file: the packing holds a non-finite value")


def dumps(d: Design, extra: dict[str, Any] | None = None, *, with_geometry: bool = False) -> str:
    """The design file as text (see :func:`encode`)."""
    return encode(d, extra, with_geometry=with_geometry).decode("utf-8")
