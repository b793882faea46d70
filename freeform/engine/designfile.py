"""The design file (DESIGN *Contracts*): JSON out, and complexes (with params) back in.

Writing is a pure function to a dict (:func:`design_to_dict`); the CLI writes it atomically.
Reading accepts a whole design file or just ``{"complex": {...}}`` with optional ``params`` and
a keep mask, and reports problems naming the file and the field.
"""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from .complex import Complex, Gadgets, make_complex
from .design import Design
from .errors import ComplexError, DesignFileError, ParameterError, show
from .limits import check, limit
from .params import Params, validate
from .records import frozen

FORMAT = "freeform-design"
VERSION = 1


def _pairs(a: np.ndarray) -> list:
    return np.asarray(a, np.float64).reshape(-1, 2).tolist()


def design_to_dict(d: Design, extra: dict[str, Any] | None = None) -> dict[str, Any]:
    """The design file as a JSON-ready dict."""
    s = d.structure
    cx, pk = s.complex, s.packing
    out: dict[str, Any] = {
        "format": FORMAT,
        "version": VERSION,
        "params": _params_dict(d),
        "complex": complex_to_dict(cx),
        "packing": {
            "centers": _pairs(pk.centers),
            "radii": pk.radii.tolist(),
            "lattice": None if pk.lattice is None else _pairs(pk.lattice),
            "angle_error": pk.angle_error,
            "tangency_error": pk.tangency_error,
        },
        "polygons": d.polygons(),
        "rosettes": d.rosettes(),
        "segments": np.asarray(d.segments, np.float64).tolist(),
        "strands": d.strands(),
        "crossings": d.crossings(),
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
    if d.auto_tau is not None:  # quality branch: the per-circle τ and how it was found
        out["tau_field"] = d.auto_tau.tau.tolist()
        out["stats"]["auto_tau"] = d.auto_tau.summary()
    if extra:
        out.update(extra)
    return out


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
    if d.auto_tau is not None:
        out["tau"] = "auto"
        out["tau_start"] = d.auto_tau.options.start
    return out


def complex_to_dict(cx: Complex) -> dict[str, Any]:
    return {
        "vertices": None if cx.vertices is None else _pairs(cx.vertices),
        "n_vertices": cx.n_vertices,
        "faces": cx.faces.tolist(),
        "torus": cx.torus,
        "gadgets": {"square": cx.gadgets.square.tolist(), "bowtie": cx.gadgets.bowtie.tolist()},
        "keep": None if cx.keep is None else cx.keep.astype(bool).tolist(),
    }


def dumps(d: Design, extra: dict[str, Any] | None = None) -> str:
    return json.dumps(design_to_dict(d, extra), separators=(",", ":"), allow_nan=False)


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
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise DesignFileError(f"{p}: not UTF-8 text (byte {e.start})") from None
    return parse(loads(text, str(p)), str(p))


def loads(text: str, source: str) -> Any:
    """JSON text → data, refusing what the engine cannot take: nesting deeper than the limit,
    a number longer than the limit (a 400-digit coordinate, a 5,000-digit index). NaN and
    Infinity pass, to be refused by name where they stand (vertex 3 has a non-finite ...)."""
    depth = _max_depth(text)
    if depth > limit("json_depth"):
        raise DesignFileError(
            f"{source}: brackets nested {depth} deep; a design file needs at most "
            f"{int(limit('json_depth'))}"
        )
    try:
        return json.loads(
            text, parse_int=_number(int, source), parse_float=_number(float, source)
        )
    except json.JSONDecodeError as e:
        raise DesignFileError(
            f"{source}: not valid JSON (line {e.lineno}, column {e.colno}: {e.msg})"
        ) from None
    except RecursionError:
        raise DesignFileError(f"{source}: brackets nested too deep") from None


def _number(kind, source: str):
    most = int(limit("number_chars"))

    def parse(text: str):
        if len(text) > most:
            raise DesignFileError(
                f"{source}: a number of {len(text)} characters ({text[:20]}…); numbers in a "
                f"design file have at most {most}"
            )
        return kind(text)

    return parse


def _max_depth(text: str) -> int:
    """Deepest bracket nesting outside strings (one vectorised pass over the bytes)."""
    b = np.frombuffer(text.encode("utf-8"), np.uint8)
    if not len(b):
        return 0
    quote = b == ord('"')
    escaped = np.zeros(len(b), bool)
    escaped[1:] = b[:-1] == ord("\\")  # a \" inside a string; \\" is rare enough to ignore
    quote &= ~escaped
    inside = (np.cumsum(quote) % 2 == 1) & ~quote
    step = np.zeros(len(b), np.int64)
    step[(b == ord("[")) | (b == ord("{"))] = 1
    step[(b == ord("]")) | (b == ord("}"))] = -1
    step[inside] = 0
    return int(np.cumsum(step).max(initial=0))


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
    if "faces" not in c:
        raise DesignFileError(f"{source}: complex.faces is missing")
    params = data.get("params") or {}
    if not isinstance(params, dict):
        raise DesignFileError(f"{source}: params must be an object")
    known = {"tau", "tau_start", "tau_auto", "theta_deg", "layers", "solver"}
    unknown = sorted(set(params) - known, key=str)
    if unknown:
        raise DesignFileError(
            f"{source}: params.{show(unknown[0])[1:-1]} is not a parameter "
            f"(known: {', '.join(sorted(known))})"
        )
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
            c["faces"],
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
    return cx, params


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
