"""Gadget markings (paper §5): square gadgets by centre vertex, bowties by central
edge, checked against a complex's topology and with every role named.

:func:`gadget_layout` is called by ``complex.make_complex``; it needs only the topology's
arrays (:mod:`freeform.engine.complex.topology`), so this module imports nothing of ``complex``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from freeform.engine.complex.topology import Topology
from freeform.engine.complex.validation import fail as _fail
from freeform.engine.records import frozen


@dataclass(frozen=True, eq=False)
class Gadgets:
    """Gadget markings (paper §5): square gadgets by centre vertex, bowties by central edge."""

    square: np.ndarray = field(default_factory=lambda: frozen(np.zeros(0, np.int64)))
    bowtie: np.ndarray = field(default_factory=lambda: frozen(np.zeros((0, 2), np.int64)))

    @property
    def empty(self) -> bool:
        return len(self.square) == 0 and len(self.bowtie) == 0

    @property
    def count(self) -> int:
        return len(self.square) + len(self.bowtie)


@dataclass(frozen=True, eq=False)
class GadgetLayout:
    """The validated gadgets of a complex, with every role named (paper §5).

    Gadgets are numbered squares first, then bowties: gadget g < S is ``square[g]``, gadget
    S + t is ``bowtie[t]``.

    square       : (S,) int64     square centres a
    removed      : (V,) bool      circles the gadgets remove after packing (a, and a, b)
    square_ring  : (S,4) int64    the square's centre neighbours b, c, d, e, counter-clockwise
    bowtie_roles : (B,6) int64    a, b, c, d, e, f with faces acd, adb, bde, bef, abf, afc
                                  (counter-clockwise); d, f the two common neighbours of a, b
    face_gadget  : (F,) int64     the gadget that owns each face (its pentagons are replaced),
                                  or -1
    """

    square: np.ndarray
    removed: np.ndarray
    square_ring: np.ndarray
    bowtie_roles: np.ndarray
    face_gadget: np.ndarray

    @property
    def empty(self) -> bool:
        return len(self.square_ring) == 0 and len(self.bowtie_roles) == 0

    def describe(self, g: int) -> str:
        """'square gadget at vertex a' or 'bowtie gadget (a, b)' for gadget number g."""
        s = len(self.square_ring)
        if g < s:
            return f"square gadget at vertex {int(self.square[g])}"
        a, b = self.bowtie_roles[g - s, :2]
        return f"bowtie gadget ({int(a)}, {int(b)})"


def gadget_input(gadgets, source: str) -> Gadgets:
    """A Gadgets record from a record, a dict {square, bowtie} or None, as int64 arrays."""
    if gadgets is None:
        return Gadgets()
    if isinstance(gadgets, dict):
        sq, bt = gadgets.get("square", []), gadgets.get("bowtie", [])
    else:
        sq, bt = gadgets.square, gadgets.bowtie
    try:
        sq_a = np.asarray(sq if len(sq) else np.zeros(0), np.float64).reshape(-1)
        bt_a = np.asarray(bt if len(bt) else np.zeros((0, 2)), np.float64)
    except (TypeError, ValueError):
        _fail(source, "gadgets: square must be a list of vertices, bowtie a list of [a, b] edges")
    if bt_a.ndim != 2 or bt_a.shape[1] != 2:
        _fail(source, "gadgets: every bowtie must be an edge [a, b] of two vertices")
    for arr, what in ((sq_a, "square"), (bt_a.ravel(), "bowtie")):
        bad = ~np.isfinite(arr) | (arr != np.round(arr))
        if bad.any():
            name = f"{float(arr[bad][0]):g}"  # 1.5, nan: as written, not np.float64(1.5)
            _fail(source, f"gadgets: {what} names {name}, which is not a vertex index")
    return Gadgets(square=frozen(sq_a, np.int64), bowtie=frozen(bt_a, np.int64))


def gadget_layout(topo: Topology, g: Gadgets, torus: bool, source: str = "") -> GadgetLayout:
    """Check the gadget markings against the complex and name every role (paper §5).

    A square gadget's centre must be an interior vertex of degree 4; a bowtie's edge (a, b) must
    join two interior vertices of degree 4 that have exactly two common neighbours (d and f;
    then c, the fourth neighbour of a, differs from e, the fourth of b). Gadgets may not overlap:
    no face may belong to two of them (so no removed circle is another gadget's neighbour).
    Raises :class:`ComplexError` naming the gadget and the vertex or face.
    """
    nv = topo.n_vertices
    S, B = len(g.square), len(g.bowtie)
    removed = np.zeros(nv, bool)
    face_gadget = np.full(len(topo.faces), -1, np.int64)
    ring = np.zeros((S, 4), np.int64)
    roles = np.zeros((B, 6), np.int64)
    if S + B and torus:
        _fail(source, "gadgets on a torus are not supported (mark them on a disk complex)")
    names: list[str] = []
    for t, a in enumerate(g.square.tolist()):
        name = f"square gadget at vertex {a}"
        names.append(name)
        _check_centre(topo, a, name, source)
        if removed[a]:
            _fail(source, f"{name} is listed twice")
        ring[t] = topo.neighbours(a)
        _claim(topo, face_gadget, t, a, names, source)
        removed[a] = True
    for t, (a, b) in enumerate(g.bowtie.tolist()):
        name = f"bowtie gadget ({a}, {b})"
        names.append(name)
        roles[t] = _bowtie_roles(topo, a, b, name, source)
        for v in (a, b):
            _claim(topo, face_gadget, S + t, v, names, source)
        removed[a] = removed[b] = True
    return GadgetLayout(
        square=frozen(g.square, np.int64),
        removed=frozen(removed),
        square_ring=frozen(ring),
        bowtie_roles=frozen(roles),
        face_gadget=frozen(face_gadget),
    )


def _check_centre(topo: Topology, v: int, name: str, source: str) -> None:
    """A gadget's centre: an existing interior vertex of degree 4."""
    nv = topo.n_vertices
    if not 0 <= v < nv:
        _fail(source, f"{name}: vertex {v} does not exist (the complex has {nv} vertices)")
    if topo.boundary[v]:
        _fail(source, f"{name}: vertex {v} is on the boundary; it must be interior")
    if topo.degree[v] != 4:
        _fail(source, f"{name}: vertex {v} has degree {int(topo.degree[v])}, not 4")


def _claim(topo: Topology, face_gadget, gid: int, v: int, names: list[str], source: str):
    """Mark the faces around v as gadget ``gid``'s (named ``names[gid]``), in ``face_gadget``;
    a face another gadget holds is an overlap."""
    corners = topo.flower_corner[topo.flower_ptr[v] : topo.flower_ptr[v + 1]]
    for fc in corners // 3:
        if face_gadget[fc] >= 0 and face_gadget[fc] != gid:
            other = names[face_gadget[fc]]
            _fail(
                source,
                f"{names[gid]} overlaps {other}: both use face {int(fc)} "
                f"{topo.faces[fc].tolist()} (vertex {v})",
            )
        face_gadget[fc] = gid


def _bowtie_roles(topo: Topology, a: int, b: int, name: str, source: str) -> tuple:
    """(a, b, c, d, e, f) of the bowtie on edge (a, b): d and f the common neighbours, c the
    fourth neighbour of a, e that of b (faces acd, adb, bde, bef, abf, afc)."""
    if a == b:
        _fail(source, f"{name}: the edge joins vertex {a} to itself")
    _check_centre(topo, a, name, source)
    _check_centre(topo, b, name, source)
    na, nb = topo.neighbours(a), topo.neighbours(b)
    if b not in na:
        _fail(source, f"{name}: vertices {a} and {b} are not adjacent")
    common = sorted(set(na.tolist()) & set(nb.tolist()))
    if len(common) != 2:
        _fail(
            source,
            f"{name}: vertices {a} and {b} have {len(common)} common neighbours {common}, not 2",
        )
    k = int(np.flatnonzero(na == b)[0])
    c, d, f = na[(k + 2) % 4], na[(k - 1) % 4], na[(k + 1) % 4]
    m = int(np.flatnonzero(nb == a)[0])
    e = nb[(m + 2) % 4]
    # a's flower is c, d, b, f and b's is a, d, e, f (counter-clockwise)
    assert nb[(m + 1) % 4] == d and nb[(m + 3) % 4] == f
    return a, b, c, d, e, f
