"""The design file (DESIGN *Contracts*): JSON out, and complexes (with params) back in.

Writing is a pure function to a dict (:func:`design_to_dict`); the CLI writes it atomically.
Reading accepts a whole design file or just ``{"complex": {...}}`` with optional ``params`` and
a keep mask, and reports problems naming the file and the field.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from .complex import Complex, Gadgets, make_complex
from .design import Design
from .errors import ComplexError, DesignFileError
from .params import Params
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

    Returns (complex, params dict possibly empty). Raises DesignFileError naming the file and
    the field, or ComplexError naming the file and the face/vertex.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise DesignFileError(f"{p}: no such file") from None
    except (OSError, UnicodeDecodeError) as e:
        raise DesignFileError(f"{p}: cannot read: {e}") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as e:
        raise DesignFileError(
            f"{p}: not valid JSON (line {e.lineno}, column {e.colno}: {e.msg})"
        ) from None
    return parse(data, str(p))


def parse(data: Any, source: str) -> tuple[Complex, dict[str, Any]]:
    if not isinstance(data, dict):
        raise DesignFileError(f"{source}: expected a JSON object at the top level")
    if "format" in data and data["format"] != FORMAT:
        raise DesignFileError(f"{source}: format is {data['format']!r}, expected {FORMAT!r}")
    if "version" in data and data["version"] != VERSION:
        raise DesignFileError(
            f"{source}: version {data['version']!r} is not supported "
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
    known = {"tau", "tau_start", "tau_auto", "theta_deg", "layers", "solver"}
    unknown = sorted(set(params) - known)
    if unknown:
        raise DesignFileError(
            f"{source}: params.{unknown[0]} is not a parameter (known: {', '.join(sorted(known))})"
        )
    keep = c.get("keep", data.get("keep"))
    gadgets = _gadgets(c.get("gadgets"), source)
    try:
        cx = make_complex(
            c["faces"] if "faces" in c else _delaunay(c["vertices"], source),
            c.get("vertices"),
            n_vertices=c.get("n_vertices"),
            torus=bool(c.get("torus", False)),
            keep=_keep(keep, source),
            gadgets=gadgets,
            source=source,
        )
    except ComplexError:
        raise
    except (TypeError, ValueError) as e:
        raise DesignFileError(f"{source}: complex is malformed: {e}") from None
    return cx, params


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
    bad = [x for x in np.concatenate([sq, bt.ravel()]) if not float(x).is_integer()]
    if bad:
        name = f"{float(bad[0]):g}"
        raise DesignFileError(f"{source}: complex.gadgets names {name}, not a vertex index")
    return Gadgets(
        square=frozen(sq.astype(np.int64)), bowtie=frozen(bt.reshape(-1, 2).astype(np.int64))
    )


def params_from_dict(d: dict[str, Any], base: Params | None = None) -> Params:
    base = base or Params()
    changes = {}
    d = dict(d)
    # tau "auto" (quality branch): per-polygon τ, starting from tau_start. The stored per-circle
    # values are not read back: like the packing, the field is recomputed (deterministically)
    # from the complex and the params.
    start = d.pop("tau_start", None)
    if d.get("tau") == "auto":
        d["tau"] = start if start is not None else base.tau
        d["tau_auto"] = True
    for k, v in d.items():
        if k == "layers" and isinstance(v, float) and math.isfinite(v) and v.is_integer():
            v = int(v)
        changes[k] = v
    return base.with_(**changes)
