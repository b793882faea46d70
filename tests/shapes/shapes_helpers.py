"""Regions the shape tests share: a five-pointed star, an L, an annulus, a disk."""

from __future__ import annotations

import numpy as np


def star(points: int = 5, outer: float = 1.0, inner: float = 0.45) -> np.ndarray:
    ang = np.arange(2 * points) * np.pi / points + np.pi / 2
    rad = np.where(np.arange(2 * points) % 2 == 0, outer, inner)
    return np.stack([rad * np.cos(ang), rad * np.sin(ang)], 1)


def circle(r: float, n: int = 96, centre=(0.0, 0.0)) -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.stack([centre[0] + r * np.cos(t), centre[1] + r * np.sin(t)], 1)


L_SHAPE = np.array([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]], float)

#: name → rings (outer, then holes)
SHAPES = {
    "star": [star()],
    "L": [L_SHAPE],
    "annulus": [circle(1.0), circle(0.4)[::-1]],
}
