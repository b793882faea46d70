"""Triangulated spheres: the record, its validation, generators and files.

A :class:`SphereComplex` is a closed oriented triangulation of genus 0: every edge in exactly two
faces with opposite directions, one component, Euler characteristic V − E + F = 2, faces
counter-clockwise seen from outside. It is packed (:mod:`freeform.engine.packing.sphere`) through
the disk complex left when one vertex, the *pole*, is punctured: its neighbours become the boundary.

Generators: ``icosphere`` (the icosahedron, each face cut into 4 K times and pushed onto the
sphere; 10·4^K + 2 vertices) and ``sphere`` (the convex hull of blue-noise points on the sphere:
points uniform on the sphere, then spread by a few steps of nearest-neighbour repulsion; every
point of a sphere is extreme, so each one is a hull vertex).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.spatial import ConvexHull, cKDTree

from freeform.engine.complex.triangulation import Complex, make_complex
from freeform.engine.errors import ComplexError
from freeform.engine.geometry import cross3, dot3
from freeform.engine.records import frozen


@dataclass(frozen=True, eq=False)
class SphereComplex:
    """A validated triangulated sphere. Build it with :func:`make_sphere_complex`.

    faces    : (F,3) int64   counter-clockwise seen from outside
    vertices : (V,3) float64 or None   the complex's own drawing (unit vectors), optional
    pole     : int           the vertex punctured for packing
    disk     : Complex       the faces without the pole; disk vertex k is sphere vertex
                             ``keep[k]`` (every vertex but the pole, in order)
    """

    faces: np.ndarray
    n_vertices: int
    vertices: np.ndarray | None
    pole: int
    disk: Complex
    source: str = ""

    @property
    def keep(self) -> np.ndarray:
        """(V−1,) the sphere vertex of each disk vertex."""
        return np.delete(np.arange(self.n_vertices), self.pole)

    @property
    def edges(self) -> np.ndarray:
        """(E,2) undirected edges, i < j."""
        f = self.faces
        e = np.stack([f.ravel(), np.roll(f, -1, axis=1).ravel()], 1)
        e = e[e[:, 0] < e[:, 1]]
        return e[np.lexsort((e[:, 1], e[:, 0]))]


def _fail(source: str, msg: str):
    raise ComplexError(f"{source + ': ' if source else ''}{msg}")


def make_sphere_complex(faces, vertices=None, *, pole: int | None = None, source: str = ""):
    """Validate a triangulated sphere; raise :class:`ComplexError` naming the face or vertex.

    ``vertices`` (V,3), if given, orient each face (outward) and are kept as the
    complex's drawing, scaled onto the unit sphere. ``pole``: the vertex to puncture (default:
    one of highest degree, so the disk is as round as it can be).
    """
    f = _face_array(faces, source)
    nv = int(f.max()) + 1
    v = None
    if vertices is not None:
        v = _unit_vertices(vertices, nv, source)
        nv = len(v)
        f = _outward(f, v)  # as in the plane: faces drawn clockwise are turned
    degree = _check_closed(f, nv, source)
    p = int(np.argmax(degree)) if pole is None else int(pole)
    if not 0 <= p < nv:
        _fail(source, f"pole {p} is not a vertex")
    return SphereComplex(
        faces=frozen(f, np.int64),
        n_vertices=nv,
        vertices=None if v is None else frozen(v),
        pole=p,
        disk=_punctured(f, nv, p, source),
        source=source,
    )


def _face_array(faces, source: str) -> np.ndarray:
    """(F, 3) int64 faces, or the error naming what is wrong with them."""
    try:
        raw = np.asarray(faces)
        if raw.dtype.kind == "b" or raw.dtype.kind not in "iuf" and raw.size:
            raise TypeError
        f = raw.astype(np.int64)
    except (TypeError, ValueError, OverflowError):
        _fail(source, "faces must be a list of [i, j, k] vertex triples (integers)")
    if raw.dtype.kind == "f" and not (np.isfinite(raw).all() and (raw == f).all()):
        bad = int(np.argmax(~(np.isfinite(raw) & (raw == f)).reshape(len(raw), -1).all(axis=1)))
        _fail(source, f"face {bad} names a vertex that is not an integer")
    if f.ndim != 2 or f.shape[1] != 3 or not len(f):
        _fail(source, f"faces must be an (F, 3) list of triangles (got shape {f.shape})")
    if (f < 0).any():
        _fail(source, f"face {int(np.argmax((f < 0).any(axis=1)))} has a negative vertex index")
    return f


def _unit_vertices(vertices, nv: int, source: str) -> np.ndarray:
    """(V, 3) the vertices scaled onto the unit sphere (at least the ``nv`` the faces name)."""
    try:
        v = np.asarray(vertices, np.float64)
    except (TypeError, ValueError):
        _fail(source, "vertices must be a list of [x, y, z] points")
    if v.ndim != 2 or v.shape[1] != 3:
        _fail(source, f"sphere vertices must be (V, 3) points (got shape {v.shape})")
    if len(v) < nv:
        _fail(source, f"face names vertex {nv - 1}, but there are only {len(v)} vertices")
    norm = np.linalg.norm(v, axis=1)
    if not np.isfinite(v).all() or (norm == 0).any():
        bad = int(np.argmax(~np.isfinite(norm) | (norm == 0)))
        _fail(source, f"vertex {bad} is not a nonzero finite point")
    return v / norm[:, None]


def _check_closed(f: np.ndarray, nv: int, source: str) -> np.ndarray:
    """That the faces triangulate a sphere: no degenerate face, every vertex in one, every
    directed edge once with its reverse (closed, consistently oriented), and Euler
    characteristic 2. Returns the vertex degrees (V,)."""
    a, b, c = f.T
    if ((a == b) | (b == c) | (a == c)).any():
        bad = int(np.argmax((a == b) | (b == c) | (a == c)))
        _fail(source, f"face {bad} {f[bad].tolist()} is degenerate: it repeats a vertex")
    used = np.zeros(nv, bool)
    used[f.ravel()] = True
    if not used.all():
        _fail(source, f"vertex {int(np.argmin(used))} is in no face")
    # directed edges: each once, each with its reverse (closed and consistently oriented)
    src, dst = f.ravel(), np.roll(f, -1, axis=1).ravel()
    key = src * nv + dst
    order = np.argsort(key, kind="stable")
    dup = np.flatnonzero(np.diff(key[order]) == 0)
    if len(dup):
        e = order[dup[0] + 1]
        _fail(
            source,
            f"face {e // 3} repeats the directed edge ({src[e]}, {dst[e]}) of face "
            f"{order[dup[0]] // 3}: an edge in more than two faces or faces oriented apart",
        )
    rev = dst * nv + src
    pos = np.minimum(np.searchsorted(key[order], rev), len(key) - 1)
    lonely = key[order][pos] != rev
    if lonely.any():
        e = int(np.argmax(lonely))
        _fail(
            source,
            f"face {e // 3} has the edge ({src[e]}, {dst[e]}) with no face across it: a sphere "
            "has no boundary (every vertex is interior)",
        )
    euler = nv - len(key) // 2 + len(f)
    if euler != 2:
        _fail(source, f"not a sphere: Euler characteristic V - E + F = {euler}, expected 2")
    return np.bincount(src, minlength=nv)


def _punctured(f: np.ndarray, nv: int, p: int, source: str) -> Complex:
    """The disk left when vertex ``p`` and its faces are taken out (vertices after p move
    down by one), validated as a planar complex."""
    rest = f[~(f == p).any(axis=1)]
    rest = rest - (rest > p)  # renumber: the pole's slot goes
    where = f"{source + ': ' if source else ''}sphere punctured at vertex {p}"
    try:
        return make_complex(rest, n_vertices=nv - 1, source=where)
    except ComplexError as e:  # a non-manifold vertex, several components, handles …
        raise ComplexError(
            f"{e} (disk vertex k is sphere vertex k, or k + 1 from {p} on)"
        ) from None


# ----------------------------------------------------------------------------- generators


def icosahedron() -> tuple[np.ndarray, np.ndarray]:
    """The regular icosahedron's 12 unit vertices (cyclic permutations of (0, ±1, ±φ)) and its
    20 faces, counter-clockwise from outside."""
    phi = (1 + 5**0.5) / 2
    v = []
    for s1 in (-1, 1):
        for s2 in (-1, 1):
            v += [(0, s1, s2 * phi), (s1, s2 * phi, 0), (s2 * phi, 0, s1)]
    v = np.array(v, float)
    v /= np.linalg.norm(v, axis=1)[:, None]
    faces = ConvexHull(v).simplices
    return v, _outward(faces, v)


def _outward(faces: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Each face turned to run counter-clockwise seen from outside the hull. Outside is judged
    from the points' centroid, which lies inside their convex hull; the origin need not (four
    points bunched on one side of the sphere, for one)."""
    g = v.mean(axis=0)
    a, b, c = v[faces[:, 0]] - g, v[faces[:, 1]] - g, v[faces[:, 2]] - g
    inward = dot3(cross3(a, b), c) < 0
    faces = faces.copy()
    faces[inward] = faces[inward][:, ::-1]
    return faces.astype(np.int64)


