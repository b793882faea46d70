"""The design file of a design on the sphere: 3D coordinates, written.

The file is the plane's (docs/formats.md, version 2) with a top-level ``"geometry": "sphere"``
and every point an [x, y, z] unit vector: ``complex`` is the sphere complex's own object
(``"sphere": true``, faces, its drawing), ``packing`` the angular radii as a check (full
precision, as the disk's) and, with the derived geometry (``--with-geometry``), the unit centres;
``polygons``, ``rosettes``, ``strands`` and ``crossings`` then hold [x, y, z] points,
``segments`` rows [x0, y0, z0, x1, y1, z1] (the plane's [x0, y0, x1, y1] with z). Reading
(:func:`parse_sphere`) takes the complex and params back; the rest is derived and, as in the
plane, recomputed.

Coordinates are rounded to :data:`SPHERE_DIGITS` decimals: 10⁻¹² on the unit sphere keeps the
unit length to ~10⁻¹² and a strand's turn at a midpoint (a determinant over segment lengths of
~10⁻²) to ~10⁻¹⁰, so the invariants can be checked from the file at the tolerances of
:mod:`freeform.engine.pattern.sphere.motifs` (a plane file's ROUND_REL of 10⁻⁹ would not keep them).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from freeform.engine.complex.sphere import sphere_to_dict
from freeform.engine.design.sphere import SphereDesign
from freeform.engine.errors import DesignFileError, show
from freeform.engine.io.columns import geometry_columns, stats
from freeform.engine.io.decode import FORMAT, VERSION

#: decimals of every motif coordinate in a sphere's design file (module docstring)
SPHERE_DIGITS = 12


def sphere_design_to_dict(
    d: SphereDesign,
    digits: int | None = None,
    *,
    with_geometry: bool = False,
    source: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """The design file of a design on the sphere as a dict (lists at full precision when
    ``digits`` is None, else numpy arrays rounded to ``digits`` decimals, for orjson): the
    recipe and the packing's radii as a check, as the plane's (version 2), and with
    ``with_geometry`` the derived geometry (``encode.geometry_columns``, points [x, y, z])."""
    s = d.structure
    sp = s.packing
    params, extra = _params(d, digits)
    out: dict[str, Any] = {
        "format": FORMAT,
        "version": VERSION,
        "params": params,
        "complex": _complex(s.complex, digits is not None),
        "geometry": "sphere",  # before "packing": the reader's fast path stops there
    }
    if source:
        out["source"] = source
    out["packing"] = {"radii": _full(sp.radii, digits)}
    if with_geometry:
        out["packing"].update(
            centers=_full(sp.centers, digits),
            pole=int(sp.pole),
            angle_error=sp.angle_error,
            tangency_error=sp.tangency_error,
        )
    out["stats"] = stats(d)
    if d.auto_tau is not None:
        out["stats"]["auto_tau"] = d.auto_tau.summary()
    if with_geometry:
        out.update(geometry_columns(d, digits))
        out.update(extra)
    return out


def _points(a, digits: int | None, n: int = 3):
    """Rows of n coordinates: rounded to ``digits`` as an array, or (None) full-precision
    lists."""
    a = np.asarray(a, np.float64).reshape(-1, n)
    return np.round(a, digits) if digits is not None else a.tolist()


def _full(a, digits: int | None):
    """Full precision: an array when the file is written from arrays (``digits`` given)."""
    a = np.asarray(a, np.float64)
    return a if digits is not None else a.tolist()


def _params(d: SphereDesign, digits: int | None):
    """The file's params, and its top-level extras (auto τ's field), as the plane's file."""
    params: dict[str, Any] = {"tau": d.params.tau, "theta_deg": d.params.theta_deg}
    extra: dict[str, Any] = {}
    if d.auto_tau is not None:  # as the plane's file: "auto", its start, the field and account
        params.update(tau="auto", tau_start=d.auto_tau.options.start)
        extra["tau_field"] = _full(d.auto_tau.tau, digits)
    return params, extra


def _complex(sc, arrays: bool) -> dict[str, Any]:
    out = sphere_to_dict(sc)
    if arrays:
        out["faces"] = np.asarray(sc.faces, np.int64)
        out["vertices"] = None if sc.vertices is None else np.asarray(sc.vertices, np.float64)
    return out


def encode_sphere(
    d: SphereDesign,
    extra: dict | None = None,
    gz: bool = False,
    *,
    with_geometry: bool = False,
    source: dict[str, Any] | None = None,
) -> bytes:
    """The file's bytes: compact JSON (orjson), gzip-compressed if ``gz``."""
    import orjson

    data = sphere_design_to_dict(
        d, digits=SPHERE_DIGITS, with_geometry=with_geometry, source=source
    )
    data.update(extra or {})
    seg = data.get("segments")
    if seg is not None and seg.size and not np.isfinite(seg).all():
        row = int(np.argmax(~np.isfinite(seg).all(axis=1)))
        raise ValueError(f"design file: segments[{row}] is not finite")
    raw = orjson.dumps(data, option=orjson.OPT_SERIALIZE_NUMPY)
    if gz:
        import gzip

        return gzip.compress(raw, compresslevel=1, mtime=0)
    return raw


# ----------------------------------------------------------------------------- reading


