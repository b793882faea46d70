"""Stroke geometry on the CPU: segments and polylines → per-segment instances, the geometry of
explicit line and band layers (``render.scene.layers`` turns them into pattern-layer strands).

Pure numpy, float64. Every instance is one segment
``p0 → p1`` with, at each end, a *join code* and a *mitre normal*:

- ``join < 0``: an open end (finished with the style's cap);
- ``join >= 0``: a joint with the neighbouring segment of the same polyline, mitred while the
  band half-width (world units) is at most ``join``, drawn round beyond that.

The mitre normal at a joint between incoming direction ``a`` and outgoing ``b`` is
``unit(a + b)``; the mitre line through the joint is perpendicular to it. Each joint is computed
once and copied to both segments that meet there, so the two halves of a mitred joint meet on
bit-identical numbers. A joint is mitred only while (SVG's rule) ``1 / cos(φ/2) <= miter_limit``
(φ the turning angle) and the mitre reaches at most half-way along either segment
(``h · tan(φ/2) <= min(len_in, len_out) / 2``); otherwise it is round.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from freeform.engine.geometry import unit2_and_length

#: join value meaning "always mitre" (straight-through joints).
ALWAYS_MITRE = 1e30


@dataclass(frozen=True, eq=False)
class Polylines:
    """Polylines in CSR form.

    ptr : (S+1,) int64 — polyline s is ``points[ptr[s]:ptr[s+1]]``
    points : (P, 2) float64 — world coordinates
    closed : (S,) bool — polyline s joins its last point back to its first
    """

    ptr: np.ndarray
    points: np.ndarray
    closed: np.ndarray

    def __post_init__(self) -> None:
        ptr = np.asarray(self.ptr, dtype=np.int64)
        pts = np.asarray(self.points, dtype=np.float64).reshape(-1, 2)
        closed = np.asarray(self.closed, dtype=bool).reshape(-1)
        if (
            ptr.ndim != 1
            or ptr.size < 1
            or ptr[0] != 0
            or ptr[-1] != len(pts)
            or np.any(np.diff(ptr) < 0)
        ):
            raise ValueError("ptr must be non-decreasing, start at 0 and end at len(points)")
        if closed.size != ptr.size - 1:
            raise ValueError(f"closed has {closed.size} flags for {ptr.size - 1} polylines")
        if not np.all(np.isfinite(pts)):
            raise ValueError("polyline points must be finite")
        object.__setattr__(self, "ptr", ptr)
        object.__setattr__(self, "points", pts)
        object.__setattr__(self, "closed", closed)

    @property
    def count(self) -> int:
        """Number of polylines S."""
        return int(self.ptr.size - 1)

    @classmethod
    def from_list(
        cls, lines: Sequence[np.ndarray], closed: bool | Sequence[bool] = False
    ) -> Polylines:
        """From a list of ``(m_s, 2)`` arrays and one flag (or one per polyline).

        >>> p = Polylines.from_list([[[0, 0], [1, 0]], [[0, 1], [1, 1], [1, 2]]], closed=False)
        >>> p.ptr.tolist(), p.closed.tolist()
        ([0, 2, 5], [False, False])
        """
        arrays = [np.asarray(a, dtype=np.float64).reshape(-1, 2) for a in lines]
        sizes = np.array([len(a) for a in arrays], dtype=np.int64)
        ptr = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
        pts = np.concatenate(arrays) if arrays else np.zeros((0, 2))
        flags = np.broadcast_to(np.asarray(closed, dtype=bool), (len(arrays),)).copy()
        return cls(ptr, pts, flags)


@dataclass(frozen=True, eq=False)
class StrokeGeometry:
    """Per-segment stroke instances (float64, world units).

    p0, p1 : (n, 2) — segment ends
    n0, n1 : (n, 2) — forward unit mitre normals at the start and end joints (segment direction
             at open ends)
    join : (n, 2) — join codes of the two ends (see the module docstring)
    line : (n,) int64 — index of the polyline (or of the input segment) each instance belongs to
    k0 : (n,) int64 — index, in the *input* points of its polyline, of the point p0 (−1 for
         lone segments); p1 is point k0 + 1 (or 0 where a closed polyline wraps)
    """

    p0: np.ndarray
    p1: np.ndarray
    n0: np.ndarray
    n1: np.ndarray
    join: np.ndarray
    line: np.ndarray
    k0: np.ndarray

    @property
    def count(self) -> int:
        """Number of instances n."""
        return int(self.p0.shape[0])

    def bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` of all segment ends; ``(0, 0, 0, 0)`` when empty."""
        if self.count == 0:
            return (0.0, 0.0, 0.0, 0.0)
        pts = np.concatenate([self.p0, self.p1])
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))


def segment_strokes(segments: np.ndarray) -> StrokeGeometry:
    """Lone segments, each with two open (capped) ends.

    segments : (N, 4) float64 — rows ``[x0, y0, x1, y1]`` in world units (``design.segments``)

    >>> segment_strokes(np.zeros((0, 4))).count
    0
    """
    seg = np.asarray(segments, dtype=np.float64).reshape(-1, 4)
    if not np.all(np.isfinite(seg)):
        raise ValueError("segments must be finite")
    p0, p1 = seg[:, :2].copy(), seg[:, 2:].copy()
    d, _ = unit2_and_length(p1 - p0)
    n = len(seg)
    return StrokeGeometry(
        p0,
        p1,
        d,
        d.copy(),
        np.full((n, 2), -1.0),
        np.arange(n, dtype=np.int64),
        np.full(n, -1, dtype=np.int64),
    )