def icosphere(subdivisions: int = 2) -> SphereComplex:
    """The icosahedron with each face cut into four ``subdivisions`` times, on the unit sphere."""
    if not isinstance(subdivisions, (int, np.integer)) or not 0 <= subdivisions <= 8:
        raise ComplexError(f"--subdivisions must be an integer from 0 to 8 (got {subdivisions!r})")
    v, f = icosahedron()
    for _ in range(int(subdivisions)):
        e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
        lo, hi = e.min(axis=1), e.max(axis=1)
        keys, inv = np.unique(lo * len(v) + hi, return_inverse=True)
        mid = v[keys // len(v)] + v[keys % len(v)]
        mid /= np.linalg.norm(mid, axis=1)[:, None]
        m = len(v) + inv.reshape(3, -1)  # midpoints of edges 01, 12, 20 per face
        a, b, c = f.T
        f = np.concatenate(
            [
                np.stack([a, m[0], m[2]], 1),
                np.stack([b, m[1], m[0]], 1),
                np.stack([c, m[2], m[1]], 1),
                np.stack([m[0], m[1], m[2]], 1),
            ]
        )
        v = np.concatenate([v, mid])
    return make_sphere_complex(f, v, source=f"icosphere({subdivisions})")


def sphere_points(n: int, rng: np.random.Generator, steps: int = 12) -> np.ndarray:
    """n blue-noise unit vectors (n, 3): uniform on the sphere (normalised Gaussians), then
    ``steps`` rounds in which each point moves away from its six nearest neighbours (by a
    fraction of the mean spacing, weighted by closeness) and back onto the sphere."""
    p = rng.normal(size=(n, 3))
    p /= np.linalg.norm(p, axis=1)[:, None]
    k = min(6, n - 1)
    spacing = np.sqrt(4 * np.pi / n)
    for _ in range(steps):
        d, idx = cKDTree(p).query(p, k + 1)
        d, idx = d[:, 1:], idx[:, 1:]
        away = p[:, None, :] - p[idx]
        w = np.exp(-((d / spacing) ** 2))[..., None] / np.maximum(d, 1e-12)[..., None]
        p = p + 0.25 * spacing * (w * away).sum(axis=1) / k
        p /= np.linalg.norm(p, axis=1)[:, None]
    return p


def sphere(points: int = 300, seed: int = 1) -> SphereComplex:
    """The convex hull of ``points`` blue-noise points on the unit sphere."""
    if not isinstance(points, (int, np.integer)) or points < 4:
        raise ComplexError(
            f"--points must be an integer of at least 4 for a sphere (got {points!r})"
        )
    p = sphere_points(int(points), np.random.default_rng(seed))
    f = _outward(ConvexHull(p).simplices, p)
    return make_sphere_complex(f, p, source=f"sphere({points}, seed={seed})")


# ----------------------------------------------------------------------------- files


def sphere_from_dict(c: dict[str, Any], source: str = "") -> SphereComplex:
    """A sphere from a design or complex file's ``complex`` object with ``"sphere": true``
    (fields ``faces`` and optionally ``vertices`` as [x, y, z] points)."""
    if not c.get("sphere"):
        _fail(source, "complex.sphere is not true (a disk or torus complex, not a sphere)")
    if "faces" not in c:
        _fail(source, "complex.faces is missing")
    return make_sphere_complex(c["faces"], c.get("vertices"), source=source)


def read_sphere(path) -> SphereComplex:
    """A sphere from a design or complex file (its ``complex`` object, or the top level, with
    ``"sphere": true``). The file's size, nesting and numbers are bounded as for every design
    file (:func:`.designfile.loads`); errors name the file."""
    from pathlib import Path

    from freeform.engine.errors import DesignFileError
    from freeform.engine.io.decode import loads, read_bytes
    from freeform.engine.limits import check

    p = Path(path)
    data = loads(read_bytes(p), str(p))
    c = data.get("complex", data) if isinstance(data, dict) else None
    if not isinstance(c, dict):
        raise DesignFileError(f"{p}: expected a JSON object with a 'complex' object")
    faces = c.get("faces")
    if isinstance(faces, list):
        check("faces", len(faces), f"{p}: complex.faces")
    return sphere_from_dict(c, source=str(p))


def sphere_to_dict(sc: SphereComplex) -> dict[str, Any]:
    """The ``complex`` object of a sphere's file (read back by :func:`sphere_from_dict`)."""
    return {
        "sphere": True,
        "n_vertices": sc.n_vertices,
        "faces": np.asarray(sc.faces).tolist(),
        "vertices": None if sc.vertices is None else np.asarray(sc.vertices).tolist(),
    }
