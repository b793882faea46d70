"""Reading design and complex files: the bytes (gzip, the fast leading-fields path, the bounded
parser of :mod:`freeform.engine.io.bounded_json`), then every field checked and named
(``design.json: complex.faces[3]``). :mod:`freeform.engine.io.encode` writes what this reads, and
re-exports these functions."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from freeform.engine.complex.triangulation import Complex, Gadgets, make_complex
from freeform.engine.errors import ComplexError, DesignFileError, ParameterError, show
from freeform.engine.io.bounded_json import gunzip, loads_text
from freeform.engine.io.inputs import read_input
from freeform.engine.params import Params, validate
from freeform.engine.pattern.tuning import parse_rosettes
from freeform.engine.records import frozen

FORMAT = "freeform-design"
VERSION = 1


def _leading_fields(raw: bytes) -> dict | None:
    """A design file as :func:`encode` writes it, parsed only up to the fields a reader uses.

    Reading needs format, version, params and complex, which :func:`encode` writes first; the
    rest (packing, polygons, segments, strands, ...: 95 % of the bytes at 20k points) is
    derived and recomputed, and materialising it as Python lists costs seconds. So: cut before
    ``,"packing":`` and parse the head alone. Anything unexpected (another writer's key order,
    a string that happens to hold the marker, a file that does not end with its closing brace,
    i.e. a truncated one) returns None and the caller parses the whole file.
    """
    import orjson

    if not raw.startswith(b'{"format":"freeform-design"') or not raw.rstrip().endswith(b"}"):
        return None
    cut = raw.find(b',"packing":')
    if cut < 0:
        return None
    try:
        data = orjson.loads(raw[:cut] + b"}")
    except orjson.JSONDecodeError:
        return None
    return data if isinstance(data, dict) and isinstance(data.get("complex"), dict) else None


def loads(raw: bytes, source: str) -> Any:
    """Design-file bytes → data (gzip-compressed or not, recognised by their magic number).

    A file as :func:`encode` writes it is read by its leading fields alone (fast, orjson);
    anything else goes through the careful parser, which refuses what the engine cannot take:
    nesting deeper than the limit, a number longer than the limit (a 400-digit coordinate, a
    5,000-digit index). NaN and Infinity pass, to be refused by name where they stand.
    """
    if raw[:2] == b"\x1f\x8b":
        raw = gunzip(raw, source)
    lead = _leading_fields(raw)
    if lead is not None:
        return lead
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise DesignFileError(f"{source}: cannot read: not UTF-8 text (byte {e.start})") from None
    return loads_text(text, source)


def read_file(path: str | Path) -> tuple[Complex, dict[str, Any]]:
    """Read a complex (and the params stored with it) from a design or complex file.

    Returns (complex, params dict possibly empty, already checked). Raises DesignFileError
    naming the file and the field, or ComplexError naming the file and the face/vertex. The
    file's size, its nesting and the length of each number are checked against
    :mod:`freeform.engine.limits` before they are parsed.
    """
    p = Path(path)
    return parse(loads(read_bytes(p), str(p)), str(p))


def read_bytes(path: str | Path) -> bytes:
    """A file's bytes, refusing a folder, a missing or unreadable file, one that is not a
    regular file, or one over the file size limit (:func:`.inputs.read_input`)."""
    return read_input(path, "file", "file_bytes")


def check_head(data: Any, source: str) -> None:
    """The top level of any design file: an object, of this format and version."""
    if not isinstance(data, dict):
        raise DesignFileError(f"{source}: expected a JSON object at the top level")
    if "format" in data and data["format"] != FORMAT:
        raise DesignFileError(f"{source}: format is {show(data['format'])}, expected {FORMAT!r}")
    if "version" in data and data["version"] != VERSION:
        raise DesignFileError(
            f"{source}: version {show(data['version'])} is not supported "
            f"(this program reads version {VERSION})"
        )


#: the top-level ``geometry`` key: where the design lies (absent: the plane, as in files
#: written before the disk and the sphere). "sphere" files have 3D points and are read by
#: ``sphere_designfile.parse_sphere`` (their complex is a triangulated sphere)
GEOMETRIES = ("plane", "disk", "sphere")


def parse(data: Any, source: str) -> tuple[Complex, dict[str, Any]]:
    """The complex and the params of a design or complex file's object (its fields checked,
    every error a :class:`DesignFileError` or :class:`ComplexError` naming the file and the
    field)."""
    check_head(data, source)
    if data.get("geometry") == "sphere" or (
        isinstance(data.get("complex"), dict) and data["complex"].get("sphere") is True
    ):
        raise DesignFileError(
            f"{source}: a design on the sphere (geometry sphere, 3D points), not a plane or "
            "disk complex"
        )
    c = data.get("complex")
    if not isinstance(c, dict):
        raise DesignFileError(f"{source}: missing field 'complex' (an object with 'faces')")
    if "faces" not in c and c.get("vertices") is None:
        raise DesignFileError(
            f"{source}: complex.faces is missing (give faces, or vertices alone to have them "
            "triangulated by Delaunay)"
        )
    check_keys(c, COMPLEX_KEYS, source, "complex")
    params = _file_params(data, source)
    cx = _with_rosettes(_file_complex(c, data, source), data, source)
    region = _region(c.get("region"), source)
    return (cx if region is None else replace(cx, region=region)), params


#: the keys of a plane or disk file's ``complex`` object (docs/formats.md); any other is
#: refused by name (``sphere`` is false here: a true one is read as a sphere)
COMPLEX_KEYS = (
    "faces",
    "vertices",
    "n_vertices",
    "torus",
    "gadgets",
    "keep",
    "rosettes",
    "region",
    "sphere",
)
#: the keys of ``complex.gadgets``
GADGET_KEYS = ("square", "bowtie")


def check_keys(obj: dict, known, source: str, field: str) -> None:
    """Refuse a key of the object at ``field`` that is not in ``known``, by name."""
    unknown = sorted(set(obj) - set(known), key=str)
    if unknown:
        raise DesignFileError(
            f"{source}: {field}.{show(unknown[0], 40)[1:-1]} is not a key of {field} "
            f"(known: {', '.join(sorted(known))})"
        )


def check_rows(rows: Any, source: str, field: str, n: int = 2) -> None:
    """Refuse a list of points that is not a list of rows of ``n`` JSON numbers (a boolean or
    a string is not a number here); None passes (no points)."""
    if rows is None:
        return
    what = "[x, y]" if n == 2 else "[x, y, z]"
    if not isinstance(rows, list):
        raise DesignFileError(f"{source}: {field} must be a list of {what} points or null")
    for i, q in enumerate(rows):
        if not (type(q) is list and len(q) == n and all(type(v) in (int, float) for v in q)):
            raise DesignFileError(f"{source}: {field}[{i}] must be {what} of numbers")


#: the fields a file's ``params`` may hold
PARAM_FIELDS = (
    "tau",
    "tau_start",
    "tau_auto",
    "theta_deg",
    "layers",
    "solver",
    "geometry",
    "boundary",
)


def _file_params(data: dict, source: str) -> dict[str, Any]:
    """The file's params (with the top-level ``geometry``), checked here so that errors name
    the file."""
    params = data.get("params") or {}
    if not isinstance(params, dict):
        raise DesignFileError(f"{source}: params must be an object")
    known = set(PARAM_FIELDS)
    unknown = sorted(set(params) - known, key=str)
    if unknown:
        raise DesignFileError(
            f"{source}: params.{show(unknown[0])[1:-1]} is not a parameter "
            f"(known: {', '.join(sorted(known))})"
        )
    geometry = data.get("geometry")
    if geometry is not None:  # top level (docs/formats.md); params.geometry is accepted too
        choices = Params.__dataclass_fields__["geometry"].metadata["choices"]
        if geometry not in choices:
            raise DesignFileError(
                f"{source}: geometry must be one of {', '.join(GEOMETRIES)} (got {show(geometry)})"
            )
        params = {**params, "geometry": geometry}
    params_from_dict(params, source=source)
    return params


def _file_complex(c: dict, data: dict, source: str) -> Complex:
    """The file's complex object as a :class:`Complex` (faces, or Delaunay of the vertices;
    torus, keep, gadgets, n_vertices)."""
    torus = c.get("torus", False)
    if not isinstance(torus, bool):
        raise DesignFileError(f"{source}: complex.torus must be true or false (got {show(torus)})")
    keep = c.get("keep", data.get("keep"))
    check_rows(c.get("vertices"), source, "complex.vertices")
    gadgets = _gadgets(c.get("gadgets"), source)
    n_vertices = c.get("n_vertices")
    if n_vertices is not None and (isinstance(n_vertices, bool) or not isinstance(n_vertices, int)):
        raise DesignFileError(
            f"{source}: complex.n_vertices must be an integer (got {show(n_vertices)})"
        )
    try:
        return make_complex(
            c["faces"] if "faces" in c else _delaunay(c["vertices"], source),
            c.get("vertices"),
            n_vertices=n_vertices,
            torus=torus,
            keep=_keep(keep, source),
            gadgets=gadgets,
            source=source,
            field="complex.",
        )
    except ComplexError:
        raise
    except (TypeError, ValueError, OverflowError) as e:
        raise DesignFileError(f"{source}: complex is malformed: {show(str(e))[1:-1]}") from None


def _region(rings, source):
    """``complex.region``: the outer ring, then the holes, each a list of at least three
    finite [x, y] (checked for shape only here: the region was valid when it was made)."""
    if rings is None:
        return None
    bad = (
        f"{source}: complex.region must be a list of rings (outer first, then holes), each "
        "a list of at least 3 [x, y] points"
    )
    if not isinstance(rings, list) or not rings:
        raise DesignFileError(bad)
    out = []
    for k, ring in enumerate(rings):
        try:
            check_rows(ring, source, f"complex.region[{k}]")
            a = np.asarray(ring, np.float64)
        except (TypeError, ValueError, DesignFileError):
            raise DesignFileError(f"{bad} (ring {k} is not)") from None
        if a.ndim != 2 or a.shape[1] != 2 or len(a) < 3 or not np.isfinite(a).all():
            raise DesignFileError(f"{bad} (ring {k} is not)")
        out.append(frozen(a))
    return tuple(out)


def _with_rosettes(cx: Complex, data: dict, source: str) -> Complex:
    """The complex with its per-rosette tuning (engine.pattern.tuning): ``complex.rosettes``, or a
    top-level ``rosettes`` object (a design file's top-level ``rosettes`` is the list of drawn
    rosettes it reports, not tuning: that list is ignored here)."""
    import dataclasses

    c = data["complex"]
    key, obj = "complex.rosettes", c.get("rosettes")
    if obj is None and isinstance(data.get("rosettes"), dict):
        key, obj = "rosettes", data["rosettes"]
    t = parse_rosettes(obj, cx.n_vertices, cx.topology.boundary, source, key)
    return cx if t is None else dataclasses.replace(cx, tuning=t)


def _delaunay(vertices, source):
    """Faces for a complex file that gives vertices without faces."""
    from freeform.engine.complex.points import check_points, delaunay_faces

    return delaunay_faces(check_points(vertices, f"{source}: complex.vertices"))


def _keep(keep, source):
    if keep is None:
        return None
    if not isinstance(keep, list) or not all(isinstance(k, (bool, int)) for k in keep):
        raise DesignFileError(f"{source}: complex.keep must be a list of booleans, one per vertex")
    return np.asarray(keep, bool)


def _gadgets(g, source) -> Gadgets:
    if g is None:
        return Gadgets()
    if not isinstance(g, dict):
        raise DesignFileError(f"{source}: complex.gadgets must be an object")
    check_keys(g, GADGET_KEYS, source, "complex.gadgets")
    sq_in, bt_in = g.get("square", []), g.get("bowtie", [])
    try:
        sq = np.asarray(sq_in, np.float64).reshape(-1)
        bt = np.asarray(bt_in, np.float64)
        if not (
            isinstance(sq_in, list)
            and isinstance(bt_in, list)
            and all(not isinstance(x, list) for x in sq_in)
            and all(isinstance(e, list) and len(e) == 2 for e in bt_in)
        ):
            raise ValueError
    except (TypeError, ValueError):
        raise DesignFileError(
            f"{source}: complex.gadgets: square must be a list of vertices, "
            "bowtie a list of [a, b] edges"
        ) from None
    every = np.concatenate([sq, bt.ravel()])
    bad = [x for x in every if not (float(x).is_integer() and 0 <= x < 2**53)]
    if bad:
        raise DesignFileError(
            f"{source}: complex.gadgets names {show(float(bad[0]))}, not a vertex index"
        )
    return Gadgets(
        square=frozen(sq.astype(np.int64)), bowtie=frozen(bt.reshape(-1, 2).astype(np.int64))
    )


def params_from_dict(
    d: dict[str, Any], base: Params | None = None, source: str | None = None
) -> Params:
    """The params of a design file over ``base``. With ``source`` (the file), errors name
    the file and the field: ``design.json: params.tau must be ...``."""
    base = base or Params()
    changes = {}
    d = dict(d)
    # tau "auto" (quality branch): per-polygon τ, starting from tau_start. The stored per-circle
    # values are not read back: like the packing, the field is recomputed (deterministically)
    # from the complex and the params.
    start = d.pop("tau_start", None)
    where = "tau_start" if start is not None else "tau"
    if d.get("tau") == "auto":
        d["tau"] = start if start is not None else base.tau
        d["tau_auto"] = True
    elif start is not None:
        where = "tau"
    for k, v in d.items():
        if k == "layers" and isinstance(v, float) and math.isfinite(v) and v.is_integer():
            v = int(v)
        changes[k] = v

    def name(field: str) -> str:
        f = where if field == "tau" else field
        return f"{source}: params.{f}" if source else f"params.{f}"

    try:
        return validate(replace(base, **changes), name)
    except TypeError as e:  # an unknown field (callers outside parse)
        raise ParameterError(f"{name('')[:-1]}: {e}") from None
