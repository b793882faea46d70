"""The world → pixel transform, and the tiles a large image is cut into.

Two pixel conventions appear, and every function says which one it uses:

- *array pixels* ``(u, v)``: u to the right from the image's left edge, v **down** from its top
  edge; pixel ``image[i, j]`` of the returned ``(H, W, 4)`` array covers ``j <= u < j + 1``,
  ``i <= v < i + 1`` (its centre is ``(j + 0.5, i + 0.5)``).
- *GL pixels* ``(X, Y)``: the same X = u, but Y **up** from the image's bottom edge (Y = H − v),
  the orientation of world coordinates and of ``gl_FragCoord``. The shaders work in GL pixels of the
  *full* image, so a tile sees exactly the numbers the untiled render sees.

World coordinates have y up. The map is a uniform scale plus a translation (aspect is kept):
``X = s (x − cx) + W / 2``, ``Y = s (y − cy) + H / 2``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Tile:
    """A rectangle of the full image in array pixels: columns x0 … x0+w−1, rows y0 … y0+h−1."""

    x0: int
    y0: int
    w: int
    h: int


@dataclass(frozen=True)
class View:
    """World → pixel map for a ``width × height`` image.

    ``scale`` is pixels per world unit; ``center`` is the world point at the image centre.
    """

    width: int
    height: int
    scale: float
    center: tuple[float, float]

    def __post_init__(self) -> None:
        if self.width < 1 or self.height < 1:
            raise ValueError(f"image size must be at least 1×1, got {self.width}×{self.height}")
        if not (math.isfinite(self.scale) and self.scale > 0):
            raise ValueError(f"view scale must be finite and positive, got {self.scale}")

    @property
    def size(self) -> tuple[int, int]:
        """``(width, height)`` in pixels."""
        return (self.width, self.height)

    def world_to_gl(self, points: np.ndarray) -> np.ndarray:
        """World ``(n, 2) float64`` → GL pixels ``(n, 2) float64`` (Y up from the bottom edge)."""
        p = np.asarray(points, dtype=np.float64)
        cx, cy = self.center
        return np.stack(
            [
                self.scale * (p[..., 0] - cx) + 0.5 * self.width,
                self.scale * (p[..., 1] - cy) + 0.5 * self.height,
            ],
            axis=-1,
        )

    def world_to_pixel(self, points: np.ndarray) -> np.ndarray:
        """World ``(n, 2) float64`` → array pixels ``(n, 2) float64`` (u right, v down).

        >>> v = View(100, 50, 10.0, (0.0, 0.0))
        >>> v.world_to_pixel([[0.0, 0.0], [1.0, 1.0]]).tolist()
        [[50.0, 25.0], [60.0, 15.0]]
        """
        q = self.world_to_gl(points)
        return np.stack([q[..., 0], self.height - q[..., 1]], axis=-1)

    def pixel_to_world(self, pixels: np.ndarray) -> np.ndarray:
        """Array pixels ``(n, 2)`` → world ``(n, 2) float64``; the inverse of ``world_to_pixel``."""
        q = np.asarray(pixels, dtype=np.float64)
        cx, cy = self.center
        return np.stack(
            [
                (q[..., 0] - 0.5 * self.width) / self.scale + cx,
                (0.5 * self.height - q[..., 1]) / self.scale + cy,
            ],
            axis=-1,
        )

    def anchor_offset(self, anchor: tuple[float, float]) -> tuple[float, float]:
        """GL-pixel position of the world point ``anchor`` (float64).

        GPU buffers hold world points minus an anchor (so float32 keeps its precision far from
        the origin); a shader then needs only ``X = scale · p + anchor_offset``.
        """
        q = self.world_to_gl(np.array([anchor], dtype=np.float64))[0]
        return (float(q[0]), float(q[1]))

    def tiles(self, tile_size: int | tuple[int, int]) -> list[Tile]:
        """Cut the image into tiles of at most ``tile_size`` pixels, row-major from the top-left.

        >>> [(t.x0, t.y0, t.w, t.h) for t in View(5, 3, 1.0, (0, 0)).tiles(2)]
        [(0, 0, 2, 2), (2, 0, 2, 2), (4, 0, 1, 2), (0, 2, 2, 1), (2, 2, 2, 1), (4, 2, 1, 1)]
        """
        tw, th = (tile_size, tile_size) if isinstance(tile_size, int) else tile_size
        if tw < 1 or th < 1:
            raise ValueError(f"tile size must be positive, got {tile_size}")
        return [
            Tile(x0, y0, min(tw, self.width - x0), min(th, self.height - y0))
            for y0 in range(0, self.height, th)
            for x0 in range(0, self.width, tw)
        ]

    def gl_origin(self, tile: Tile) -> tuple[int, int]:
        """Bottom-left corner of ``tile`` in GL pixels of the full image (integers)."""
        return (tile.x0, self.height - tile.y0 - tile.h)


def fit_view(
    bounds: tuple[float, float, float, float] | np.ndarray,
    size: tuple[int, int],
    margin: float = 0.05,
    pad_px: float = 0.0,
) -> View:
    """The view that fits the world rectangle ``bounds`` into a ``size = (W, H)`` image.

    ``bounds`` is ``(xmin, ymin, xmax, ymax)`` in world units. ``margin`` is a fraction of the
    smaller image side left empty on every side (0 ≤ margin < 0.5), and ``pad_px`` further pixels
    (e.g. half a line width given in pixels); aspect is kept and the rectangle is centred. A
    rectangle of zero width *and* height (to 1e-12 relative) gets one pixel per world unit.

    >>> v = fit_view((0, 0, 2, 1), (200, 200), margin=0.0)
    >>> v.scale, v.center
    (100.0, (1.0, 0.5))
    """
    xmin, ymin, xmax, ymax = (float(b) for b in bounds)
    if not all(math.isfinite(b) for b in (xmin, ymin, xmax, ymax)):
        raise ValueError(f"bounds must be finite, got {bounds!r}")
    if xmax < xmin or ymax < ymin:
        raise ValueError(f"bounds must be (xmin, ymin, xmax, ymax) with min <= max, got {bounds!r}")
    if not 0.0 <= margin < 0.5:
        raise ValueError(f"margin must be in [0, 0.5), got {margin}")
    w, h = (int(s) for s in size)
    pad = margin * min(w, h) + max(float(pad_px), 0.0)
    avail_w, avail_h = w - 2.0 * pad, h - 2.0 * pad
    ww, wh = xmax - xmin, ymax - ymin
    tiny = 1e-12 * max(1.0, abs(xmin), abs(xmax), abs(ymin), abs(ymax))  # below: a point
    candidates = [a / e for a, e in ((avail_w, ww), (avail_h, wh)) if e > tiny and a > 0.0]
    scale = min(candidates) if candidates else 1.0
    return View(w, h, scale, (0.5 * (xmin + xmax), 0.5 * (ymin + ymax)))