def is_sphere_data(data: Any) -> bool:
    """Whether parsed file data is a design or complex on the sphere: a top-level
    ``"geometry": "sphere"``, or a ``complex`` (or the top level) with ``"sphere": true``."""
    if not isinstance(data, dict):
        return False
    c = data.get("complex", data)
    return data.get("geometry") == "sphere" or (isinstance(c, dict) and c.get("sphere") is True)


def parse_sphere(data: Any, source: str):
    """(SphereComplex, params dict) of a sphere's design or complex file; errors name the file
    and the field. The coordinates in the file are derived: they are recomputed from these."""
    from freeform.engine.complex.sphere import sphere_from_dict
    from freeform.engine.io.decode import check_head, check_rows, params_from_dict
    from freeform.engine.limits import check

    check_head(data, source)
    c = data.get("complex", data)
    if not isinstance(c, dict):
        raise DesignFileError(f"{source}: missing field 'complex' (an object with 'faces')")
    if data.get("geometry", "sphere") != "sphere":
        raise DesignFileError(
            f"{source}: geometry is {data['geometry']!r} but complex.sphere is true"
        )
    if c.get("sphere") is not True:
        raise DesignFileError(f"{source}: geometry is sphere but complex.sphere is not true")
    _inapplicable(data, c, source)
    faces = c.get("faces")
    if isinstance(faces, list):
        check("faces", len(faces), f"{source}: complex.faces")
    check_rows(c.get("vertices"), source, "complex.vertices", 3)
    _n_vertices(c, faces, source)
    params = data.get("params") or {}
    if not isinstance(params, dict):
        raise DesignFileError(f"{source}: params must be an object")
    # layers, solver: ignored on a sphere; tau "auto" with tau_start: auto τ, recomputed
    allowed = {"tau", "tau_start", "theta_deg", "layers", "solver"}
    unknown = sorted(set(params) - allowed, key=str)
    if unknown:
        raise DesignFileError(
            f"{source}: params.{unknown[0]} is not a parameter of a design on the sphere "
            f"(known: {', '.join(sorted(allowed))})"
        )
    params_from_dict(params, source=source)  # checked here, so errors name the file
    return sphere_from_dict(c, source=source), params


#: the keys of a sphere's ``complex`` object (``engine.complex.sphere.sphere_to_dict``)
SPHERE_COMPLEX_KEYS = ("sphere", "faces", "vertices", "n_vertices")
#: the plane's keys, which do not apply on the sphere (a sphere has no boundary, no torus, and
#: neither gadgets nor per-rosette tuning nor a keep mask are read there)
PLANE_ONLY = ("gadgets", "keep", "region", "rosettes", "torus")


def _is_report(obj) -> bool:
    """A design file's top-level ``rosettes`` as written, the drawn rosettes it reports (a list
    in version 1, the columns of ``--with-geometry`` in version 2), not tuning."""
    return isinstance(obj, list) or (isinstance(obj, dict) and "order" in obj)


def _inapplicable(data: dict, c: dict, source: str) -> None:
    """Refuse, by name, the plane's keys in a sphere's file (``complex.gadgets``, a top-level
    ``keep`` or tuning ``rosettes`` object, ...) and any unknown key of its complex."""
    field = "complex" if c is not data else "the file"
    for key in PLANE_ONLY:
        if key in c:
            raise DesignFileError(
                f"{source}: {'complex.' if c is not data else ''}{key} does not apply to a "
                "complex on the sphere"
            )
    if c is not data:
        for key in ("keep", "rosettes"):  # the top-level forms of the complex's keys
            if key in data and not (key == "rosettes" and _is_report(data[key])):
                raise DesignFileError(f"{source}: {key} does not apply to a complex on the sphere")
        unknown = sorted(set(c) - set(SPHERE_COMPLEX_KEYS), key=str)
        if unknown:
            raise DesignFileError(
                f"{source}: {field}.{show(unknown[0], 40)[1:-1]} is not a key of a sphere's "
                f"complex (known: {', '.join(SPHERE_COMPLEX_KEYS)})"
            )


def _n_vertices(c: dict, faces, source: str) -> None:
    """``complex.n_vertices``, when given: an integer, the vertices the faces name (and the
    number of ``vertices``)."""
    n = c.get("n_vertices")
    if n is None:
        return
    if isinstance(n, bool) or not isinstance(n, int):
        raise DesignFileError(f"{source}: complex.n_vertices must be an integer (got {show(n)})")
    v = c.get("vertices")
    named = (
        1 + max((max(f) for f in faces if isinstance(f, list) and f), default=-1)
        if isinstance(faces, list)
        and all(isinstance(f, list) for f in faces)
        and all(type(x) is int for f in faces for x in f)
        else None
    )
    expected = len(v) if isinstance(v, list) else named
    if expected is not None and n != expected:
        raise DesignFileError(
            f"{source}: complex.n_vertices is {show(n, 40)}, but the "
            f"{'vertices' if isinstance(v, list) else 'faces'} give {expected}"
        )


def read_sphere_design(path):
    """(SphereComplex, params dict) from a sphere's design or complex file (bounded reading,
    as for every design file: :func:`.designread.read_bytes` and :func:`.designread.loads`)."""
    from pathlib import Path

    from freeform.engine.io.decode import loads, read_bytes

    p = Path(path)
    return parse_sphere(loads(read_bytes(p), str(p)), str(p))
