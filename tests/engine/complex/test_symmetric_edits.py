"""Editing a symmetric design: every edit is made in every copy (engine/complex/edits.py)."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.complex import edits
from freeform.engine.complex.symmetry import invariant
from freeform.engine.model import Model
from freeform.sources import Source
from freeform.sources.load import load_any

from helpers import symmetry_mismatch


@pytest.fixture(scope="module")
def record():
    cx, _ = load_any(Source(symmetry="d6", points=200))
    return edits.from_complex(cx)


def _exact(e: edits.Edited) -> None:
    cx = edits.to_complex(e)
    assert invariant(cx.faces, cx.symmetry.perms).all()
    assert symmetry_mismatch(Model(cx)) <= 1e-9


def _images(xy, n: int, centre=(0.5, 0.5)) -> np.ndarray:
    """The d_n images of a point about ``centre`` (mirror along +x), written out here."""
    w = complex(xy[0] - centre[0], xy[1] - centre[1])
    z = [np.exp(2j * np.pi * k / n) * v for v in (w, np.conj(w)) for k in range(n)]
    return np.array([[q.real + centre[0], q.imag + centre[1]] for q in z])


def test_a_point_added_is_added_in_every_copy(record):
    xy = (0.72, 0.57)
    e = edits.add_point(record, xy)
    assert e.n == record.n + 12
    new = e.points[record.n :]
    want = _images(xy, 6)
    d = np.linalg.norm(new[:, None] - want[None], axis=2).min(axis=1)
    assert d.max() < 1e-12
    _exact(e)


def test_a_point_beside_a_mirror_goes_onto_it(record):
    e = edits.add_point(record, (0.8, 0.5 + 0.002))
    assert e.n == record.n + 6  # on the mirror: its own reflection
    assert abs(e.points[record.n :][np.argmax(e.points[record.n :, 0]), 1] - 0.5) < 1e-12
    _exact(e)


def test_a_point_removed_is_removed_in_every_copy(record):
    added = edits.add_point(record, (0.72, 0.57))
    e = edits.delete_point(added, added.n - 1)
    assert e.n == record.n
    assert np.allclose(np.sort(e.points, axis=0), np.sort(record.points, axis=0))
    _exact(e)


def test_a_point_moved_moves_every_copy(record):
    v = int(np.argmax(np.linalg.norm(record.points - [0.62, 0.55], axis=1) < 0.05))
    target = record.points[v] + [0.004, 0.003]
    e = edits.move_point(record, v, target)
    orbit = np.unique(record.symmetry.perms[:, v])
    assert len(orbit) in (6, 12)
    moved = np.flatnonzero(np.linalg.norm(e.points - record.points, axis=1) > 1e-12)
    assert set(moved) <= set(orbit.tolist())
    _exact(e)


def test_marks_and_the_keep_mask_follow_the_orbit(record):
    v = 40
    orbit = np.unique(record.symmetry.perms[:, v])
    e = edits.set_kept(record, v, False)
    assert np.array_equal(np.flatnonzero(~e.keep), orbit)
    t = edits.tune(record, v, {"tau": 0.7})
    assert sorted(t.tuning.entries()) == orbit.tolist()


def test_the_centre_stays(record):
    c = record.symmetry.centre_vertex
    with pytest.raises(edits.EditError, match="is the centre of d6"):
        edits.delete_point(record, c)
    with pytest.raises(edits.EditError, match="on the centre of d6"):
        edits.add_point(record, (0.5, 0.5001))
