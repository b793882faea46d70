"""A structure whose patch is fixed at given points: the figures of the paper's alternatives to
the scaled patch (§7: regular polygons in the circles, cyclic polygons offset inward), drawn
with motifs by the ordinary pipeline.

The patch's vertex instances are ``anchor + τ·spoke`` (engine/pattern/patch.py); the variant sets
``anchor`` to the given points and every spoke to 0, so the patch no longer moves with τ, and
rebuilds the motifs' linear rows on it (their combinatorics are the patch's, unchanged). The τ a
design of the variant is evaluated with then only sets each wheel star's inner circle (radius
α·τ·r·cos(π/n), paper §4.4): give the τ per circle that matches the variant's polygons
(:func:`offset_star_tau` for an offset). The strands, their crossings and the barrels' X/PIC
choices are the original structure's (made at its reference τ), so a filler that the new points
distort is drawn as PIC draws it there, fallbacks counted: the paper's point.

Gadget designs are refused: a gadget's o carries extra τ terms in the motifs' rows
(``Motifs.lin_extra``) that fixed points would count twice.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from freeform.engine.design.planar import Design, Structure
from freeform.engine.errors import ParameterError
from freeform.engine.params import Params
from freeform.engine.pattern.motifs.evaluate import evaluate, linear_cache
from freeform.engine.pattern.patch import CYCLIC
from freeform.engine.records import Derived, frozen


def fixed_structure(structure: Structure, points: np.ndarray) -> Structure:
    """``structure`` with its patch's instances fixed at ``points`` (N,) complex128 (the
    instances' own order, as ``patch.points`` gives them) and the motifs' rows rebuilt."""
    p = structure.patch
    if len(p.extra_inst) or structure.motifs.lin_extra is not None:
        raise ParameterError("a patch variant of a design with gadgets is not supported")
    points = np.asarray(points, np.complex128)
    if points.shape != p.anchor.shape:
        raise ValueError(f"points must be ({len(p.anchor)},), not {points.shape}")
    patch = dataclasses.replace(p, anchor=frozen(points), spoke=frozen(np.zeros_like(points)))
    motifs = dataclasses.replace(structure.motifs, patch=patch)
    return dataclasses.replace(
        structure,
        patch=patch,
        motifs=motifs,
        cache=linear_cache(motifs),
        derived=Derived(),
    )


def offset_star_tau(structure: Structure, d: float) -> np.ndarray:
    """The τ per circle (V,) whose inner star circle fits a cyclic polygon offset inward by d:
    the polygon's edge midpoints lie about r·cos(π/n) − d from the centre, so
    τ_v = 1 − d / (r_v cos(π/n_v)) (1 where a circle has no polygon)."""
    p = structure.patch
    tau = np.ones(structure.complex.n_vertices)
    g = np.flatnonzero(p.kind == CYCLIC)
    n = p.sizes[g]
    tau[p.vertex[g]] = 1.0 - d / (p.radius[g] * np.cos(np.pi / n))
    return np.clip(tau, 1e-3, 1.0)


def variant_design(structure: Structure, params: Params, star_tau=None) -> Design:
    """A design of a :func:`fixed_structure` at ``params`` (θ; τ sets the stars' inner circles,
    or ``star_tau`` (V,) per circle)."""
    tau = params.tau if star_tau is None else np.asarray(star_tau, np.float64)
    geo = evaluate(structure.motifs, tau, params.theta, structure.cache)
    return Design(params=params, structure=structure, geometry=geo)
