"""The design file's counts and its derived geometry in columns (``--with-geometry``,
docs/formats.md), for the plane's, the disk's and the sphere's designs alike: one array per
column, one row per item, lists of points as one array of points with the offsets ``ptr``."""

from __future__ import annotations

from typing import Any

import numpy as np


def stats(d) -> dict[str, Any]:
    """The file's ``stats``: counts of what the design draws, plane or sphere."""
    s = d.structure
    return {
        "rosettes": int(s.kept.sum()),
        "segments": len(d.segments),
        "broken_fillers": d.geometry.broken_fillers,
        "broken_stars": d.geometry.broken_stars,
        "strands": s.strands.n_strands,
        "crossings": len(s.strands.cross_id),
        "alternation_conflicts": s.strands.conflicts,
    }


def geometry_columns(d, digits: int | None) -> dict[str, Any]:
    """The derived geometry of ``--with-geometry``, one array per column (docs/formats.md):
    ``rosettes`` {vertex, order, center, radius}, ``polygons`` {kind, vertex, ptr, points},
    ``segments`` (K, 4) (on the sphere (K, 6)), ``strands`` {closed, ptr, points},
    ``crossings`` {point, over, under}; list i of a ptr column is ``points[ptr[i]:ptr[i+1]]``.
    Coordinates rounded to ``digits`` (arrays, for orjson), or (None) lists at full precision."""
    from freeform.engine.design import arrays

    def xy(a):
        a = np.asarray(a, np.float64)
        return np.round(a, digits) if digits is not None else a.tolist()

    def ints(a):
        a = np.ascontiguousarray(a, np.int64)
        return a if digits is not None else a.tolist()

    ros, pg = arrays.rosettes(d), arrays.polygons(d)
    st, cr = arrays.strands(d), arrays.crossings(d)
    seg = np.asarray(d.segments, np.float64).reshape(len(d.segments), -1)
    return {
        "rosettes": {
            "vertex": ints(ros["vertex"]),
            "order": ints(ros["order"]),
            "center": xy(ros["center"]),
            "radius": xy(ros["radius"]),
        },
        "polygons": {
            "kind": pg.kind.tolist(),
            "vertex": ints(pg.vertex),
            "ptr": ints(pg.ptr),
            "points": xy(pg.points),
        },
        "segments": xy(seg),
        "strands": {"closed": st.closed.tolist(), "ptr": ints(st.ptr), "points": xy(st.points)},
        "crossings": {
            "point": xy(cr["point"]),
            "over": ints(cr["over"]),
            "under": ints(cr["under"]),
        },
    }
