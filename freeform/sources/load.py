"""A source's complex: run its generator (sizes checked first) or read its file.

``load`` gives the plane's and the disk's complexes (and tori); the sphere's come from
``load_sphere`` / ``sphere_source``; ``load_any`` takes either (the viewer draws both). Sizes are
checked against the limits (engine/limits.py) before a generator allocates anything.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

from freeform.engine.errors import ParameterError
from freeform.engine.limits import check
from freeform.sources.generators import GENERATORS, Source, is_sphere_generator, unknown_generator

if TYPE_CHECKING:
    from freeform.engine.complex.sphere import SphereComplex
    from freeform.engine.complex.triangulation import Complex


def load(src: Source) -> tuple[Complex, dict[str, Any]]:
    """The complex of a source and the params stored with it (files only; else {})."""
    if src.is_file:
        if src.centres:
            raise ParameterError(
                f"--centre: not available for a complex file ({src.complex}); use delaunay, "
                "region or points"
            )
        from freeform.engine.io.decode import parse

        cx, stored = parse(_file_data(src.complex), src.complex)
        return _placed(cx, src), stored
    if is_sphere_generator(src.complex):
        raise ParameterError(
            f"--complex {src.complex}: a sphere complex makes a globe (freeform render, view, "
            "video); this takes plane and disk complexes"
        )
    if src.complex not in GENERATORS:
        raise unknown_generator(src.complex)
    gen = GENERATORS[src.complex]
    check_sizes(src, gen.options)
    if src.centres and "centres" not in gen.options:
        raise ParameterError(
            f"--centre: not available for --complex {src.complex}; use delaunay, region or points"
        )
    cx = gen.build(src)
    return (cx if "gadgets" in gen.options else _placed(cx, src)), {}


def _placed(cx: Complex, src: Source) -> Complex:
    """--gadgets S,B on any other complex (a file, a lattice): placed after it is made."""
    if not src.gadgets:
        return cx
    from freeform.engine.complex.random_gadgets import place_gadgets

    return place_gadgets(cx, *src.gadgets, seed=src.seed)


def load_sphere(src: Source) -> SphereComplex:
    """The triangulated sphere of a sphere generator (``sphere``, ``icosphere``)."""
    if not is_sphere_generator(src.complex):
        names = ", ".join(sorted(n for n in GENERATORS if is_sphere_generator(n)))
        raise ParameterError(f"--complex: {src.complex!r} is not a sphere generator ({names})")
    gen = GENERATORS[src.complex]
    check_sizes(src, gen.options)
    return gen.build(src)


#: the last file parsed, kept for the next reader of the same file: whether a file holds a
#: sphere is asked before it is read as one or the other, and a large file is parsed once
_PARSED: dict[tuple, Any] = {}


def _file_data(path: str, keep: bool = False) -> Any:
    """The parsed data of a design or complex file (bounded: ``engine.io.decode``); ``keep``
    leaves it for the next call on the same, unchanged file (the first one after takes it)."""
    from freeform.engine.io.decode import loads, read_bytes

    try:
        st = os.stat(path)
        key = (os.path.abspath(path), st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns)
    except (OSError, ValueError):
        key = None
    data = _PARSED.pop(key, None) if key else None
    _PARSED.clear()
    if data is None:
        data = loads(read_bytes(Path(path)), path)
    if keep and key:
        _PARSED[key] = data
    return data


def _sphere_file_data(src: Source) -> dict | None:
    """The parsed file of a file source when it holds a sphere (``engine.io.sphere``), else
    None; a file that cannot be read is left to the reader that reports it."""
    from freeform.engine.io.sphere import is_sphere_data

    try:
        data = _file_data(src.complex, keep=True)
    except Exception:  # noqa: BLE001 - the ordinary reader names what is wrong
        return None
    return data if is_sphere_data(data) else None


def is_sphere(src: Source) -> bool:
    """Whether a source is a triangulated sphere (the drawing commands draw it as a globe): a
    sphere generator, or a file on the sphere (``engine.io.sphere.is_sphere_data``). A
    file that cannot be read is left to the reader that reports it."""
    if is_sphere_generator(src.complex):
        return True
    return src.is_file and _sphere_file_data(src) is not None


def load_any(src: Source) -> tuple[Complex | SphereComplex, dict[str, Any]]:
    """``load`` for the viewer, which draws spheres too: a sphere source's triangulated sphere
    and its file's params (a generator: none), else the plane or disk complex and its params."""
    if not is_sphere(src):
        return load(src)
    if not src.is_file:
        return load_sphere(src), {}
    from freeform.engine.io.sphere import parse_sphere

    return parse_sphere(_file_data(src.complex), src.complex)


def load_globe(src: Source) -> SphereComplex:
    """The triangulated sphere of a sphere source (``is_sphere``): a generator or a file."""
    return load_any(src)[0]


def sphere_source(src: Source) -> tuple[SphereComplex, dict[str, Any]] | None:
    """A sphere source's triangulated sphere and the params stored with it: a sphere generator
    (none stored) or a file on the sphere (``"geometry": "sphere"``, or a complex with
    ``"sphere": true``); None for a plane or disk complex (:func:`load` reads those). The
    plane's options ``--centre`` and ``--gadgets`` are refused here."""
    if is_sphere_generator(src.complex):
        found = load_sphere(src), {}
    elif not src.is_file:
        return None
    else:
        from freeform.engine.io.sphere import is_sphere_data, parse_sphere

        data = _file_data(src.complex, keep=True)
        if not is_sphere_data(data):
            return None  # kept for load(), which reads it next
        _PARSED.clear()
        found = parse_sphere(data, src.complex)
    if src.centres or src.gadgets:
        flag = "--centre" if src.centres else "--gadgets"
        raise ParameterError(f"{flag}: not available for a sphere complex ({src.complex})")
    return found


def check_sizes(src: Source, used: tuple[str, ...]) -> None:
    """The user-facing size limits (engine/limits.py), checked before a generator allocates.
    The generators themselves take any size (the benchmarks pack a million circles)."""
    if "points" in used and src.points is not None:
        check("points", src.points, "--points")
    k = src.subdivisions
    if "subdivisions" in used and isinstance(k, int) and 0 <= k <= 8:  # 10·4^K + 2 vertices
        check("points", 10 * 4**k + 2, f"--subdivisions {k}")
    if "grid" in used:
        w, h = src.grid
        check("grid_cells", int(w) * int(h), f"--grid {w}x{h}")
    if "bowties" in used:
        check("bowties", src.bowties, "--bowties")
    if "rings" in used and "bowties" in used:  # bowtie-star: about R·(3R + 4K) vertices
        check("points", src.rings * (3 * src.rings + 4 * src.bowties), f"--rings {src.rings}")
