"""The patch on the sphere: the planar tables, spherical coordinates.

Which points join is combinatorial, so the planar builders make the tables: a sphere is closed, like
a torus, and a *stand-in* :class:`~.complex.Complex` (the sphere's faces, every vertex interior, no
gadgets) and :class:`~.packing.Packing` (the angular radii, a planar drawing that only has to be
finite, no frames) go through :func:`~.patch.build_patch` and :func:`~.motifs.build_motifs`
unchanged. Their planar coordinates are never used: every instance of the patch is re-placed on the
unit sphere from its *key* (which point it is), and the motif evaluation on the sphere
(:mod:`freeform.engine.pattern.sphere.motifs`) replaces the planar one.

Instances on the sphere. A circle is a cap with unit centre c and angular radius ρ. For an
instance owned by circle v, in the unit tangent direction u at c_v (toward a neighbour w for a
tangency T[v,w]; the bisector of the directions toward the two neighbours of a face for an arc
midpoint M[v,f]), scaling by τ along the geodesic from the centre gives

    p(τ) = cos(τ ρ_v) c_v + sin(τ ρ_v) u,

exactly on the sphere for every τ (at τ = 1 the tangency points of the packing). A pentagon's o
is the incentre of the face's spherical triangle of centres: its incircle touches the sides at
the three tangency points (tangent lengths from each centre are its ρ), so o is the pole of the
plane through them; it does not depend on τ.

Keys (the contract of :func:`~.patch.build_patch` without gadgets): a tangency T is its flower
entry e in [0, D); an arc point is D + the arc index, and with no removed circles every entry
has exactly one arc (its midpoint), so arc index = entry; an incentre is 2D + its face.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from freeform.engine.complex.gadgets import Gadgets
from freeform.engine.complex.sphere import SphereComplex
from freeform.engine.complex.topology import Topology
from freeform.engine.complex.triangulation import Complex, _chain_corners, _flowers
from freeform.engine.geometry import cross3, dot3, tangent_toward, unit3
from freeform.engine.packing.layout import Packing
from freeform.engine.packing.sphere import SpherePacking
from freeform.engine.pattern.motifs import Motifs, build_motifs
from freeform.engine.pattern.patch import Patch, build_patch
from freeform.engine.records import frozen


@dataclass(frozen=True, eq=False)
class SpherePatch:
    """The planar patch and motif tables of a sphere, and its instances on the sphere.

    stand_in : Complex   the sphere's faces as a closed planar-style complex (topology only)
    patch    : Patch     built from the stand-in (its coordinates mean nothing)
    motifs   : Motifs    the motif tables built from that patch
    centre (N, 3), direction (N, 3), rho (N,), owned (N,) bool
                         instance i = cos(τ ρ) centre + sin(τ ρ) direction where owned; the
                         fixed point ``centre`` (a face's incentre) where not
    """

    stand_in: Complex
    patch: Patch
    motifs: Motifs
    centre: np.ndarray
    direction: np.ndarray
    rho: np.ndarray
    owned: np.ndarray

    def points(self, tau) -> np.ndarray:
        """(N, 3) every patch instance for τ (a scalar, or (V,) per circle)."""
        own = self.patch.owner
        t = tau if np.ndim(tau) == 0 else np.asarray(tau, np.float64)[np.maximum(own, 0)]
        a = np.asarray(t * self.rho)[..., None]
        p = np.cos(a) * self.centre + np.sin(a) * self.direction
        return np.where(self.owned[:, None], p, self.centre)


def sphere_topology(sc: SphereComplex) -> Topology:
    """The sphere's flowers (every vertex interior: each flower is a cycle)."""
    f = np.asarray(sc.faces, np.int64)
    nv = sc.n_vertices
    cv = f.ravel()
    cn = np.roll(f, -1, axis=1).ravel()
    cp = np.roll(f, -2, axis=1).ravel()
    order, ptr, is_bnd = _chain_corners(cv, cn, cp, nv, sc.source)
    if is_bnd.any():  # make_sphere_complex checked every edge has its reverse
        raise AssertionError("sphere_topology: a sphere vertex lies on a boundary")
    flower, corner, fptr = _flowers(order, ptr, is_bnd, cn, cp)
    return Topology(
        n_vertices=nv,
        faces=frozen(f),
        flower_ptr=frozen(fptr, np.int64),
        flower=frozen(flower, np.int64),
        flower_corner=frozen(corner, np.int64),
        degree=frozen(np.diff(fptr), np.int64),
        boundary=frozen(np.zeros(nv, bool)),
        boundary_cycle=frozen(np.zeros(0, np.int64)),
        depth=frozen(np.full(nv, nv, np.int64)),  # "infinitely deep", as on a torus
        edges=frozen(sc.edges, np.int64),
    )


def stand_in(sc: SphereComplex, sp: SpherePacking) -> tuple[Complex, Packing]:
    """The planar-style complex and packing the planar builders read (see the module
    docstring). The drawing is the stereographic projection from the pole's centre (the pole
    itself at 0): finite, so the builders' direction arithmetic stays finite; nothing of it is
    used for geometry."""
    topo = sphere_topology(sc)
    cx = Complex(
        faces=frozen(sc.faces, np.int64),
        n_vertices=sc.n_vertices,
        vertices=None,
        torus=True,  # closed: every circle is interior and may be a rosette
        keep=None,
        gadgets=Gadgets(),
        topology=topo,
        source=sc.source,
        layout=None,
    )
    c = np.asarray(sp.centers)
    n = c[sc.pole]
    e1 = unit3(np.cross(n, np.eye(3)[int(np.argmin(np.abs(n)))]))
    e2 = np.cross(n, e1)
    with np.errstate(divide="ignore", invalid="ignore"):
        z = (c @ e1 + 1j * (c @ e2)) / (1 - c @ n)
    z[sc.pole] = 0
    pk = Packing(
        radii=frozen(sp.radii),
        centers=frozen(np.stack([z.real, z.imag], 1)),
        lattice=None,
        face_shift=frozen(np.zeros((len(sc.faces), 3), np.complex128)),
        angle_error=sp.angle_error,
        tangency_error=sp.tangency_error,
        solver="sphere",
        iterations=sp.iterations,
    )
    return cx, pk


def build_sphere_patch(sc: SphereComplex, sp: SpherePacking) -> SpherePatch:
    """The planar tables of the sphere and its instances on the unit sphere."""
    cx, pk = stand_in(sc, sp)
    topo = cx.topology
    with np.errstate(divide="ignore", invalid="ignore"):  # the stand-in's folded pole faces
        patch = build_patch(cx, pk)
    kept = np.ones(sc.n_vertices, bool)
    motifs = build_motifs(patch, kept)
    c = np.asarray(sp.centers, np.float64)
    rho = np.asarray(sp.radii, np.float64)
    D = len(topo.flower)
    nf = len(sc.faces)
    owner = topo.flower_owner
    ptr = topo.flower_ptr
    e = np.arange(D)
    nxt = np.where(e + 1 == ptr[owner + 1], ptr[owner], e + 1)  # the next entry around v
    t_dir = tangent_toward(c[owner], c[topo.flower])  # (D, 3) toward each neighbour
    m_dir = unit3(t_dir + t_dir[nxt])  # the arc after entry e: between its two neighbours
    # incentres: the pole of the plane through the face's three tangency points
    f = np.asarray(sc.faces, np.int64)
    a, b, cc = c[f[:, 0]], c[f[:, 1]], c[f[:, 2]]
    ra, rb, rc = rho[f[:, 0], None], rho[f[:, 1], None], rho[f[:, 2], None]
    tab = np.cos(ra) * a + np.sin(ra) * tangent_toward(a, b)
    tbc = np.cos(rb) * b + np.sin(rb) * tangent_toward(b, cc)
    tca = np.cos(rc) * cc + np.sin(rc) * tangent_toward(cc, a)
    inc = unit3(cross3(tbc - tab, tca - tab))
    inc *= np.sign(dot3(inc, a + b + cc))[:, None]
    key = np.asarray(patch.key)
    if key.max(initial=0) >= 2 * D + nf:
        raise AssertionError("sphere patch: a key beyond the incentres (gadgets on a sphere?)")
    is_t, is_m, is_o = key < D, (key >= D) & (key < 2 * D), key >= 2 * D
    n = len(key)
    centre = np.empty((n, 3))
    direction = np.zeros((n, 3))
    own = np.asarray(patch.owner)
    centre[~is_o] = c[own[~is_o]]
    direction[is_t] = t_dir[key[is_t]]
    direction[is_m] = m_dir[key[is_m] - D]
    centre[is_o] = inc[key[is_o] - 2 * D]
    entry = np.where(is_t, key, key - D)[~is_o]
    if not ((own >= 0) == ~is_o).all() or not (owner[entry] == own[~is_o]).all():
        raise AssertionError("sphere patch: an instance's key and owner disagree")
    return SpherePatch(
        stand_in=cx,
        patch=patch,
        motifs=motifs,
        centre=frozen(centre),
        direction=frozen(direction),
        rho=frozen(np.where(is_o, 0.0, rho[np.maximum(own, 0)])),
        owned=frozen(~is_o),
    )
