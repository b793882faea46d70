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

from freeform.engine.complex.symmetry import invariant, make_symmetry, parse_group
from freeform.engine.complex.triangulation import Complex, Gadgets, make_complex
from freeform.engine.errors import ComplexError, DesignFileError, ParameterError, show
from freeform.engine.io.bounded_json import gunzip, loads_text
from freeform.engine.io.inputs import read_input
from freeform.engine.params import DISK_GEOMETRIES, Params, validate
from freeform.engine.pattern.tuning import parse_rosettes
from freeform.engine.records import frozen

FORMAT = "freeform-design"
#: the version written (2: a recipe, the derived geometry optional); every version in
#: READ_VERSIONS is read (1: every derived coordinate written, all of it recomputed on reading)
VERSION = 2
READ_VERSIONS = (1, 2)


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
    kind = _other_kind(raw)
    if kind is not None:
        raise DesignFileError(f"{source}: {kind}, not a design or complex file (JSON)")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise DesignFileError(f"{source}: cannot read: not UTF-8 text (byte {e.start})") from None
    return loads_text(text, source)


#: what a file that is not JSON is, by its first bytes, and what takes it instead
_KINDS = (
    (b"\x89PNG", "a PNG image (--density takes one, to grade a region's points)"),
    (b"\xff\xd8\xff", "a JPEG image"),
    (b"GIF8", "a GIF image"),
    (b"%PDF", "a PDF document"),
    (b"PK\x03\x04", "a zip archive"),
)


def _other_kind(raw: bytes) -> str | None:
    """What a file plainly is when it is not JSON (an image, an SVG, a CSV of points), by its
    first bytes; None when it may be JSON (the parser then says what is wrong)."""
    for magic, kind in _KINDS:
        if raw.startswith(magic):
            return kind
    head = raw[:512].lstrip().lower()
    if head.startswith(b"<?xml") or head.startswith(b"<svg") or b"<svg" in head[:256]:
        return "an SVG drawing (--complex region --region FILE.svg fills its closed paths)"
    first = head.split(b"\n", 1)[0]
    if first and first[:1] not in (b"{", b"[") and b"," in first:
        return "a CSV file (--complex points --points-file FILE.csv triangulates its points)"
    return None


def read_file(path: str | Path) -> tuple[Complex, dict[str, Any]]:
    """Read a complex (and the params stored with it) from a design or complex file.

    Returns (complex, params dict possibly empty, already checked). Raises DesignFileError
    naming the file and the field, or ComplexError naming the file and the face/vertex. The
    file's size, its nesting and the length of each number are checked against
    :mod:`freeform.engine.limits` before they are parsed.
    """
    p = Path(path)
    return parse(loads(read_bytes(p), str(p)), str(p))


def stored_radii(raw: bytes) -> np.ndarray | None:
    """(V,) float64: the packing's radii a design file holds (the check of a recipe; as
    :func:`encode` writes it, ``packing`` ends where ``stats`` begins), or None if it holds
    none."""
    import orjson

    if raw[:2] == b"\x1f\x8b":
        raw = gunzip(raw, "design file")
    a, b = raw.find(b',"packing":'), raw.find(b',"stats":')
    try:
        if 0 <= a < b:  # as encode writes it: the packing alone
            packing = orjson.loads(raw[a + 11 : b])
        else:  # another writer's layout: the whole file
            whole = orjson.loads(raw)
            packing = whole.get("packing") if isinstance(whole, dict) else None
    except orjson.JSONDecodeError:
        return None
    radii = packing.get("radii") if isinstance(packing, dict) else None
    try:
        return None if radii is None else np.asarray(radii, np.float64).reshape(-1)
    except (TypeError, ValueError):
        return None


def file_source(path: str | Path) -> dict | None:
    """The provenance a design file records (``source``: the generator and its options it was
    first made with), or None: a file made from a file keeps its origin."""
    try:
        data = loads(read_bytes(path), str(path))
    except (DesignFileError, OSError):
        return None
    found = data.get("source") if isinstance(data, dict) else None
    return found if isinstance(found, dict) else None


def rebuilt_check(path: str | Path, design) -> str | None:
    """A warning when the design rebuilt from the file at ``path`` does not pack as the file
    says (its radii differ from the file's by more than 1e-6 of the design's size: the file was
    written by another version of the solver, or edited), else None. Files without radii (a
    complex file) pass."""
    try:
        radii = stored_radii(read_bytes(path))
    except (DesignFileError, OSError):
        return None
    if radii is None:
        return None
    got = np.asarray(design.structure.packing.radii, np.float64).reshape(-1)
    if len(got) != len(radii):
        return f"{path}: the file lists {len(radii)} radii for {len(got)} circles"
    pk = design.structure.packing
    c = np.asarray(pk.centers, np.float64).reshape(len(got), -1)
    size = float(np.ptp(c, axis=0).max() + 2 * got.max()) if len(got) else 1.0
    off = np.abs(got - radii)
    worst = int(np.argmax(off)) if len(off) else 0
    if len(off) and off[worst] > 1e-6 * size:
        return (
            f"{path}: the packing rebuilt from the recipe differs from the file's (circle "
            f"{worst}'s radius by {off[worst] / size:.1e} of the design's size): written by "
            "another version, or edited?"
        )
    return None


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
    if "version" in data and data["version"] not in READ_VERSIONS:
        raise DesignFileError(
            f"{source}: version {show(data['version'])} is not supported "
            f"(this program reads versions {' and '.join(map(str, READ_VERSIONS))})"
        )


