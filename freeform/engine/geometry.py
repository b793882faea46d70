"""The small geometric primitives every stage shares, written once.

Planar points are complex numbers (x + iy) wherever a stage computes with them, and (..., 2)
arrays where they come from or go to a file or a triangulator; points on the sphere are unit
vectors (..., 3). All functions are elementwise over numpy arrays (and work on Python scalars),
and none hides a degenerate case: a zero vector has no direction (``unit`` gives nan, as the
division it is), collinear points have no orientation (``ccw`` gives 0). Callers decide.

Planar, complex numbers: :func:`cross`, :func:`dot`, :func:`ccw`, :func:`unit`.
Planar, (..., 2) arrays: :func:`cross2`, :func:`area2`.
Spherical, (..., 3) arrays: :func:`dot3`, :func:`cross3`, :func:`unit3`, :func:`arc`,
:func:`tangent_toward`.
"""

from __future__ import annotations

import numpy as np

# ----------------------------------------------------------------------------- plane, complex


def cross(a, b):
    """z of the cross product of a and b taken as plane vectors: |a||b| sin(angle from a to b)
    (> 0: b is to the left of a; 0: parallel).

    >>> float(cross(1 + 0j, 1j)), float(cross(1j, 1 + 0j)), float(cross(2 + 2j, 1 + 1j))
    (1.0, -1.0, 0.0)
    """
    return (np.conj(a) * b).imag


def dot(a, b):
    """Dot product of a and b taken as plane vectors: |a||b| cos(angle between them).

    >>> float(dot(3 + 4j, 1 + 0j)), float(dot(1 + 0j, 1j))
    (3.0, 0.0)
    """
    return (np.conj(a) * b).real


def ccw(p, q, s):
    """Twice the signed area of the triangle (p, q, s): > 0 counter-clockwise, < 0 clockwise,
    0 for collinear (or coincident) points.

    >>> float(ccw(0j, 1 + 0j, 1j)), float(ccw(0j, 1j, 1 + 0j)), float(ccw(0j, 1 + 1j, 2 + 2j))
    (1.0, -1.0, 0.0)
    """
    return cross(q - p, s - p)


def unit(z):
    """z / |z|: the direction of a plane vector. A zero vector has none: nan (numpy warns).

    >>> complex(unit(3 + 4j))
    (0.6+0.8j)
    >>> with np.errstate(invalid="ignore"):
    ...     unit(np.array([0j, -2 + 0j]))
    array([nan+nanj, -1. +0.j])
    """
    return z / np.abs(z)


def unit_and_length(z, zero=1.0 + 0j):
    """``(z / |z|, |z|)`` for plane vectors; a zero vector's direction is ``zero`` (no nan),
    for drawing code that must give every piece some direction.

    >>> u, n = unit_and_length(np.array([3 + 4j, 0j]))
    >>> u, n
    (array([0.6+0.8j, 1. +0.j ]), array([5., 0.]))
    """
    length = np.abs(z)
    return np.where(length > 0, z / np.where(length > 0, length, 1.0), zero), length


def direction(z: complex, zero: complex = 1.0 + 0j) -> complex:
    """``z / |z|`` for one plane vector (plain Python, for per-point loops); ``zero`` for a zero
    vector.

    >>> direction(3 + 4j), direction(0j)
    ((0.6+0.8j), (1+0j))
    """
    a = abs(z)
    return z / a if a > 0 else zero


# ----------------------------------------------------------------------------- plane, arrays


def cross2(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """z of the cross product of (..., 2) vectors (0 for parallel ones).

    >>> cross2(np.array([[1.0, 0.0], [2.0, 2.0]]), np.array([[0.0, 1.0], [1.0, 1.0]]))
    array([1., 0.])
    """
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def unit2_and_length(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors of ``v`` (n, 2) and their lengths (n,); a zero vector maps to (1, 0).

    >>> unit2_and_length(np.array([[0.0, 2.0], [0.0, 0.0]]))
    (array([[0., 1.],
           [1., 0.]]), array([2., 0.]))
    """
    length = np.hypot(v[:, 0], v[:, 1])
    safe = np.where(length > 0.0, length, 1.0)
    u = v / safe[:, None]
    u[length == 0.0] = (1.0, 0.0)
    return u, length


def area2(tri: np.ndarray) -> np.ndarray:
    """Twice the signed area of triangles given by their corners, tri (..., 3, 2): > 0 for
    counter-clockwise corners, 0 for degenerate (collinear) ones.

    >>> area2(np.array([[[0, 0], [1, 0], [0, 1]], [[0, 0], [1, 1], [2, 2]]], float))
    array([1., 0.])
    """
    return cross2(tri[..., 1, :] - tri[..., 0, :], tri[..., 2, :] - tri[..., 0, :])


# ----------------------------------------------------------------------------- sphere


def dot3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise dot products of (..., 3) arrays (einsum: no (N, 3) temporary).

    >>> dot3(np.array([[1.0, 2.0, 3.0]]), np.array([[1.0, 0.0, -1.0]]))
    array([-2.])
    """
    return np.einsum("...i,...i->...", a, b)


def cross3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross products of (..., 3) arrays, column by column (np.cross moves axes and
    broadcasts: twice the time on the per-frame path). Zero for parallel vectors.

    >>> cross3(np.array([[1.0, 0, 0], [1.0, 1, 1]]), np.array([[0, 1.0, 0], [2.0, 2, 2]]))
    array([[0., 0., 1.],
           [0., 0., 0.]])
    """
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    np.subtract(a1 * b2, a2 * b1, out=out[..., 0])
    np.subtract(a2 * b0, a0 * b2, out=out[..., 1])
    np.subtract(a0 * b1, a1 * b0, out=out[..., 2])
    return out


def unit3(v: np.ndarray) -> np.ndarray:
    """Rows of ``v`` (..., 3) scaled to length 1; a zero row gives nan (numpy warns).

    >>> with np.errstate(invalid="ignore"):
    ...     unit3(np.array([[0.0, 3.0, 4.0], [0.0, 0.0, 0.0]]))
    array([[0. , 0.6, 0.8],
           [nan, nan, nan]])
    """
    return v / np.sqrt(dot3(v, v))[..., None]


def arc(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angles (radians) between unit vectors (..., 3), row by row: atan2(|a×b|, a·b), accurate
    for small angles where arccos(a·b) is not; 0 for equal rows, π for antipodal ones.

    >>> arc(np.array([[1.0, 0, 0], [1.0, 0, 0], [0, 0, 1.0]]),
    ...     np.array([[1.0, 0, 0], [-1.0, 0, 0], [0, 1.0, 0]])) / np.pi
    array([0. , 1. , 0.5])
    """
    n = cross3(a, b)
    return np.arctan2(np.sqrt(dot3(n, n)), dot3(a, b))


def tangent_toward(c: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Unit tangent at c (unit, (..., 3)) of the geodesic from c toward p (..., 3); nan where p
    is ±c (every direction, or none, leads there).

    >>> tangent_toward(np.array([0.0, 0, 1]), np.array([1.0, 0, 1]))
    array([1., 0., 0.])
    """
    return unit3(p - dot3(p, c)[..., None] * c)
