"""A small SVG rasteriser for the tests: the subset ``freeform.export.svg`` writes, in numpy.

Supports ``<rect>``, ``<path>`` (M, L, A, Z; filled with the nonzero rule, or stroked when
``fill="none"``), ``<g>`` attribute inheritance and ``#rrggbb`` colours. Coverage is estimated
with ``ss × ss`` samples per pixel; strokes are the set of points within half the width of the
polyline (round joins and caps: within a hair of mitred joins for the angles patterns have).
The image is composited in document order, as SVG renderers do. Independent of the renderer:
it only shares the world → pixel map of a ``View``.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import numpy as np

_NUM = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
_TOK = re.compile(r"[MLAZ]|[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def parse_path(d: str) -> list[tuple[np.ndarray, bool]]:
    """Sub-paths as ``((k, 2) float64 SVG points, closed)``; arcs flattened to 64ths of a turn."""
    toks = _TOK.findall(d)
    subs, cur, closed = [], [], False
    i = 0
    cmd = None
    while i < len(toks):
        t = toks[i]
        if t in "MLAZ":
            cmd = t
            i += 1
            if cmd == "Z":
                subs.append((np.array(cur, float), True))
                cur = []
            continue
        if cmd == "M":
            if cur:
                subs.append((np.array(cur, float), closed))
            cur = [(float(toks[i]), float(toks[i + 1]))]
            i += 2
            cmd = "L"
        elif cmd == "L":
            cur.append((float(toks[i]), float(toks[i + 1])))
            i += 2
        elif cmd == "A":
            r = float(toks[i])
            sweep = int(float(toks[i + 4]))
            end = (float(toks[i + 5]), float(toks[i + 6]))
            cur += _arc(cur[-1], end, r, sweep)
            i += 7
        else:
            raise ValueError(f"unexpected token {t!r}")
    if cur:
        subs.append((np.array(cur, float), False))
    return subs


def _arc(p0, p1, r, sweep) -> list[tuple[float, float]]:
    """Points of the small circular arc from p0 to p1 (SVG sweep flag: 1 = clockwise on screen,
    i.e. increasing angle in SVG's y-down coordinates)."""
    a, b = complex(*p0), complex(*p1)
    m, h = (a + b) / 2, abs(b - a) / 2
    if h < 1e-15:
        return [p1]
    k = np.sqrt(max(r * r - h * h, 0.0))
    u = (b - a) / abs(b - a)
    # centre left or right of the chord (y down: positive angles turn clockwise on screen)
    c = m + (1j * u) * k if sweep == 1 else m - (1j * u) * k
    t0, t1 = np.angle(a - c), np.angle(b - c)
    if sweep == 1 and t1 < t0:
        t1 += 2 * np.pi
    if sweep == 0 and t1 > t0:
        t1 -= 2 * np.pi
    n = max(2, int(abs(t1 - t0) / (2 * np.pi) * 64) + 1)
    ts = np.linspace(t0, t1, n)[1:]
    z = c + r * np.exp(1j * ts)
    return [(float(q.real), float(q.imag)) for q in z]


def _color(text: str) -> np.ndarray:
    text = text.lstrip("#")
    return np.array([int(text[i : i + 2], 16) for i in (0, 2, 4)], float)


def _winding(poly: np.ndarray, px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """Winding number of the closed polygon around sample points (px, py) (same shapes)."""
    w = np.zeros(px.shape, np.int32)
    x0, y0 = poly[:, 0], poly[:, 1]
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    for a, b, c, e in zip(x0, y0, x1, y1, strict=True):
        if b == e:
            continue
        up = (b <= py) & (e > py)
        down = (e <= py) & (b > py)
        side = (c - a) * (py - b) - (px - a) * (e - b)
        w += (up & (side > 0)).astype(np.int32) - (down & (side < 0)).astype(np.int32)
    return w


def _seg_dist(px, py, a, b) -> np.ndarray:
    ab = b - a
    ll = float(ab @ ab)
    t = np.clip(((px - a[0]) * ab[0] + (py - a[1]) * ab[1]) / max(ll, 1e-300), 0.0, 1.0)
    return np.hypot(px - a[0] - t * ab[0], py - a[1] - t * ab[1])


def rasterise(svg: str, view, ss: int = 4) -> np.ndarray:
    """The SVG drawn onto ``view``'s pixel grid (world → array pixels; SVG y = −world y):
    ``(H, W, 3) float64`` colours 0..255 (pixels no element covers stay 0)."""
    root = ET.fromstring(svg)
    H, W = view.height, view.width
    img = np.zeros((H, W, 3))

    def to_px(p: np.ndarray) -> np.ndarray:
        return view.world_to_pixel(np.stack([p[:, 0], -p[:, 1]], 1)) * ss  # sample units

    def box(lo, hi):
        """Sample index box [i0, i1) × [j0, j1) covering the sample-unit box lo..hi."""
        j0, i0 = max(int(np.floor(lo[0])), 0), max(int(np.floor(lo[1])), 0)
        j1, i1 = min(int(np.ceil(hi[0])) + 1, W * ss), min(int(np.ceil(hi[1])) + 1, H * ss)
        if j1 <= j0 or i1 <= i0:
            return None
        px = (np.arange(j0, j1) + 0.5)[None, :]
        py = (np.arange(i0, i1) + 0.5)[:, None]
        px, py = np.broadcast_arrays(px, py)
        return (slice(i0, i1), slice(j0, j1)), px, py

    def composite(mask: np.ndarray, color) -> None:
        a = mask.reshape(H, ss, W, ss).mean(axis=(1, 3))[..., None]
        img[:] = img * (1 - a) + _color(color) * a

    def walk(el, inherited):
        attrs = dict(inherited)
        attrs.update(el.attrib)
        tag = el.tag.split("}")[-1]
        if tag == "rect":
            x, y = float(attrs["x"]), float(attrs["y"])
            w, h = float(attrs["width"]), float(attrs["height"])
            corners = to_px(np.array([[x, y], [x + w, y + h]]))
            lo, hi = corners.min(0), corners.max(0)
            mask = np.zeros((H * ss, W * ss), bool)
            got = box(lo, hi)
            if got is not None:
                sl, px, py = got
                mask[sl] = (px >= lo[0]) & (px < hi[0]) & (py >= lo[1]) & (py < hi[1])
            composite(mask, attrs["fill"])
        elif tag == "path":
            subs = [(to_px(p), c) for p, c in parse_path(attrs["d"])]
            if attrs.get("fill", "black") != "none":
                wind = np.zeros((H * ss, W * ss), np.int32)  # nonzero rule over the path
                for p, _ in subs:
                    got = box(p.min(0), p.max(0))
                    if got is not None:
                        sl, px, py = got
                        wind[sl] += _winding(p, px, py)
                composite(wind != 0, attrs["fill"])
            if attrs.get("stroke", "none") != "none":
                half = 0.5 * float(attrs["stroke-width"]) * view.scale * ss
                mask = np.zeros((H * ss, W * ss), bool)
                for p, closed in subs:
                    pts = np.vstack([p, p[:1]]) if closed else p
                    for k in range(len(pts) - 1):
                        a, b = pts[k], pts[k + 1]
                        got = box(np.minimum(a, b) - half, np.maximum(a, b) + half)
                        if got is not None:
                            sl, px, py = got
                            mask[sl] |= _seg_dist(px, py, a, b) <= half
                composite(mask, attrs["stroke"])
        inherit = {k: v for k, v in attrs.items() if k not in ("d", "x", "y", "width", "height")}
        for child in el:
            walk(child, inherit)

    walk(root, {})
    return img
