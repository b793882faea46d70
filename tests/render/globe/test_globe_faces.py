"""The globe's face triangles (render/globe/faces.py): the fold check computed in 3D equals the
plane's check in the tangent charts, and a folded face is re-triangulated."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.params import Params
from freeform.render.globe.faces import SphereFaceTriangles, folded3, tangent_charts
from freeform.render.scene.faces import FaceTriangles
from freeform.sources import Source, load_globe


@pytest.fixture(scope="module")
def faces():
    from freeform.engine.design.sphere import sphere_design

    d = sphere_design(load_globe(Source(complex="sphere", points=80)), Params())
    st = d.structure.strands
    return np.asarray(st.face_ptr), d.geometry.points3[np.asarray(st.face_ids)]


@pytest.mark.parametrize("noise", [0.0, 0.004, 0.02])
def test_the_3d_fold_check_equals_the_charts(faces, noise) -> None:
    ptr, p3 = faces
    rng = np.random.default_rng(7)
    q = p3 + noise * rng.normal(size=p3.shape)  # jostled: some triangles fold
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    tri = FaceTriangles(ptr, tangent_charts(p3, ptr))  # triangulated unjostled
    plane = tri.folded(tangent_charts(q, ptr))
    sphere = folded3(q, tri.ptr, tri.tri, tri.face_of_tri, 1e-9)
    assert np.array_equal(plane, sphere)
    if noise == 0.0:
        assert not sphere.any()
    if noise == 0.02:
        assert sphere.sum() > 5  # the check finds folds (a control on its sign)


def test_a_folded_face_is_retriangulated(faces) -> None:
    ptr, p3 = faces
    tri = SphereFaceTriangles(ptr, p3)
    g = int(np.argmax(np.diff(ptr)))  # the face with most corners
    a, b = ptr[g], ptr[g + 1]
    q = p3.copy()
    # its vertices rotated along the ring: the fan from the old first vertex now folds
    # wherever the face is not convex, and a new triangulation is needed only if it does
    q[a:b] = np.roll(p3[a:b], 2, axis=0)
    before = tri.tri.copy()
    changed = tri.update(q)
    assert not tri.folded(q)[g] or tri.stuck[g]
    assert changed == (not np.array_equal(before, tri.tri))
