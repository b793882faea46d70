"""The library's keyword options: the command line's design options as Python values, checked
when they are given, every error naming the parameter as the caller wrote it.

:func:`split` sorts keyword arguments into the three records a design is made from:
:class:`~freeform.sources.Source` (where the complex comes from: ``complex``, ``points``,
``seed``, ``grid``, ...), :class:`~freeform.engine.params.Params` (``tau``, ``theta_deg``,
``layers``, ``solver``, ``boundary``, ``geometry``) and :class:`~freeform.render.style.look.Look`
(how it is drawn: ``style``, ``palette``, ``band_width``, ...). An unknown name is refused with
the nearest known one.
"""

from __future__ import annotations

import difflib
import inspect
import re
from dataclasses import MISSING, fields
from typing import Any

from freeform.engine.errors import FreeformError, ParameterError, show
from freeform.engine.limits import check, limit
from freeform.engine.params import Params
from freeform.render.style.look import Look
from freeform.sources.generators import GENERATORS, Source

#: the design options (Source and Params fields), then the look's
SOURCE_NAMES = tuple(f.name for f in fields(Source))
PARAM_NAMES = tuple(f.name for f in fields(Params))
LOOK_NAMES = tuple(f.name for f in fields(Look))
#: sources whose packing keeps the shape of their drawing unless ``boundary`` says otherwise
SHAPED = ("region", "points")


def unknown(name: str, known: tuple[str, ...], what: str = "option") -> ParameterError:
    """The error for a keyword that names nothing, with the nearest names."""
    near = difflib.get_close_matches(name, known, n=3)
    hint = f"; did you mean {' or '.join(near)}?" if near else f"; choose from {', '.join(known)}"
    return ParameterError(f"unknown {what} {name!r}{hint}")


def signature(first: inspect.Parameter) -> inspect.Signature:
    """The signature :func:`~freeform.library.design` shows to ``help()`` and to a notebook's
    completion: ``first``, then every option keyword-only with its record's default (``boundary``
    as the parameter's: "formula", though regions and points pack with "shape" unless told)."""
    out, seen = [first], {first.name}
    for record in (Source, Params, Look):
        for f in fields(record):
            if f.name in seen or (record is Source and f.name in PARAM_NAMES):
                continue
            seen.add(f.name)
            default = f.default if f.default is not MISSING else f.default_factory()
            kind = inspect.Parameter.KEYWORD_ONLY
            out.append(inspect.Parameter(f.name, kind, default=default, annotation=f.type))
    return inspect.Signature(out, return_annotation="Design")


def split(options: dict[str, Any], look: bool = True) -> tuple[dict, dict, dict]:
    """(source, params, look) keyword dicts from one dict of options (``look=False``: the
    look's names are refused too)."""
    src, par, lk = {}, {}, {}
    known = SOURCE_NAMES + PARAM_NAMES + (LOOK_NAMES if look else ())
    for k, v in options.items():
        if k in SOURCE_NAMES and k in PARAM_NAMES:  # boundary: the packing and a region's mask
            src[k] = par[k] = v
        elif k in SOURCE_NAMES:
            src[k] = v
        elif k in PARAM_NAMES:
            par[k] = v
        elif look and k in LOOK_NAMES:
            lk[k] = v
        else:
            raise unknown(k, known)
    return src, par, lk


def source(**options: Any) -> Source:
    """The :class:`Source` of the keyword options (their types and sizes checked; a grid may be
    ``(12, 12)`` or ``"12x12"``)."""
    o = dict(options)
    if "grid" in o and isinstance(o["grid"], str):
        o["grid"] = _pair(o["grid"], "grid")
    for name in ("gadget_probs", "gaps", "centres", "gadgets", "tiling"):
        if name in o and isinstance(o[name], (list, str)):
            o[name] = tuple(o[name]) if isinstance(o[name], list) else o[name]
    if isinstance(o.get("gaps"), int):
        o["gaps"] = (o["gaps"],)
    if isinstance(o.get("centres"), str):
        o["centres"] = (o["centres"],)
    o = {k: str(v) if k in ("region", "points_file", "density") else v for k, v in o.items()}
    for k, v in o.items():
        _check_type(k, v)
    src = Source(**o)
    name = src.complex
    if not src.is_file and name not in GENERATORS:
        if name.lower().endswith((".json", ".json.gz")):
            raise ParameterError(f"complex: no such file {name!r}")
        raise unknown(name, tuple(GENERATORS), "generator")
    if not src.is_file:
        _check_sizes(src)
    return src


def params(src: Source, **options: Any) -> Params:
    """The :class:`Params` of the keyword options; ``tau="auto"`` chooses τ per polygon.
    Regions, points files and centrepieces pack with ``boundary="shape"`` unless told."""
    o = dict(options)
    if isinstance(o.get("tau"), str) and o["tau"].strip().lower() == "auto":
        o.pop("tau")
        o["tau_auto"] = True
    if "boundary" not in o and (src.complex in SHAPED or src.centres):
        o["boundary"] = "shape"
    return Params(**o)


def _check_type(name: str, value: Any) -> None:
    ints = ("points", "seed", "bowties", "subdivisions", "rings", "order")
    if name in ints and (isinstance(value, bool) or not isinstance(value, int)):
        raise ParameterError(f"{name} must be an integer (got {show(value)})")
    if name == "complex" and not isinstance(value, str):
        raise ParameterError(f"complex must be a generator's name or a file (got {show(value)})")
    if name == "grid" and not (
        isinstance(value, tuple) and len(value) == 2 and all(isinstance(x, int) for x in value)
    ):
        raise ParameterError(f"grid must be (W, H) or 'WxH' (got {show(value)})")
    if name in ("spacing", "grade") and value is not None and not isinstance(value, (int, float)):
        raise ParameterError(f"{name} must be a number (got {show(value)})")


def _pair(text: str, name: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise ParameterError(f"{name}: expected 'WxH' such as '12x12' (got {show(text)})") from None
    return w, h


def _check_sizes(src: Source) -> None:
    """The command line's size limits (engine/limits.py), named by parameter."""
    uses = GENERATORS[src.complex].options
    if not 0 <= src.seed <= limit("seed"):
        raise ParameterError(f"seed must be between 0 and {int(limit('seed'))} (got {src.seed})")
    if "points" in uses:
        if src.points < 1:
            raise ParameterError(f"points must be at least 1 (got {src.points})")
        check("points", src.points, "points")
    if "aspect" in uses and src.aspect is not None:
        from freeform.engine.complex.sampling import check_aspect

        check_aspect(src.aspect)
    if "grid" in uses:
        w, h = src.grid
        if w < 1 or h < 1:
            raise ParameterError(f"grid must be at least 1x1 (got {w}x{h})")
        check("grid_cells", w * h, f"grid {w}x{h}")
    if "bowties" in uses:
        check("bowties", src.bowties, "bowties")


#: a flag in a message of the layers below (they name the command line's flags)
_FLAG = re.compile(r"--([a-z][a-z-]*)")


def named(e: FreeformError) -> FreeformError:
    """An error from the layers below with each parameter named as the library names it:
    ``--tau`` → ``tau``, ``--theta`` → ``theta_deg``, ``--complex`` → ``complex``."""
    if isinstance(e, ParameterError) and e.problem is not None:
        return e  # a record's own error: it names the parameter already
    names = {"theta": "theta_deg", "centre": "centres", "no-fill": "fill_faces"}

    def rename(m: re.Match) -> str:
        word = m.group(1)
        return names.get(word, word.replace("-", "_"))

    text = _FLAG.sub(rename, str(e))
    return type(e)(text) if text != str(e) else e
