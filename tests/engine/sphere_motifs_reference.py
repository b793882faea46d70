"""The sphere's filler midpoints and apexes from the geometry alone, on the sphere itself, for
checking the compiled filler pass (``engine.pattern.sphere.kernels``, which works in each
filler's gnomonic chart; tests/engine/pattern/test_sphere_kernels.py).

Nothing here uses a chart or the engine's apex pass. For a filler edge from corner a to corner
b (unit vectors, the filler counter-clockwise seen from outside):

- its midpoint is the geodesic midpoint m = (a + b) / |a + b|;
- the edge runs through m toward b along t, b's component in m's tangent plane, normalised;
- its two rays leave m along great circles (paper §4.4, on the sphere): the one toward b along
  t turned by θ toward the filler's inside (a rotation by θ about the axis m, by
  ``scipy.spatial.transform.Rotation``), the one toward a along −t turned by θ the other way;
  across a star edge instead, each continues the star's segment x → m through m (the tangent at
  m of the great circle through x and m, pointing away from x);
- the apex at corner b is where the ray toward b of this edge meets the ray toward b of the
  next edge (its ray toward its start): the great circle through m along d has the normal
  m × d, two great circles meet at ±(n₁ × n₂) / |n₁ × n₂|, and the apex is the one of the two
  ahead of both rays (p · d > 0 along each: the half circle a ray runs along). Where neither
  is ahead of both, the rays do not meet.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation


def _normalise(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _rotate(v: np.ndarray, axis: np.ndarray, angle: float) -> np.ndarray:
    """Each row of v (n, 3) turned by ``angle`` about its unit ``axis`` row (right hand)."""
    return Rotation.from_rotvec(axis * angle).apply(v)


def _tangent(m: np.ndarray, toward: np.ndarray) -> np.ndarray:
    """The unit direction at m (n, 3) of the great circle from m toward ``toward`` (n, 3)."""
    return _normalise(toward - np.einsum("ij,ij->i", toward, m)[:, None] * m)


def filler_rays(a, b, theta: float, star=None):
    """Midpoints m (n, 3) of the edges a → b (n, 3) and their rays' unit directions
    ``(toward_b, toward_a)`` (n, 3) each. ``star``: (rows, x_toward_b, x_toward_a), edges
    shared with a star and the star points whose segments their rays continue."""
    m = _normalise(a + b)
    t = _tangent(m, b)
    toward_b = _rotate(t, m, theta)
    toward_a = _rotate(-t, m, -theta)
    if star is not None:
        rows, xb, xa = star
        toward_b[rows] = -_tangent(m[rows], xb)
        toward_a[rows] = -_tangent(m[rows], xa)
    return m, toward_b, toward_a


def ray_meeting(m1, d1, m2, d2) -> tuple[np.ndarray, np.ndarray]:
    """Where the ray from m1 along d1 meets the ray from m2 along d2 (all (n, 3)), on the
    sphere: (points (n, 3), met (n,) bool; points are nan where the rays do not meet)."""
    p = _normalise(np.cross(np.cross(m1, d1), np.cross(m2, d2)))
    ahead = np.einsum("ij,ij->i", p, d1)
    p = p * np.sign(ahead)[:, None]
    met = (np.abs(ahead) > 0) & (np.einsum("ij,ij->i", p, d2) > 0)
    return np.where(met[:, None], p, np.nan), met


def filler_points(a, b, nxt, theta: float, star=None):
    """Midpoints (n, 3) of the filler edges a → b (n, 3), the apex (n, 3) at each edge's end
    b (nan where its rays do not meet) and whether they met (n,) bool. ``nxt`` (n,): the next
    edge of each edge's filler; ``star`` as in :func:`filler_rays`."""
    m, toward_b, toward_a = filler_rays(a, b, theta, star)
    apex, met = ray_meeting(m, toward_b, m[nxt], toward_a[nxt])
    return m, apex, met


def _on_arc(p, q, x) -> np.ndarray:
    """Whether x lies strictly inside the short arc p → q (all (..., 3))."""
    n = np.cross(p, q)
    return (np.einsum("...i,...i", np.cross(p, x), n) > 0) & (
        np.einsum("...i,...i", np.cross(x, q), n) > 0
    )


def arcs_cross(p, q, r, s) -> np.ndarray:
    """Whether the short arcs p → q and r → s (all (..., 3)) cross: one of the two points
    where their great circles meet lies inside both."""
    x = _normalise(np.cross(np.cross(p, q), np.cross(r, s)))
    return (_on_arc(p, q, x) & _on_arc(r, s, x)) | (_on_arc(p, q, -x) & _on_arc(r, s, -x))


def motif_crosses_itself(m: np.ndarray, apex: np.ndarray) -> np.ndarray:
    """Whether the motif m_0 p_0 m_1 p_1 ... of each filler crosses itself: any two of its 2n
    geodesic segments (m_k → p_k, and m_(k+1) → p_k) that share no end cross.

    m, apex: (F, n, 3) each filler's midpoints and apexes, in order. Returns (F,) bool."""
    n = m.shape[1]
    k = np.arange(n)
    start = np.concatenate([m, m[:, (k + 1) % n]], axis=1)  # (F, 2n, 3)
    end = np.concatenate([apex, apex], axis=1)
    i, j = np.triu_indices(2 * n, 1)
    # segment k and n + k share apex k; segment k and n + k − 1 share midpoint k
    ki = i % n
    share = ((i < n) & (j == n + ki)) | ((i < n) & (j == n + (ki - 1) % n))
    i, j = i[~share], j[~share]
    return arcs_cross(start[:, i], end[:, i], start[:, j], end[:, j]).any(axis=1)
