"""A complex's faces and vertices from untrusted input (a file, a caller's lists): checked
before anything is allocated by their values, and named where they go wrong.

JSON allows what the engine cannot take: vertex indices of 2^63 or 1e30 (no int64 holds them),
a float index, a coordinate of 400 digits (no float holds it), 1e308 (which overflows the first
subtraction). Each is refused here by name (``complex.faces[12][2]``), and the drawing is
normalised (:func:`normalised`) before the engine uses it to orient a layout.
"""

from __future__ import annotations

import numpy as np

from freeform.engine.errors import ComplexError, show
from freeform.engine.limits import check


def fail(source: str, msg: str):
    where = f"{source}: " if source else ""
    raise ComplexError(f"{where}{msg}")


def check_faces(faces, source: str, field: str = "") -> np.ndarray:
    if (
        isinstance(faces, np.ndarray)
        and faces.dtype.kind in "iu"
        and faces.ndim == 2
        and faces.shape[1] == 3
    ):
        # generated complexes: their sizes were checked where the user asked for them
        # (sources.check_sizes), and the engine itself takes any size (a million circles)
        arr = faces
    else:
        arr = _faces_from_lists(faces, source, field)
    if not len(arr):
        fail(source, "the complex has no faces")
    f = np.asarray(arr, dtype=np.int64).reshape(-1, 3)
    if (f < 0).any():
        bad = int(np.argmax((f < 0).any(axis=1)))
        fail(source, f"face {bad} has a negative vertex index")
    a, b, c = f.T
    degenerate = (a == b) | (b == c) | (a == c)
    if degenerate.any():
        bad = int(np.argmax(degenerate))
        fail(source, f"face {bad} {f[bad].tolist()} is degenerate: it repeats a vertex")
    if f.max() >= 3 * len(f):
        return f  # make_complex names the face; the key below would overflow
    key = np.sort(f, axis=1)
    n = int(f.max()) + 1
    flat = (key[:, 0] * n + key[:, 1]) * n + key[:, 2]  # n ≤ 3·faces: no overflow in int64
    _, first, counts = np.unique(flat, return_index=True, return_counts=True)
    if (counts > 1).any():
        tri = key[first[np.argmax(counts > 1)]]
        same = np.flatnonzero((key == tri).all(axis=1))
        fail(
            source, f"faces {int(same[0])} and {int(same[1])} are the same triangle {tri.tolist()}"
        )
    return f


def _faces_from_lists(faces, source: str, field: str = "") -> np.ndarray:
    if isinstance(faces, (str, bytes, dict)) or not hasattr(faces, "__len__"):
        fail(source, f"{field}faces must be a list of [i, j, k] triples")
    check("faces", len(faces), f"{source}: {field}faces" if source else f"{field}faces")
    most = 3 * len(faces)
    try:
        rows = [list(r) for r in faces]
    except TypeError:
        fail(source, f"{field}faces must be a list of [i, j, k] triples")
    for i, r in enumerate(rows):
        if len(r) != 3:
            fail(source, f"face {i} has {len(r)} vertices; every face must be a triangle")
        for j, x in enumerate(r):
            if isinstance(x, bool) or not (
                isinstance(x, (int, np.integer)) or (isinstance(x, float) and x.is_integer())
            ):
                fail(source, f"face {i} has a vertex index {show(x)} that is not an integer")
            if x < 0:
                fail(source, f"{field}faces[{i}][{j}]: face {i} has a negative vertex index")
            if x >= most:  # also keeps 2^63 and 1e30 out of int64
                fail(
                    source,
                    f"{field}faces[{i}][{j}]: face {i} names vertex {show(x)}, out of range: "
                    f"{len(faces)} faces have at most {most} vertices, numbered from 0",
                )
    return np.asarray(rows, dtype=np.int64).reshape(-1, 3)


def check_vertices(vertices, source: str, field: str = "") -> np.ndarray:
    try:
        v = np.asarray(vertices, dtype=np.float64)
    except OverflowError:
        i, j = _first_huge(vertices)
        fail(source, f"{field}vertices[{i}][{j}]: the coordinate is too large for a float")
    except (TypeError, ValueError):
        fail(source, f"{field}vertices must be a list of [x, y] pairs of numbers")
    if v.ndim != 2 or v.shape[1] != 2:
        fail(source, f"{field}vertices must be [x, y] pairs, got an array of shape {v.shape}")
    bad = ~np.isfinite(v).all(axis=1)
    if bad.any():
        i = int(np.argmax(bad))
        fail(source, f"vertex {i} has a non-finite coordinate {v[i].tolist()}")
    return v


def _first_huge(vertices) -> tuple[int, int]:
    for i, row in enumerate(vertices):
        for j, x in enumerate(row if isinstance(row, (list, tuple)) else [row]):
            try:
                float(x)
            except OverflowError:
                return i, j
            except (TypeError, ValueError):
                pass
    return 0, 0


def normalised(v: np.ndarray) -> np.ndarray:
    """(V, 2) finite coordinates → (V,) complex128 centred at 0 with unit RMS radius.

    Scaled by the largest magnitude first, so that 1e308 neither overflows the centring nor
    the RMS; a drawing whose points all coincide comes back as zeros.

    >>> normalised(np.array([[1e9, 0.0], [1e9 + 2, 0.0]])).tolist()
    [(-1+0j), (1+0j)]
    """
    big = float(np.abs(v).max(initial=0.0))
    if big == 0.0:
        return np.zeros(len(v), np.complex128)
    z = (v[:, 0] / big) + 1j * (v[:, 1] / big)
    z = z - z.mean()
    rms = float(np.sqrt(np.mean(np.abs(z) ** 2)))
    return z / rms if rms > 0 else np.zeros(len(v), np.complex128)
