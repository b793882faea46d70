"""The globe's view: how the unit sphere is seen (no GL; the shaders do the same in globe.glsl).

A ``GlobeView`` is a rotation (world → view: x right, y up, z toward the eye), the eye's
distance in sphere radii (perspective; ``math.inf``: orthographic, the SVG's projection) and
the silhouette's radius and centre in pixels. Turning the globe, zooming or moving the eye
changes only these numbers: on the GPU they are uniforms (``render/globe/draw.py``).

Perspective: a point p of the unit sphere, q = R p, projects to c + f · q.xy / (D − q.z). The
horizon (the points whose tangent plane holds the eye) is q.z = 1/D, a circle of radius
sqrt(1 − 1/D²) whose image has radius f / sqrt(D² − 1); ``focal_px`` = R_px · sqrt(D² − 1)
makes it ``radius_px``. Orthographic: c + R_px · q.xy, horizon q.z = 0.

``view_rotation(lon, lat)`` turns the point at longitude ``lon``, latitude ``lat`` (degrees at
the edges, radians here) to the centre of the image with the north pole (+z) up.

>>> v = GlobeView.looking_at((200, 100), 0.0, 0.0)
>>> v.project(np.array([[1.0, 0.0, 0.0]]))[0].round(6).tolist()   # the centre of the image
[[100.0, 50.0]]
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

#: eye distance of the viewer's and the PNG's perspective, in sphere radii
DEFAULT_DISTANCE = 4.0
#: part of the image's smaller half-side the globe's silhouette fills at zoom 1
GLOBE_FILL = 0.92


def view_rotation(lon: float, lat: float) -> np.ndarray:
    """(3, 3) world → view rotation putting (lon, lat) (radians) at the centre, north up."""
    cl, sl, cb, sb = math.cos(lon), math.sin(lon), math.cos(lat), math.sin(lat)
    z = np.array([cb * cl, cb * sl, sb])  # toward the eye
    x = np.array([-sl, cl, 0.0])  # east
    y = np.cross(z, x)  # north
    return np.stack([x, y, z])


def axis_rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """(3, 3) rotation by ``angle`` (radians, right-handed) about the unit vector ``axis``
    (Rodrigues' formula)."""
    a = np.asarray(axis, dtype=np.float64)
    a = a / np.linalg.norm(a)
    k = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


@dataclass(frozen=True, eq=False)
class GlobeView:
    """How the globe is seen in an image of ``size = (W, H)`` pixels.

    rotation : (3, 3) float64 world → view
    distance : eye distance from the centre in sphere radii (> 1), ``math.inf``: orthographic
    radius_px : radius of the silhouette in pixels
    center_px : (x, y) GL pixel (y up from the bottom edge) of the globe's centre
    """

    size: tuple[int, int]
    rotation: np.ndarray = field(default_factory=lambda: np.eye(3))
    distance: float = DEFAULT_DISTANCE
    radius_px: float = 100.0
    center_px: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        if not (self.distance > 1.0):
            raise ValueError(f"the eye must be outside the globe (distance {self.distance})")

    @classmethod
    def looking_at(
        cls,
        size: tuple[int, int],
        lon_deg: float,
        lat_deg: float,
        distance: float = DEFAULT_DISTANCE,
        zoom: float = 1.0,
    ) -> GlobeView:
        """The globe centred in the image, (lon, lat) in degrees facing the eye, north up."""
        w, h = int(size[0]), int(size[1])
        rot = view_rotation(math.radians(lon_deg), math.radians(lat_deg))
        return cls((w, h), rot, distance, GLOBE_FILL * zoom * 0.5 * min(w, h), (0.5 * w, 0.5 * h))

    @property
    def orthographic(self) -> bool:
        return math.isinf(self.distance)

    @property
    def focal_px(self) -> float:
        """The focal length making the silhouette ``radius_px`` (see the module docstring)."""
        if self.orthographic:
            return self.radius_px
        return self.radius_px * math.sqrt(self.distance**2 - 1.0)

    @property
    def eye(self) -> float:
        """The eye distance as globe.glsl takes it (0: orthographic)."""
        return 0.0 if self.orthographic else float(self.distance)

    def turned(self, rotation: np.ndarray) -> GlobeView:
        """The view after turning the globe by ``rotation`` (applied in view coordinates)."""
        return replace(self, rotation=np.asarray(rotation) @ self.rotation)

    def with_size(self, size: tuple[int, int]) -> GlobeView:
        """The same view in an image of another size (the globe keeps its share of it)."""
        w, h = int(size[0]), int(size[1])
        k = min(w, h) / max(min(self.size), 1)
        return replace(
            self, size=(w, h), radius_px=self.radius_px * k, center_px=(0.5 * w, 0.5 * h)
        )

    def facing(self, points3: np.ndarray) -> np.ndarray:
        """``(N,)`` facing values of unit vectors ``(N, 3)``: > 0 on the visible hemisphere, 0
        on the horizon (globe.glsl's ``globe_facing``). Affine in the point, so linear along a
        chord and across a flat triangle."""
        qz = np.asarray(points3, dtype=np.float64).reshape(-1, 3) @ self.rotation[2]
        return qz if self.orthographic else qz - 1.0 / self.distance

    def project(self, points3: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """GL pixels ``(N, 2)`` (y up) and facing values ``(N,)`` of unit vectors ``(N, 3)``
        (facing > 0: the visible hemisphere; globe.glsl computes the same)."""
        q = np.asarray(points3, dtype=np.float64).reshape(-1, 3) @ self.rotation.T
        if self.orthographic:
            s = np.full(len(q), self.focal_px)
        else:
            s = self.focal_px / (self.distance - q[:, 2])
        return np.asarray(self.center_px) + s[:, None] * q[:, :2], self.facing(points3)

    def image_px(self, points3: np.ndarray) -> np.ndarray:
        """Image pixels ``(N, 2)`` (x right, y DOWN from the top edge: SVG and arrays)."""
        px, _ = self.project(points3)
        return np.stack([px[:, 0], self.size[1] - px[:, 1]], axis=1)


def parse_view(text: str) -> tuple[float, float]:
    """'LON,LAT' in degrees → (lon, lat); raises ValueError naming the problem."""
    try:
        lon, lat = (float(v) for v in text.split(","))
    except ValueError:
        raise ValueError(f"expected LON,LAT in degrees such as 30,20 (got {text!r})") from None
    if not (math.isfinite(lon) and math.isfinite(lat)):
        raise ValueError(f"LON and LAT must be finite numbers of degrees (got {text!r})")
    if not -90.0 <= lat <= 90.0:
        raise ValueError(f"the latitude must be between -90 and 90 degrees (got {text!r})")
    return (lon + 180.0) % 360.0 - 180.0, lat  # the same meridian, in [-180, 180)


def stereographic_lift(z: np.ndarray) -> np.ndarray:
    """Unit vectors ``(N, 3)`` of plane points ``z (N,) complex``, by inverse stereographic
    projection from the north pole: (2x, 2y, |z|² − 1) / (|z|² + 1). The unit disk goes to the
    southern hemisphere, conformally (circles stay circles)."""
    z = np.asarray(z, dtype=np.complex128).reshape(-1)
    r2 = (z * z.conj()).real
    return np.stack([2 * z.real, 2 * z.imag, r2 - 1.0], axis=1) / (r2 + 1.0)[:, None]


__all__ = [
    "DEFAULT_DISTANCE",
    "GlobeView",
    "axis_rotation",
    "parse_view",
    "stereographic_lift",
    "view_rotation",
]