def polyline_strokes(polylines: Polylines, miter_limit: float = 4.0) -> StrokeGeometry:
    """Segments of polylines with their joints (mitred where the limit allows).

    Consecutive repeated points are dropped, as is a closing point equal to the first; a
    polyline with fewer than two distinct points draws nothing, and a "closed" one with two
    points is drawn open.
    """
    if miter_limit < 1.0:
        raise ValueError(f"miter_limit must be >= 1, got {miter_limit}")
    ptr, pts, orig = _distinct_points(polylines)
    counts = np.diff(ptr)
    s_count = polylines.count
    closed = polylines.closed & (counts >= 3)
    nseg = np.where(counts >= 2, np.where(closed, counts, counts - 1), 0)
    segptr = np.concatenate([[0], np.cumsum(nseg)])
    total = int(segptr[-1])
    line = np.repeat(np.arange(s_count), nseg)
    j = np.arange(total) - segptr[line]
    m = counts[line]
    i0 = ptr[line] + j
    i1 = ptr[line] + (j + 1) % np.maximum(m, 1)
    p0, p1 = pts[i0], pts[i1]
    d, length = unit2_and_length(p1 - p0)
    join_end, n_end = _end_joints(d, length, line, j, nseg, segptr, closed, miter_limit)
    # The start joint of a segment is the end joint of its predecessor (same numbers).
    has_prev = (j > 0) | closed[line]
    prv = np.where(j == 0, segptr[line] + nseg[line] - 1, np.arange(total) - 1)
    join_start = np.where(has_prev, join_end[prv], -1.0)
    n_start = np.where(has_prev[:, None], n_end[prv], d)
    return StrokeGeometry(
        p0,
        p1,
        n_start,
        n_end,
        np.stack([join_start, join_end], axis=1),
        line.astype(np.int64),
        orig[i0].astype(np.int64),
    )


def _distinct_points(polylines: Polylines):
    """``(ptr (S+1,), points (P', 2), orig (P',))``: the polylines without points equal to
    their predecessor, nor a closing point equal to the first; ``orig`` is the index of each
    kept point among its polyline's input points."""
    pts_all, ptr_all = polylines.points, polylines.ptr
    s_count = polylines.count
    line_of_point = np.repeat(np.arange(s_count), np.diff(ptr_all))
    local = np.arange(len(pts_all)) - ptr_all[line_of_point]
    keep = np.ones(len(pts_all), dtype=bool)
    if len(pts_all) > 1:
        same = np.all(pts_all[1:] == pts_all[:-1], axis=1) & (local[1:] > 0)
        keep[1:] = ~same
    counts = np.bincount(line_of_point[keep], minlength=s_count).astype(np.int64)
    ptr = np.concatenate([[0], np.cumsum(counts)])
    pts = pts_all[keep]
    orig = local[keep]
    last = ptr[1:] - 1
    dup_close = polylines.closed & (counts >= 2)
    dup_close[dup_close] = np.all(pts[last[dup_close]] == pts[ptr[:-1][dup_close]], axis=1)
    if np.any(dup_close):
        keep2 = np.ones(len(pts), dtype=bool)
        keep2[last[dup_close]] = False
        counts = counts - dup_close
        ptr = np.concatenate([[0], np.cumsum(counts)])
        pts, orig = pts[keep2], orig[keep2]
    return ptr, pts, orig


def _end_joints(d, length, line, j, nseg, segptr, closed, miter_limit: float):
    """``(join (n,), normal (n, 2))`` of the joint at the END of every segment with the next
    one of its polyline (where one exists; else an open end, −1, and the segment's direction):
    the mitre normal unit(a + b) and the largest half-width still mitred (module docstring)."""
    total = len(line)
    is_last = j == nseg[line] - 1
    has_next = ~is_last | closed[line]
    nxt = np.where(is_last, segptr[line], np.arange(total) + 1)
    a, b = d, d[nxt]
    mid, mid_len = unit2_and_length(a + b)
    c = np.clip(np.sum(a * b, axis=1), -1.0, 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio_ok = (1.0 + c) * miter_limit**2 >= 2.0  # 1/cos(φ/2) <= limit
        tan_half = np.sqrt(np.maximum(1.0 - c, 0.0) / np.maximum(1.0 + c, 1e-300))
        reach = 0.5 * np.minimum(length, length[nxt])
        hmax = np.where(tan_half > 0.0, reach / tan_half, ALWAYS_MITRE)
    hmax = np.where(ratio_ok & (mid_len > 1e-12), np.minimum(hmax, ALWAYS_MITRE), 0.0)
    join_end = np.where(has_next, hmax, -1.0)
    n_end = np.where(has_next[:, None] & (mid_len[:, None] > 1e-12), mid, d)
    return join_end, n_end
