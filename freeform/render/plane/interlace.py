"""Interlaced bands and filled faces: the two richer drawing styles (engine-independent).

Inputs are the engine's arrays (docs/architecture.md, *Strands*), passed explicitly:

- strands: ``Polylines`` (``strand_ptr (S+1,)``, ``strand_points (P, 2)``, ``closed (S,)``);
- ``Crossings``: ``point (C, 2)``, ``over (C, 2)`` and ``under (C, 2)`` as ``[strand, k]`` with k
  the index of the crossing vertex among that strand's points;
- ``Faces``: ``face_ptr (G+1,)``, ``face_points (Q, 2)`` counter-clockwise, ``face_kind (G,)``
  (0 star, 1 petal, 2 other), ``face_parity (G,)`` (0/1).

**Bands.** Every strand is a band of half-width w with mitred joints; its long sides carry an
outline inside the band; its open ends are cut square with no outline. At a crossing the *over*
band is drawn whole and the *under* band is cut back: the strip of half-width ``w + gap`` around
the over strand's centre line (through the crossing, along the over strand's direction there) is
removed from the under band. The cut therefore runs parallel to the over band's edge, and the gap
between the over band and the cut end is ``gap`` wide, measured perpendicular to the over band,
on both sides and at any crossing angle (classic tools cut perpendicular to the *under* strand,
which makes the gap grow as the crossing gets shallower).
The strip is applied to the under strand's segments near the crossing (those that start within
``(w + gap + w) / sin β`` of it along the strand, β the crossing angle), at most one strip per
segment end.

**Faces.** Each face is triangulated once with mapbox_earcut (a fan where earcut fails, e.g. a
self-touching polygon), and coloured from a palette by parity or by kind
(``palettes.face_colors``); multisampling smooths the edges.

These layers are plain data: ``render.scene.layers.as_pattern`` turns them into pattern layers,
which the one GPU path draws (``render.gl.renderer.Renderer``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from freeform.render.errors import RenderError
from freeform.render.plane.strokes import Polylines, StrokeGeometry, polyline_strokes
from freeform.render.scene.records import Color, rgba
from freeform.render.style.palettes import Palette, face_colors, palette
from freeform.render.style.stroke import MAX_FILLS


@dataclass(frozen=True, eq=False)
class Crossings:
    """Strand crossings.

    point : (C, 2) float64; over, under : (C, 2) int64 rows ``[strand, k]``.
    """

    point: np.ndarray
    over: np.ndarray
    under: np.ndarray

    def __post_init__(self) -> None:
        pt = np.asarray(self.point, dtype=np.float64).reshape(-1, 2)
        over = np.asarray(self.over, dtype=np.int64).reshape(-1, 2)
        under = np.asarray(self.under, dtype=np.int64).reshape(-1, 2)
        if not (len(pt) == len(over) == len(under)):
            raise ValueError("crossings: point, over and under must have the same length")
        object.__setattr__(self, "point", pt)
        object.__setattr__(self, "over", over)
        object.__setattr__(self, "under", under)

    @property
    def count(self) -> int:
        """Number of crossings C."""
        return int(len(self.point))


@dataclass(frozen=True, eq=False)
class Faces:
    """Faces of the planar arrangement.

    ptr : (G+1,) int64; points : (Q, 2) float64 (face g is ``points[ptr[g]:ptr[g+1]]``,
    counter-clockwise); kind : (G,) int64 (0 star, 1 petal, 2 other); parity : (G,) int64 (0/1).
    """

    ptr: np.ndarray
    points: np.ndarray
    kind: np.ndarray
    parity: np.ndarray

    def __post_init__(self) -> None:
        ptr = np.asarray(self.ptr, dtype=np.int64)
        pts = np.asarray(self.points, dtype=np.float64).reshape(-1, 2)
        kind = np.asarray(self.kind, dtype=np.int64).reshape(-1)
        parity = np.asarray(self.parity, dtype=np.int64).reshape(-1)
        if ptr.ndim != 1 or ptr[0] != 0 or ptr[-1] != len(pts) or np.any(np.diff(ptr) < 0):
            raise ValueError("faces: ptr must be non-decreasing from 0 to len(points)")
        if not (len(kind) == len(parity) == len(ptr) - 1):
            raise ValueError("faces: kind and parity need one entry per face")
        for name, value in (("ptr", ptr), ("points", pts), ("kind", kind), ("parity", parity)):
            object.__setattr__(self, name, value)

    @property
    def count(self) -> int:
        """Number of faces G."""
        return int(len(self.ptr) - 1)

    @classmethod
    def from_list(
        cls, polygons: Sequence[np.ndarray], kind: Sequence[int], parity: Sequence[int]
    ) -> Faces:
        """From a list of ``(m, 2)`` counter-clockwise polygons."""
        arrays = [np.asarray(p, dtype=np.float64).reshape(-1, 2) for p in polygons]
        ptr = np.concatenate([[0], np.cumsum([len(a) for a in arrays])]).astype(np.int64)
        pts = np.concatenate(arrays) if arrays else np.zeros((0, 2))
        return cls(ptr, pts, np.asarray(kind), np.asarray(parity))


# --------------------------------------------------------------------------------- bands ---


@dataclass(frozen=True)
class BandStyle:
    """Appearance of interlaced bands.

    half_width : band half-width w (world units); gap : cut-back beyond the over band's edge
    (world units, perpendicular to it); outline : outline width on each long side, inside the
    band (world units); fills : strand fill colours, cycled by strand
    index (or chosen by ``band_geometry(fill_index=...)``); outline_color; miter_limit.
    """

    half_width: float = 0.03
    gap: float = 0.008
    outline: float = 0.006
    fills: tuple[Color, ...] = ("#f7f1e1",)
    outline_color: Color = "#1b2450"
    miter_limit: float = 4.0
    gap_fill: Literal["under", "outline"] = "under"

    def __post_init__(self) -> None:
        if self.gap_fill not in ("under", "outline"):
            raise ValueError(f"gap_fill must be 'under' or 'outline', got {self.gap_fill!r}")
        if not self.half_width > 0 or self.gap < 0 or self.outline < 0:
            raise ValueError("band half_width must be > 0, gap and outline >= 0")
        if not 1 <= len(self.fills) <= MAX_FILLS:
            raise ValueError(f"bands take 1 to {MAX_FILLS} fill colours, got {len(self.fills)}")
        for c in (*self.fills, self.outline_color):
            rgba(c)

    @classmethod
    def from_palette(
        cls,
        pal: Palette | str,
        half_width: float = 0.03,
        gap: float = 0.008,
        outline: float = 0.006,
        per_strand: bool = False,
        **kw: object,
    ) -> BandStyle:
        """Band colours from a palette: its first band fill, or (``per_strand``) all of its
        band fills cycled over the strands."""
        pal = palette(pal) if isinstance(pal, str) else pal
        fills = pal.band_fills if per_strand else pal.band_fills[:1]
        return cls(half_width, gap, outline, fills=fills, outline_color=pal.band_outline, **kw)  # type: ignore[arg-type]


@dataclass(frozen=True, eq=False)
class BandGeometry:
    """Band instances: strokes plus, per segment end, a removed strip.

    strokes : StrokeGeometry (n instances); clip : (n, 2, 4) float64 rows
    ``[cx, cy, nx, ny]`` (centre, unit normal of the over strand); clip_hw : (n, 2) float64
    strip half-widths (0: none); fill : (n,) int64 fill index; half_width : w.
    """

    strokes: StrokeGeometry
    clip: np.ndarray
    clip_hw: np.ndarray
    fill: np.ndarray
    half_width: float

    @property
    def count(self) -> int:
        """Number of instances n."""
        return self.strokes.count


def _instance_lookup(strokes: StrokeGeometry, strand: np.ndarray, k: np.ndarray) -> np.ndarray:
    """Instance index of the segment of ``strand`` that starts at input point ``k`` (or at the
    last kept point before it); −1 where the strand has no segment there."""
    big = int(max(strokes.k0.max(initial=0), k.max(initial=0))) + 2
    keys = strokes.line * big + strokes.k0
    q = strand * big + k
    idx = np.searchsorted(keys, q, side="right") - 1
    ok = (idx >= 0) & (strokes.line[np.maximum(idx, 0)] == strand)
    return np.where(ok, idx, -1)


def _tangent_at(
    strokes: StrokeGeometry,
    idx: np.ndarray,
    first: np.ndarray,
    last: np.ndarray,
    closed: np.ndarray,
) -> np.ndarray:
    """Unit direction of a strand at the start point of instance ``idx`` (bisector of the
    incoming and outgoing segments; one of them at an open end). first/last: the strand's
    first and last instance indices."""
    d = strokes.p1 - strokes.p0
    d = d / np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-300)[:, None]
    out = d[idx]
    prev = np.where(idx > first, idx - 1, np.where(closed, last, -1))
    inc = np.where((prev >= 0)[:, None], d[np.maximum(prev, 0)], out)
    t = inc + out
    n = np.hypot(t[:, 0], t[:, 1])
    return np.where((n > 1e-12)[:, None], t / np.maximum(n, 1e-300)[:, None], out)


def band_geometry(
    strands: Polylines,
    crossings: Crossings | None,
    style: BandStyle,
    fill_index: np.ndarray | None = None,
    reach_segments: int = 3,
) -> BandGeometry:
    """Band instances for ``strands`` with the under-crossings cut back (see module docstring).

    fill_index : optional (S,) int64 fill colour per strand (default strand index mod the number
    of fills); reach_segments : how many segments on each side of a crossing may be cut.
    """
    strokes = polyline_strokes(strands, style.miter_limit)
    n = strokes.count
    clip = np.zeros((n, 2, 4))
    clip_hw = np.zeros((n, 2))
    nfill = len(style.fills)
    if fill_index is None:
        fills = strokes.line % nfill
    else:
        fills = np.asarray(fill_index, dtype=np.int64)[strokes.line] % nfill
    if crossings is None or crossings.count == 0 or n == 0:
        return BandGeometry(strokes, clip, clip_hw, fills, style.half_width)
    cuts = _crossing_cuts(strands, strokes, crossings, style)
    seg, slot, c = _cut_segments(strokes, cuts, reach_segments)
    clip[seg, slot, :2] = cuts.centre[c]
    clip[seg, slot, 2:] = cuts.normal[c]
    clip_hw[seg, slot] = style.half_width + style.gap
    return BandGeometry(strokes, clip, clip_hw, fills, style.half_width)


@dataclass(frozen=True, eq=False)
class _Cuts:
    """The crossings found on both strands' instances, each the strip to cut from the under
    band: ``centre (C', 2)`` and ``normal (C', 2)`` (the over strand's unit normal there),
    ``reach (C',)`` how far along the under strand the strip can reach (``(h + w) / sin β``),
    and the under strand's instance ``iu``, its first instance ``fu``, instance count ``count``
    and closed flag ``closed`` (C',), with the strand's segment lengths ``length (n,)``."""

    centre: np.ndarray
    normal: np.ndarray
    reach: np.ndarray
    iu: np.ndarray
    fu: np.ndarray
    count: np.ndarray
    closed: np.ndarray
    length: np.ndarray


def _crossing_cuts(strands: Polylines, strokes: StrokeGeometry, crossings, style) -> _Cuts:
    """The strip each crossing cuts: the over strand's tangent there, and its reach along the
    under strand at the crossing angle β (at least sin β = 0.1)."""
    nseg = np.bincount(strokes.line, minlength=strands.count)
    segptr = np.concatenate([[0], np.cumsum(nseg)])
    closed = strands.closed & (nseg >= 3)
    length = np.hypot(*(strokes.p1 - strokes.p0).T)

    def strand_info(rows: np.ndarray) -> tuple:
        s, k = rows[:, 0], rows[:, 1]
        idx = _instance_lookup(strokes, s, k)
        return s, idx, segptr[s], segptr[s + 1] - 1, closed[s]

    so, io, fo, lo, co = strand_info(crossings.over)
    su, iu, fu, lu, cu = strand_info(crossings.under)
    good = (io >= 0) & (iu >= 0)
    so, io, fo, lo, co = (a[good] for a in (so, io, fo, lo, co))
    su, iu, fu, lu, cu = (a[good] for a in (su, iu, fu, lu, cu))
    t_over = _tangent_at(strokes, io, fo, lo, co)
    t_under = _tangent_at(strokes, iu, fu, lu, cu)
    normal = np.stack([-t_over[:, 1], t_over[:, 0]], axis=1)
    w = style.half_width
    h = w + style.gap
    sin_b = np.abs(t_over[:, 0] * t_under[:, 1] - t_over[:, 1] * t_under[:, 0])
    reach = (h + w) / np.maximum(sin_b, 0.1)
    return _Cuts(crossings.point[good], normal, reach, iu, fu, nseg[su], cu, length)


def _cut_segments(strokes: StrokeGeometry, cuts: _Cuts, reach_segments: int):
    """``(segment, slot, crossing)`` of every strip applied: the under strand's segments that
    start within a cut's reach, up to ``reach_segments`` on each side of the crossing (slot 0
    after it, 1 before), the nearest crossing for each segment end."""
    iu, fu, count, cu, length = cuts.iu, cuts.fu, cuts.count, cuts.closed, cuts.length
    cand_seg, cand_slot, cand_dist, cand_c = [], [], [], []
    cid = np.arange(len(iu))
    for direction, slot in ((+1, 0), (-1, 1)):
        dist = np.zeros(len(iu))
        for o in range(reach_segments):
            if direction > 0:
                local = iu - fu + o
            else:
                local = iu - fu - 1 - o
            inside = (local >= 0) & (local < count)
            wraps = cu & (o < count)
            seg = fu + np.mod(local, np.maximum(count, 1))
            ok = (inside | wraps) & (dist < cuts.reach)
            cand_seg.append(seg[ok])
            cand_slot.append(np.full(ok.sum(), slot))
            cand_dist.append(dist[ok])
            cand_c.append(cid[ok])
            dist = dist + np.where(ok, length[seg], np.inf)
    seg = np.concatenate(cand_seg)
    slot = np.concatenate(cand_slot)
    dist = np.concatenate(cand_dist)
    c = np.concatenate(cand_c)
    order = np.lexsort((dist, slot, seg))  # nearest crossing first for each (segment, slot)
    seg, slot, c = seg[order], slot[order], c[order]
    first = np.ones(len(seg), dtype=bool)
    first[1:] = (seg[1:] != seg[:-1]) | (slot[1:] != slot[:-1])
    return seg[first], slot[first], c[first]


@dataclass(frozen=True, eq=False)
class BandLayer:
    """Interlaced bands drawn with one ``BandStyle``."""

    geometry: BandGeometry
    style: BandStyle = field(default_factory=BandStyle)
    needs_msaa = False

    def bounds(self) -> tuple[float, float, float, float] | None:
        """World bounds of the bands (None when empty)."""
        if not self.geometry.count:
            return None
        x0, y0, x1, y1 = self.geometry.strokes.bounds()
        w = self.style.half_width
        return (x0 - w, y0 - w, x1 + w, y1 + w)

    def pad_px(self) -> float:
        """No pixel padding: bands are sized in world units."""
        return 0.0


# --------------------------------------------------------------------------------- faces ---


def triangulate_faces(faces: Faces) -> np.ndarray:
    """Triangles of every face, ``(T, 3) int64`` indices into ``faces.points``.

    A closing point equal to the first is ignored; where earcut cannot triangulate a face (it
    returns fewer than m − 2 triangles) a fan from the first point is used instead.

    >>> sq = Faces.from_list([[[0, 0], [1, 0], [1, 1], [0, 1]]], [0], [0])
    >>> triangulate_faces(sq).shape
    (2, 3)
    """
    try:
        import mapbox_earcut  # imported here: only filled faces need it
    except ImportError as exc:
        raise RenderError("filling faces needs mapbox_earcut: pip install mapbox-earcut") from exc
    tris = []
    ptr, pts = faces.ptr, faces.points
    for g in range(faces.count):
        a, b = int(ptr[g]), int(ptr[g + 1])
        if b - a >= 2 and np.array_equal(pts[a], pts[b - 1]):
            b -= 1
        m = b - a
        if m < 3:
            continue
        idx = mapbox_earcut.triangulate_float64(pts[a:b], np.array([m], dtype=np.uint32))
        idx = np.asarray(idx, dtype=np.int64).reshape(-1, 3)
        if len(idx) < m - 2:
            idx = np.stack([np.zeros(m - 2, np.int64), np.arange(1, m - 1), np.arange(2, m)], 1)
        tris.append(idx + a)
    return np.concatenate(tris) if tris else np.zeros((0, 3), dtype=np.int64)


@dataclass(frozen=True, eq=False)
class FillLayer:
    """Filled faces: ``faces``, their ``triangles`` ((T, 3) from ``triangulate_faces``) and one
    straight-alpha colour per face ``colors (G, 4)``.

    The GPU draws it as a pattern layer of faces (``render.scene.layers.fill_pattern``), which
    triangulates by its own rule (``faces.FaceTriangles``: a fan, earcut where the fan folds);
    ``triangles`` is for callers that want the earcut triangles themselves (areas, exports).
    Both cover each face exactly, so the pixels agree."""

    faces: Faces
    triangles: np.ndarray
    colors: np.ndarray
    needs_msaa = True

    @classmethod
    def from_palette(
        cls,
        faces: Faces,
        pal: Palette | str = "ivory-indigo",
        by: Literal["parity", "kind"] = "parity",
    ) -> FillLayer:
        """Triangulate and colour ``faces`` by parity or kind."""
        colors = face_colors(pal, faces.kind, faces.parity, by)
        return cls(faces, triangulate_faces(faces), colors)

    def bounds(self) -> tuple[float, float, float, float] | None:
        """World bounds of the faces (None when empty)."""
        if len(self.faces.points) == 0:
            return None
        lo, hi = self.faces.points.min(axis=0), self.faces.points.max(axis=0)
        return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))

    def pad_px(self) -> float:
        """No pixel padding."""
        return 0.0
