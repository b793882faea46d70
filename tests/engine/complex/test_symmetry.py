"""Rosette groups and the symmetric triangulation (engine/complex/symmetry.py)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import Delaunay

from freeform.engine.complex.symmetry import (
    Group,
    invariant,
    make_symmetry,
    parse_group,
    symmetric_faces,
)
from freeform.engine.errors import ComplexError, ParameterError


def _matrix(group: Group, g: int) -> np.ndarray:
    """The element as a 2×2 matrix, written out independently of Group.act."""
    a = 2 * np.pi * (g % group.n) / group.n
    rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    return rot @ np.diag([1.0, -1.0]) if g >= group.n else rot


@pytest.mark.parametrize("text", ["c2", "d5", "c24", "D12"])
def test_the_elements_form_the_group(text):
    group = parse_group(text)
    w = np.array([0.3 + 0.2j, -0.7 + 0.1j])
    images = {tuple(np.round(group.act(g, w), 12)) for g in range(group.size)}
    assert len(images) == group.size == group.n * (2 if group.kind == "d" else 1)
    xy = np.stack([w.real, w.imag])
    for g in range(group.size):
        m = _matrix(group, g) @ xy
        assert np.allclose(group.act(g, w), m[0] + 1j * m[1], atol=1e-14)
        back = group.act(group.inverse(g), group.act(g, w))
        assert np.allclose(back, w, atol=1e-14)


@pytest.mark.parametrize("text", ["e4", "d1", "c25", "d", "8"])
def test_a_group_out_of_range_is_refused(text):
    with pytest.raises(ParameterError, match="--symmetry: expected cN or dN with N from 2 to 24"):
        parse_group(text)


def _area(q: np.ndarray) -> float:
    """The total area of triangles (F, 3, 2)."""
    u, v = q[:, 1] - q[:, 0], q[:, 2] - q[:, 0]
    return float(np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]).sum() / 2)


def _orbit_points(group: Group, seeds: np.ndarray) -> np.ndarray:
    w = np.concatenate([[0j], *[group.act(g, seeds) for g in range(group.size)]])
    return np.stack([w.real, w.imag], 1)


def test_the_permutations_compose_as_the_group():
    group = parse_group("d6")
    rng = np.random.default_rng(3)
    seeds = rng.random(20) * np.exp(1j * rng.random(20) * np.pi / 6) + 0.2
    pts = _orbit_points(group, seeds)
    sym = make_symmetry(pts, group, (0.0, 0.0), 0.0)
    for g in range(group.size):
        gp = pts @ _matrix(group, g).T
        assert np.allclose(pts[sym.perms[g]], gp, atol=1e-12)
    assert sym.centre_vertex == 0


def test_points_without_the_symmetry_are_refused():
    pts = np.array([[0, 0], [1, 0], [0, 1], [-1, 0], [0, -1.01]], float)
    with pytest.raises(ComplexError, match="does not have c4 symmetry: the image of vertex"):
        make_symmetry(pts, parse_group("c4"), (0, 0), 0.0, "p.json")


@pytest.mark.parametrize("text", ["d4", "c6", "d8"])
def test_co_circular_ties_are_split_alike_in_every_copy(text):
    """A square grid symmetric about its centre is all ties: Delaunay splits its cells
    anyhow; the fixed triangulation is invariant and still covers the same area."""
    group = parse_group(text)
    if group.n == 4:
        x = np.arange(-3, 4, dtype=float)
        pts = np.stack(np.meshgrid(x, x), -1).reshape(-1, 2)
    else:  # rings of points at equal angles: every quad between two rings is a tie
        k = np.arange(group.n * 2)
        w = np.concatenate([[0j], *[r * np.exp(1j * np.pi * k / group.n) for r in (1, 2, 3)]])
        pts = np.stack([w.real, w.imag], 1)
    sym = make_symmetry(pts, group, (0.0, 0.0), 0.0)
    faces = Delaunay(pts).simplices.astype(np.int64)
    assert not invariant(faces, sym.perms).all()  # qhull split some ties one way
    p2, f2, perms = symmetric_faces(pts, faces, sym)
    assert invariant(f2, perms).all()
    assert _area(p2[f2]) == pytest.approx(_area(pts[faces]), rel=1e-12)
    for g in range(group.size):  # the new vertices' permutation is the group's too
        assert np.allclose(p2[perms[g]], p2 @ _matrix(group, g).T, atol=1e-12)
