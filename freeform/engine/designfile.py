"""The design file (DESIGN *Contracts*): JSON out, and complexes (with params) back in.

Writing is a pure function to a dict (:func:`design_to_dict`); the CLI writes it atomically.
Reading accepts a whole design file or just ``{"complex": {...}}`` with optional ``params`` and
a keep mask, and reports problems naming the file and the field.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from .complex import Complex, Gadgets, make_complex
from .design import Design
from .errors import ComplexError, DesignFileError, ParameterError, show
from .jsonin import gunzip, loads_text
from .limits import check, limit
from .params import Params, validate
from .records import frozen
from .tuning import parse_rosettes, tuning_to_dict

FORMAT = "freeform-design"
VERSION = 1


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
    d: Design, extra: dict[str, Any] | None = None, *, digits: int | None = None
) -> dict[str, Any]:
    """The design file as a dict.

    ``digits=None``: JSON-ready lists at full precision (for tests and small uses). With
    ``digits`` (see :func:`coordinate_digits`): coordinates rounded to that many decimals and
    kept as numpy arrays, for :func:`encode` (orjson writes arrays without Python lists).
    """
    arrays = digits is not None
    s = d.structure
    cx, pk = s.complex, s.packing

    def xy(a, n=2):
        a = np.asarray(a, np.float64).reshape(-1, n)
        return np.round(a, digits) if arrays else a.tolist()

    def num(a):
        a = np.asarray(a, np.float64)
        return np.round(a, digits) if arrays else a.tolist()

    def full(a, shape):
        # the disk's rim circles are ~1e-4 of the design's size: rounded to ROUND_REL of the
        # size they would lose their tangency (issue 14), so the packing keeps every digit
        a = np.asarray(a, np.float64).reshape(shape)
        return a if arrays else a.tolist()

    out: dict[str, Any] = {
        "format": FORMAT,
        "version": VERSION,
        "params": _params_dict(d),
        "complex": complex_to_dict(cx, arrays=arrays),
        "packing": {
            "centers": xy(pk.centers) if pk.geometry == "plane" else full(pk.centers, (-1, 2)),
            "radii": num(pk.radii) if pk.geometry == "plane" else full(pk.radii, (-1,)),
            "lattice": None if pk.lattice is None else xy(pk.lattice),
            "angle_error": pk.angle_error,
            "tangency_error": pk.tangency_error,
        },
        "polygons": _polygons(d, xy),
        "rosettes": _rosettes(d, digits),
        "segments": xy(d.segments, 4),
        "strands": None,
        "crossings": None,
        "stats": {
            "rosettes": int(s.kept.sum()),
            "segments": len(d.segments),
            "broken_fillers": d.geometry.broken_fillers,
            "broken_stars": d.geometry.broken_stars,
            "strands": s.strands.n_strands,
            "crossings": len(s.strands.cross_id),
            "alternation_conflicts": s.strands.conflicts,
        },
    }
    out["strands"], out["crossings"] = _strands_and_crossings(d, xy, digits)
    if d.params.geometry != "plane":  # issue 14 (DESIGN: a top-level key, only off the plane)
        # before "packing": the reader's fast path parses only the fields ahead of it
        head = ("format", "version", "params", "complex")
        out = {
            **{k: out[k] for k in head},
            "geometry": d.params.geometry,
            **{k: v for k, v in out.items() if k not in head},
        }
    if d.auto_tau is not None:  # quality branch: the per-circle τ and how it was found
        out["tau_field"] = d.auto_tau.tau.tolist()
        out["stats"]["auto_tau"] = d.auto_tau.summary()
    if extra:
        out.update(extra)
    return out


def _polygons(d: Design, xy) -> list[dict]:
    """As Design.polygons(), the points through ``xy`` (lists or rounded arrays)."""
    from .patch import CYCLIC, KIND_NAMES

    p = d.structure.patch
    pts = p.points(d.tau)
    g = np.asarray(d.structure.motifs.drawn_polys, np.int64)
    kinds, verts = p.kind[g], p.vertex[g]
    lo, hi = p.poly_ptr[g], p.poly_ptr[g + 1]
    allxy = xy(np.stack([pts.real, pts.imag], 1))
    return [
        {
            "kind": KIND_NAMES[k],
            "vertex": int(v) if k == CYCLIC else None,
            "points": allxy[a:b],
        }
        for k, v, a, b in zip(kinds.tolist(), verts.tolist(), lo.tolist(), hi.tolist(), strict=True)
    ]


def _rosettes(d: Design, digits: int | None) -> list[dict]:
    s = d.structure
    verts = np.flatnonzero(s.kept)
    order = s.patch.sizes[s.patch.cyclic_of_vertex[verts]]
    c = s.packing.centers[verts]
    if digits is not None:
        c = np.round(c, digits)
    return [
        {"vertex": v, "order": n, "center": xy}
        for v, n, xy in zip(verts.tolist(), order.tolist(), c.tolist(), strict=True)
    ]


def _strands_and_crossings(d: Design, xy, digits: int | None):
    """As Design.strands() and Design.crossings(), from one strand listing, vectorised."""
    st = d.structure.strands
    pieces, where = d.strand_listing()
    strands = [{"points": xy(np.stack([p.real, p.imag], 1)), "closed": bool(c)} for p, c in pieces]
    if not len(st.over):
        return strands, []
    over = where[st.ptr[st.over[:, 0]] + st.over[:, 1]]
    under = where[st.ptr[st.under[:, 0]] + st.under[:, 1]]
    starts = np.cumsum([0] + [len(p) for p, _ in pieces])
    flat = np.concatenate([p for p, _ in pieces])
    z = flat[starts[over[:, 0]] + over[:, 1]]
    pt = np.stack([z.real, z.imag], 1)
    if digits is not None:
        return strands, _crossings_fragment(np.round(pt, digits), over, under)
    return strands, [
        {"point": p, "over": o, "under": u}
        for p, o, u in zip(pt.tolist(), over.tolist(), under.tolist(), strict=True)
    ]


def _crossings_fragment(pt: np.ndarray, over: np.ndarray, under: np.ndarray):
    """The crossings list, ``[{"point":[x,y],"over":[a,b],"under":[c,d]},...]``, as ready JSON
    (an orjson Fragment): a million small dicts cost seconds to build and encode, so each
    column is encoded once by orjson, split into rows (rows of numbers hold no brackets), and
    the rows are interleaved with the fixed text by list slicing."""
    import orjson

    def rows(a):
        text = orjson.dumps(np.ascontiguousarray(a), option=orjson.OPT_SERIALIZE_NUMPY)
        return text[2:-2].split(b"],[")

    c = len(pt)
    parts: list = [b""] * (7 * c)
    parts[0::7] = [b'{"point":['] * c
    parts[1::7] = rows(pt)
    parts[2::7] = [b'],"over":['] * c
    parts[3::7] = rows(np.asarray(over, np.int64))
    parts[4::7] = [b'],"under":['] * c
    parts[5::7] = rows(np.asarray(under, np.int64))
    parts[6::7] = [b"]},"] * c
    parts[-1] = b"]}"
    return orjson.Fragment(b"[" + b"".join(parts) + b"]")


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
    if p.boundary != "formula":  # issue 11; files without the key pack by the formula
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
    return {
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


def encode(d: Design, extra: dict[str, Any] | None = None, gz: bool = False) -> bytes:
    """The design file's bytes: compact JSON (orjson, coordinates rounded by
    :func:`coordinate_digits`), gzip-compressed if ``gz`` (level 1: most of the gain, fast)."""
    import orjson

    data = design_to_dict(d, extra, digits=coordinate_digits(d))
    _check_finite(data)
    raw = orjson.dumps(data, option=orjson.OPT_SERIALIZE_NUMPY)
    if gz:
        import gzip

        return gzip.compress(raw, compresslevel=1, mtime=0)
    return raw


def _check_finite(data: dict) -> None:
    """orjson writes NaN as null; a design file never holds either (json.dumps refused NaN)."""
    for key in ("segments",):
        a = data[key]
        if isinstance(a, np.ndarray) and a.size and not np.isfinite(a).all():
            row = int(np.argmax(~np.isfinite(a).all(axis=1)))
            raise ValueError(f"design file: {key}[{row}] is not finite")
    c = data["packing"]["centers"]
    if isinstance(c, np.ndarray) and c.size and not np.isfinite(c).all():
        raise ValueError("design file: packing.centers holds a non-finite value")


def dumps(d: Design, extra: dict[str, Any] | None = None) -> str:
    """The design file as text (see :func:`encode`)."""
    return encode(d, extra).decode("utf-8")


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


# ----------------------------------------------------------------------------- reading


def read_file(path: str | Path) -> tuple[Complex, dict[str, Any]]:
    """Read a complex (and the params stored with it) from a design or complex file.

    Returns (complex, params dict possibly empty, already checked). Raises DesignFileError
    naming the file and the field, or ComplexError naming the file and the face/vertex. The
    file's size, its nesting and the length of each number are checked against
    :mod:`.limits` before they are parsed.
    """
    p = Path(path)
    try:
        if p.is_dir():
            raise DesignFileError(f"{p}: is a directory, not a design or complex file")
        with p.open("rb") as fh:
            raw = fh.read(int(limit("file_bytes")) + 1)
    except FileNotFoundError:
        raise DesignFileError(f"{p}: no such file") from None
    except OSError as e:
        raise DesignFileError(f"{p}: cannot read: {e.strerror or type(e).__name__}") from None
    check("file_bytes", len(raw), f"{p}: size")
    return parse(loads(raw, str(p)), str(p))


def parse(data: Any, source: str) -> tuple[Complex, dict[str, Any]]:
    if not isinstance(data, dict):
        raise DesignFileError(f"{source}: expected a JSON object at the top level")
    if "format" in data and data["format"] != FORMAT:
        raise DesignFileError(f"{source}: format is {show(data['format'])}, expected {FORMAT!r}")
    if "version" in data and data["version"] != VERSION:
        raise DesignFileError(
            f"{source}: version {show(data['version'])} is not supported "
            f"(this program reads version {VERSION})"
        )
    c = data.get("complex")
    if not isinstance(c, dict):
        raise DesignFileError(f"{source}: missing field 'complex' (an object with 'faces')")
    if "faces" not in c and c.get("vertices") is None:
        raise DesignFileError(
            f"{source}: complex.faces is missing (give faces, or vertices alone to have them "
            "triangulated by Delaunay)"
        )
    params = data.get("params") or {}
    if not isinstance(params, dict):
        raise DesignFileError(f"{source}: params must be an object")
    known = {"tau", "tau_start", "tau_auto", "theta_deg", "layers", "solver", "geometry",
             "boundary"}  # fmt: skip
    unknown = sorted(set(params) - known, key=str)
    if unknown:
        raise DesignFileError(
            f"{source}: params.{show(unknown[0])[1:-1]} is not a parameter "
            f"(known: {', '.join(sorted(known))})"
        )
    geometry = data.get("geometry")
    if geometry is not None:  # top level (DESIGN); params.geometry is accepted too
        choices = Params.__dataclass_fields__["geometry"].metadata["choices"]
        if geometry not in choices:
            raise DesignFileError(
                f"{source}: geometry must be one of {', '.join(choices)} (got {show(geometry)})"
            )
        params = {**params, "geometry": geometry}
    params_from_dict(params, source=source)  # checked here, so errors name the file
    torus = c.get("torus", False)
    if not isinstance(torus, bool):
        raise DesignFileError(f"{source}: complex.torus must be true or false (got {show(torus)})")
    keep = c.get("keep", data.get("keep"))
    gadgets = _gadgets(c.get("gadgets"), source)
    n_vertices = c.get("n_vertices")
    if n_vertices is not None and (isinstance(n_vertices, bool) or not isinstance(n_vertices, int)):
        raise DesignFileError(
            f"{source}: complex.n_vertices must be an integer (got {show(n_vertices)})"
        )
    try:
        cx = make_complex(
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
    return _with_rosettes(cx, data, source), params


def _with_rosettes(cx: Complex, data: dict, source: str) -> Complex:
    """The complex with its per-rosette tuning (engine.tuning): ``complex.rosettes``, or a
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
    """Faces for a complex file that gives vertices without faces (issue 11, item 3)."""
    from .points import check_points, delaunay_faces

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
