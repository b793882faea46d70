"""Complexes from bare points, and complex files with vertices, no faces."""

from __future__ import annotations

import json

import numpy as np
import pytest

from freeform.engine.complex.points import delaunay_complex
from freeform.engine.errors import ComplexError
from freeform.engine.io.encode import read_file


def test_a_grid_of_points_has_no_flat_hull_faces():
    """Collinear points along the hull (a grid's sides) must not leave zero-area faces."""
    g = np.stack(np.meshgrid(np.arange(6.0), np.arange(5.0)), -1).reshape(-1, 2)
    cx = delaunay_complex(g)
    q = cx.vertices[cx.topology.faces]
    e1, e2 = q[:, 1] - q[:, 0], q[:, 2] - q[:, 0]
    area = np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]) / 2
    assert area.sum() == pytest.approx(20.0, rel=1e-2) and area.min() > 1e-6
    assert len(cx.topology.boundary_cycle) == 18  # every point on the grid's sides


def test_a_complex_file_with_vertices_and_no_faces(tmp_path):
    pts = np.random.default_rng(4).random((50, 2))
    p = tmp_path / "c.json"
    p.write_text(json.dumps({"complex": {"vertices": pts.tolist()}}))
    cx, _ = read_file(p)
    assert cx.n_vertices == 50
    # Euler: V - E + F = 1 for a disk, and F = 2V - b - 2 for a triangulated point set
    b = len(cx.topology.boundary_cycle)
    assert len(cx.faces) == 2 * 50 - b - 2


def test_a_complex_file_with_a_repeated_vertex_is_named(tmp_path):
    p = tmp_path / "c.json"
    p.write_text(json.dumps({"complex": {"vertices": [[0, 0], [1, 0], [0, 1], [1, 0]]}}))
    with pytest.raises(ComplexError, match=r"c.json: complex.vertices: point 3 is on top of"):
        read_file(p)
