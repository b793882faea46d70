"""Where the polygon points of each circle lie on it (paper §5): per flower entry,
the tangency it keeps and the points of the arc after it, with gadgets' removed circles accounted
for. Used by :mod:`freeform.engine.pattern.patch` to build the cyclic polygons and the gadget
fillers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class Arcs:
    """Per flower entry e (a circle v and its neighbour w = flower[e]; the face after w):

    kept      : (D,) bool        w is not removed: v keeps its tangency T[v,w]
    tdir      : (D,) complex     unit direction from v toward w (T[v,w] = c + τ r tdir)
    count     : (D,) int64       points on the arc after a kept T up to the next kept T: 1 (the
                                 arc midpoint M), or r for an arc across r removed circles
                                 (split into r + 1 equal pieces); 0 where there is no arc
    ptr       : (D+1,) int64     CSR of those points into ``dir``
    dir       : (n,) complex     their unit directions from v, counter-clockwise along the arc
    next_entry: (D,) int64       the next entry around v (cyclic at interior v), -1 at the end
    entry_of_corner : (3F,) int64  the entry whose face follows it (w = the corner's next)
    """

    kept: np.ndarray
    tdir: np.ndarray
    count: np.ndarray
    ptr: np.ndarray
    dir: np.ndarray
    next_entry: np.ndarray
    entry_of_corner: np.ndarray


def circle_arcs(topo, removed, u_next, u_prev, u_mid, ang) -> Arcs:
    """Where the polygon points of every circle lie, gadgets' removed circles accounted for.

    A circle that loses its tangencies with a run of r consecutive removed neighbours builds
    its arc between the two tangencies that remain: the arc spans the r + 1 face angles of the
    run and is split into r + 1 equal pieces (paper §5: r = 1 at a square gadget and at a
    bowtie's c and e, so 2 pieces; r = 2 at a bowtie's d and f, so 3). The polygon then loses
    r tangencies and r + 1 arc midpoints and gains r points: 2·deg - (R + ρ) vertices for R
    removed neighbours in ρ runs.
    """
    fc = topo.flower_corner
    D = len(fc)
    ptr = topo.flower_ptr
    owner = topo.flower_owner
    e = np.arange(D)
    nxt = e + 1
    last = nxt == ptr[owner + 1]
    nxt = np.where(last, np.where(topo.boundary[owner], -1, ptr[owner]), nxt)
    entry_of_corner = np.full(len(u_next), -1, np.int64)
    entry_of_corner[fc[fc >= 0]] = np.flatnonzero(fc >= 0)
    has_c = fc >= 0
    c0 = np.maximum(fc, 0)
    prev_c = fc[np.maximum(e - 1, 0)]
    tdir = np.where(has_c, u_next[c0], u_prev[np.maximum(prev_c, 0)])
    kept = ~removed[topo.flower]
    alive = ~removed[owner] & kept & has_c
    run = np.zeros(D, np.int64)
    span = np.where(has_c, ang[c0], 0.0)
    cur = nxt.copy()
    act = np.flatnonzero(alive & (cur >= 0))
    act = act[removed[topo.flower[cur[act]]]]
    while len(act):  # walk over the run of removed neighbours after each kept tangency
        run[act] += 1
        span[act] += ang[fc[cur[act]]]
        cur[act] = nxt[cur[act]]
        act = act[cur[act] >= 0]
        act = act[removed[topo.flower[cur[act]]]]
    count = np.where(alive, np.maximum(run, 1), 0)
    aptr = np.concatenate([[0], np.cumsum(count)])
    a_e = np.repeat(e, count)
    a_j = np.arange(len(a_e)) - aptr[a_e]
    a_run = run[a_e]
    # plain arcs keep the exact bisector (so a patch without gadgets is unchanged); arcs across
    # removed circles are divided by angle from the kept tangency before them
    step = np.exp(1j * span[a_e] * (a_j + 1) / (a_run + 1))
    d = np.where(a_run == 0, u_mid[c0[a_e]], u_next[c0[a_e]] * step)
    return Arcs(
        kept=kept,
        tdir=tdir,
        count=count,
        ptr=aptr,
        dir=d,
        next_entry=nxt,
        entry_of_corner=entry_of_corner,
    )
