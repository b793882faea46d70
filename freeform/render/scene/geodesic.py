"""A hyperbolic design drawn along its geodesics: the strands, crossings and faces over the
virtual point table of its segments subdivided along their geodesics
(``engine.pattern.hyperbolic.geodesics``), and the cuts of its interlacing spread over the pieces.

Cuts. A run's cut (``render.plane.runs``) removes from an under band what lies within the over
band's reach of the over strand's line; only the runs through the crossing carry it. A
subdivided segment's pieces are short, often shorter than that reach, so the pieces after the
first would draw over the over band. Every piece of a segment is therefore given the cut of the
nearer crossing at the segment's ends (the pieces from each end toward the middle): within one
segment the strand bends only by its geodesic's curvature, never turns, so it meets the over
line once, at the crossing, and the cut takes only the gap there. (Cutting across a turn is
what ``render.plane.runs`` warns against; a segment's pieces never turn.)
"""

from __future__ import annotations

import dataclasses

import numpy as np

from freeform.render.plane.runs import Runs, StrandNet, build_runs


def geodesic_topology(structure, net: StrandNet):
    """``(StrandNet, Runs, face_ptr, face_ids, Refinement)``: the strands ``net`` (the
    structure's, or those a finish draws) and the structure's faces subdivided along their
    geodesics at the structure's reference (τ, θ); the refinement's ``points`` makes a frame's
    table from a design's points."""
    from freeform.engine.design.hyperbolic import hyperbolic_geometry
    from freeform.engine.pattern.hyperbolic.geodesics import refine

    st = structure.strands
    ref = hyperbolic_geometry(structure, structure.tau, structure.theta).points
    sp, si, over, under, fp, fi, refinement = refine(
        net.ptr, net.ids, net.closed, net.over, net.under, st.face_ptr, st.face_ids, ref
    )
    bent = StrandNet(sp, si, net.closed, over, under, np.zeros(len(si), bool))
    return bent, spread_cuts(build_runs(bent), len(ref)), fp, fi, refinement


def spread_cuts(runs: Runs, n_points: int) -> Runs:
    """``runs`` with every cut copied along the pieces of its segment, from each crossing
    toward the segment's middle (module docstring): a piece takes a cut across a virtual point
    (id ≥ ``n_points``, inside a segment), never across a point of the design."""
    clips, cross = runs.clips.copy(), runs.clip_cross.copy()
    pos = runs.clip_pos.copy()
    fronts = [np.flatnonzero(clips[:, 0, 0] >= 0)] * 2
    for _ in range(len(runs.a)):
        grown = False
        for d, (nb, shared) in enumerate(((runs.prev_run, runs.a), (runs.next_run, runs.b))):
            src = fronts[d]
            tgt = nb[src]
            ok = tgt >= 0
            ok[ok] &= (shared[src[ok]] >= n_points) & (clips[tgt[ok], 0, 0] < 0)
            tgt, first = np.unique(tgt[ok], return_index=True)
            src = src[ok][first]
            clips[tgt], cross[tgt], pos[tgt] = clips[src], cross[src], -1
            fronts[d] = tgt
            grown |= bool(len(tgt))
        if not grown:
            break
    return dataclasses.replace(runs, clips=clips, clip_cross=cross, clip_pos=pos)
