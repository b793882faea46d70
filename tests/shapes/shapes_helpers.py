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


# ----------------------------------------------------------------------------- the review's shapes
# Regions of the kinds a visual review of region designs used: horns, a notch, a long band, a
# hole, a thin rectangle, a ring, and a cusp (each (rings), outer first).


def crescent() -> list[np.ndarray]:
    """A disk less an offset disk: two horns tapering to points."""
    from shapely.geometry import Point

    c = Point(0, 0).buffer(1, 64).difference(Point(0.45, 0.15).buffer(0.8, 64))
    return [np.asarray(c.exterior.coords)[:-1]]


def heart() -> list[np.ndarray]:
    t = np.linspace(0, 2 * np.pi, 200, endpoint=False)
    x = 16 * np.sin(t) ** 3
    y = 13 * np.cos(t) - 5 * np.cos(2 * t) - 2 * np.cos(3 * t) - np.cos(4 * t)
    return [np.stack([x, y], 1) / 16]


def s_band() -> list[np.ndarray]:
    """A band 0.5 wide along one period of a sine, about 15 times as long as it is wide."""
    from shapely.geometry import LineString

    t = np.linspace(-np.pi, np.pi, 200)
    b = LineString(np.stack([t, np.sin(t)], 1)).buffer(0.25, 16)
    return [np.asarray(b.exterior.coords)[:-1]]


def hexagram_with_hole() -> list[np.ndarray]:
    a = np.arange(12) * np.pi / 6 + np.pi / 2
    r = np.where(np.arange(12) % 2 == 0, 1.0, 1 / np.sqrt(3))
    return [np.stack([r * np.cos(a), r * np.sin(a)], 1), circle(0.25, 128)[::-1]]


def rectangle(ratio: float = 10.0) -> list[np.ndarray]:
    return [np.array([[0, 0], [ratio, 0], [ratio, 1], [0, 1]], float)]


def ring(outer: float = 100.0, inner: float = 75.0) -> list[np.ndarray]:
    return [circle(outer, 200), circle(inner, 200)[::-1]]


def arm() -> list[np.ndarray]:
    """A square with an arm 0.35 wide and 6 long: too thin for a rosette at spacing 0.15."""
    from shapely.geometry import box

    a = box(0, 0, 3, 3).union(box(3, 0, 9, 0.35))
    return [np.asarray(a.exterior.coords)[:-1]]


def teardrop() -> list[np.ndarray]:
    """A drop whose point is a cusp (its corner well under a degree at the outline's step)."""
    t = np.linspace(0, 2 * np.pi, 300, endpoint=False)
    return [np.stack([np.cos(t), np.sin(t) * np.sin(t / 2) ** 3], 1)]


REVIEW = {
    "crescent": crescent,
    "heart": heart,
    "s-band": s_band,
    "hexagram-hole": hexagram_with_hole,
    "rectangle-10-1": rectangle,
    "teardrop": teardrop,
}


def region_file(tmp_path, name: str, rings) -> str:
    """The rings as a region file ``name``.json in ``tmp_path``; its path."""
    import json

    p = tmp_path / f"{name}.json"
    p.write_text(json.dumps({"region": [np.asarray(r).tolist() for r in rings]}))
    return str(p)