#: the top-level ``geometry`` key: where the design lies (absent: the plane, as in files
#: written before the disk and the sphere). "sphere" files have 3D points and are read by
#: ``sphere_designfile.parse_sphere`` (their complex is a triangulated sphere)
GEOMETRIES = ("plane", *DISK_GEOMETRIES, "sphere")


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
    cx = cx if region is None else replace(cx, region=region)
    cx = _with_symmetry(cx, c.get("symmetry"), source)
    radii = _disk_radii(c.get("disk_radii"), cx.n_vertices, source)
    return (cx if radii is None else replace(cx, disk_radii=radii)), params


def _disk_radii(radii, n: int, source: str):
    """``complex.disk_radii``: the hyperbolic radii of a regular tessellation's regular packing
    (``engine.complex.regular``), one positive finite number per vertex, or None."""
    if radii is None:
        return None
    bad = f"{source}: complex.disk_radii must be a list of {n} positive numbers"
    try:
        a = np.asarray(radii, np.float64)
    except (TypeError, ValueError):
        raise DesignFileError(bad) from None
    if a.shape != (n,) or not np.isfinite(a).all() or (a <= 0).any():
        raise DesignFileError(bad)
    return frozen(a)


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
    "disk_radii",
    "sphere",
    "symmetry",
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


#: the keys of ``complex.symmetry``
SYMMETRY_KEYS = ("group", "centre", "axis_deg")


def _with_symmetry(cx: Complex, obj, source: str) -> Complex:
    """``complex.symmetry`` {group "d8", centre [x, y], axis_deg}: the rosette group the
    complex's drawing and faces have, checked (every vertex's image a vertex, every face's a
    face) and its permutation of the vertices found again."""
    if obj is None:
        return cx
    field = "complex.symmetry"
    if not isinstance(obj, dict):
        raise DesignFileError(f"{source}: {field} must be an object {{group, centre, axis_deg}}")
    check_keys(obj, SYMMETRY_KEYS, source, field)
    if cx.torus:
        return _with_wallpaper(cx, obj, source)
    centre, axis = obj.get("centre"), obj.get("axis_deg", 0.0)
    if not _is_pair(centre) or type(axis) not in (int, float) or not math.isfinite(axis):
        raise DesignFileError(f"{source}: {field} needs centre [x, y] and axis_deg, finite numbers")
    if cx.vertices is None:
        raise DesignFileError(f"{source}: {field} needs a planar complex with vertices")
    try:
        group = parse_group(obj.get("group", ""), f"{source}: {field}.group")
    except ParameterError as e:
        raise DesignFileError(str(e)) from None
    sym = make_symmetry(cx.vertices, group, centre, math.radians(axis), source)
    bad = ~invariant(cx.faces, sym.perms)
    if bad.any():
        raise ComplexError(
            f"{source}: {field}: face {int(np.argmax(bad))} has no image under {group} among "
            "the faces"
        )
    return replace(cx, symmetry=sym)


def _with_wallpaper(cx: Complex, obj: dict, source: str) -> Complex:
    """A torus complex's ``complex.symmetry`` {group "p6m", centre [0, 0], axis_deg 0}: the
    wallpaper group about the cell's origin (engine/complex/wallpaper.py), checked (every
    vertex's image modulo the lattice a vertex, every face's a face, its lattice the group's)."""
    from freeform.engine.complex.wallpaper import parse_wallpaper, wallpaper_symmetry

    field = "complex.symmetry"
    try:
        group = parse_wallpaper(obj.get("group", ""), f"{source}: {field}.group")
    except ParameterError as e:
        raise DesignFileError(str(e)) from None
    if obj.get("centre", [0, 0]) != [0, 0] or obj.get("axis_deg", 0) != 0:
        raise DesignFileError(
            f"{source}: {field}: a torus's group acts about the cell's origin (centre [0, 0], "
            "axis_deg 0)"
        )
    if cx.vertices is None:
        raise DesignFileError(f"{source}: {field} needs the torus's vertices")
    faces, sym = wallpaper_symmetry(cx.vertices, cx.faces, group, source)
    if not np.array_equal(faces, cx.faces):
        raise ComplexError(f"{source}: {field}: the faces are not {group}-symmetric")
    return replace(cx, symmetry=sym)


def _is_pair(q) -> bool:
    return (
        type(q) is list
        and len(q) == 2
        and all(type(v) in (int, float) and math.isfinite(v) for v in q)
    )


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
    except ParameterError as e:  # raised by Params itself, naming the field
        raise e.named(name) from None
    except TypeError as e:  # an unknown field (callers outside parse)
        raise ParameterError(f"{name('')[:-1]}: {e}") from None
