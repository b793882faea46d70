"""The faces' triangulation that follows the points (render.scene.faces.FaceTriangles): folds
are found, and the faces that fold are filled again exactly, with no triangle folded."""

import numpy as np

from freeform.render.scene.faces import FaceTriangles


def _star(n: int, inner: float, turn: float = 0.0) -> np.ndarray:
    """A star of n points: 2n vertices counter-clockwise, tips on the unit circle, the reflex
    corners at radius ``inner``, the whole turned by ``turn``."""
    k = np.arange(2 * n)
    r = np.where(k % 2 == 0, 1.0, inner)
    return r * np.exp(1j * (np.pi * k / n + turn))


def _shoelace(z: np.ndarray) -> float:
    return 0.5 * float(np.sum((np.conj(z) * np.roll(z, -1)).imag))


def _areas(tri: FaceTriangles, z: np.ndarray) -> np.ndarray:
    a, b, c = (z[tri.tri[:, i]] for i in range(3))
    return 0.5 * ((np.conj(b - a) * (c - a)).imag)


def test_a_convex_face_does_not_fold_and_a_bent_fan_does():
    square = np.array([0, 1, 1 + 1j, 1j], np.complex128)
    t = FaceTriangles(np.array([0, 4]), square)
    assert not t.folded(square).any()
    assert not t.folded(square.astype(np.complex64)).any()
    dart = np.array([0, 1, 0.2 + 0.2j, 1j], np.complex128)  # reflex at 2: the fan from 0 folds
    t.tri[:] = [[0, 1, 3], [1, 2, 3]]  # a diagonal outside the face
    assert t.folded(dart).all()


def test_a_star_that_folds_is_filled_again_without_folds():
    # the fan from a tip of a thin star folds (its first vertex sees only its neighbours);
    # the update finds it and fills the face again: every triangle counter-clockwise, their
    # areas summing to the star's
    z0 = _star(5, 0.7)
    t = FaceTriangles(np.array([0, 10, 20]), np.concatenate([z0, z0 + 3]))
    thin = np.concatenate([_star(5, 0.3), z0 + 3])  # the second face stays as it was
    assert t.folded(thin)[0]
    assert t.update(thin)
    areas = _areas(t, thin)
    assert (areas[t.face_of_tri == 0] >= -1e-12).all()
    assert np.isclose(areas[t.face_of_tri == 0].sum(), _shoelace(thin[:10]), rtol=1e-12)
    assert not (t.folded(thin) & ~t.stuck).any()
