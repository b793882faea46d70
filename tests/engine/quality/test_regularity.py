"""Zabrodsky's measure against the regular n-gon: zero exactly on regular polygons, similarity
invariant, positive otherwise, hand-computed values, the closed form against a least-squares fit,
and the gradient the per-polygon τ optimisation uses."""

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from freeform.engine.quality.regularity import deviation, deviation_csr, deviation_grad, regular_fit

finite = st.floats(-10, 10, allow_nan=False)
sizes = st.integers(3, 14)


def regular(n, centre=0j, a=1 + 0j, start=0):
    """Counter-clockwise regular n-gon c + a ω^j, relabelled to start at vertex ``start``."""
    j = (np.arange(n) + start) % n
    return centre + a * np.exp(2j * np.pi * j / n)


def brute_force(z):
    """min over c, a of mean |z_j − c − a ω^j|² / mean |z_j − z̄|², by a real least-squares
    solve (independent of the Fourier closed form)."""
    n = len(z)
    w = np.exp(2j * np.pi * np.arange(n) / n)
    # unknowns (Re c, Im c, Re a, Im a): z_j ≈ c + a w_j
    rows_re = np.stack([np.ones(n), np.zeros(n), w.real, -w.imag], 1)
    rows_im = np.stack([np.zeros(n), np.ones(n), w.imag, w.real], 1)
    m = np.concatenate([rows_re, rows_im])
    rhs = np.concatenate([z.real, z.imag])
    sol, *_ = np.linalg.lstsq(m, rhs, rcond=None)
    fit = sol[0] + 1j * sol[1] + (sol[2] + 1j * sol[3]) * w
    return float(np.sum(np.abs(z - fit) ** 2) / np.sum(np.abs(z - z.mean()) ** 2))


@given(
    sizes,
    finite,
    finite,
    st.floats(1e-3, 1e3),
    st.floats(0, 2 * math.pi),
    st.integers(0, 20),
)
def test_regular_polygons_measure_zero_at_any_size_rotation_and_labelling(n, x, y, r, phi, k):
    z = regular(n, complex(x, y), r * np.exp(1j * phi), k)
    assert deviation(z) < 1e-12
    assert deviation(z, "max") < 1e-12


polygons = st.integers(3, 9).flatmap(
    lambda n: st.lists(st.tuples(finite, finite), min_size=n, max_size=n)
)


def as_z(pts):
    return np.array([complex(a, b) for a, b in pts])


@given(polygons, finite, finite, st.floats(1e-2, 1e2), st.floats(0, 2 * math.pi))
def test_invariant_under_similarity(pts, x, y, s, phi):
    z = as_z(pts)
    assume(np.sum(np.abs(z - z.mean()) ** 2) >= 1e-6)  # a shape to speak of
    moved = complex(x, y) + s * np.exp(1j * phi) * z
    assert abs(deviation(moved) - deviation(z)) < 1e-9
    assert abs(deviation(np.roll(z, 2)) - deviation(z)) < 1e-9


@given(polygons)
def test_closed_form_is_the_least_squares_regular_fit(pts):
    z = as_z(pts)
    assume(np.sum(np.abs(z - z.mean()) ** 2) >= 1e-6)
    assert abs(deviation(z) - brute_force(z)) < 1e-9
    assert 0.0 <= deviation(z) <= 1.0


@given(sizes, st.integers(0, 13), st.floats(1e-3, 0.5), st.floats(0, 2 * math.pi))
def test_positive_for_a_perturbed_regular_polygon(n, j, eps, phi):
    z = regular(n)
    z[j % n] += eps * np.exp(1j * phi)
    assert deviation(z) > 1e-8


def test_hand_computed_values():
    # 2 × 1 rectangle: the closest square has vertices ±0.75 ± 0.75i about the centre; each
    # vertex moves 0.25√2, so S = (0.125 · 4) / (4 · 1.25) = 0.1
    assert deviation(np.array([0, 2, 2 + 1j, 1j])) == pytest.approx(0.1, abs=1e-15)
    # right isosceles triangle (0, 1, i): |Z_1|² = 2 + √3, Σ|z − z̄|² = 4/3, S = (2 − √3)/4
    tri = np.array([0, 1, 1j])
    assert deviation(tri) == pytest.approx((2 - math.sqrt(3)) / 4, abs=1e-15)
    # Zabrodsky's normalisation (farthest vertex at 1): mean r² / max r² = (4/9) / (5/9)
    assert deviation(tri, "max") == pytest.approx(0.8 * (2 - math.sqrt(3)) / 4, abs=1e-15)
    # three collinear points 0, 1, 2: |Z_1|² = 3, Σ|z − z̄|² = 2, S = 1 − 3 / 6
    assert deviation(np.array([0, 1, 2 + 0j])) == pytest.approx(0.5, abs=1e-15)
    # a clockwise square has no first mode at all
    assert deviation(np.array([0, 1j, 1 + 1j, 1])) == pytest.approx(1.0, abs=1e-15)


def test_regular_fit_returns_the_centre_and_first_mode():
    z = regular(7, 2 - 1j, 0.3 * np.exp(0.4j))
    c, a = regular_fit(z[None])
    assert abs(c[0] - (2 - 1j)) < 1e-12
    assert abs(a[0] - 0.3 * np.exp(0.4j)) < 1e-12


def test_degenerate_and_batched_input():
    assert math.isnan(deviation(np.zeros(5, complex)))
    zs = np.stack([regular(5), np.array([0, 2, 2 + 1j, 1j, 0.5j])])
    out = deviation(zs)
    assert out.shape == (2,) and out[0] < 1e-12 and out[1] > 0


def test_mixed_sizes_in_csr_match_one_by_one():
    rng = np.random.default_rng(3)
    polys = [
        regular(n) + 0.1 * (rng.normal(size=n) + 1j * rng.normal(size=n))
        for n in (5, 6, 5, 4, 10, 6)
    ]
    ptr = np.concatenate([[0], np.cumsum([len(p) for p in polys])])
    got = deviation_csr(np.concatenate(polys), ptr)
    assert np.allclose(got, [deviation(p) for p in polys], atol=1e-15)


def test_gradient_matches_finite_differences():
    rng = np.random.default_rng(5)
    z = regular(5)[None] + 0.2 * (rng.normal(size=(3, 5)) + 1j * rng.normal(size=(3, 5)))
    s, g = deviation_grad(z)
    assert np.allclose(s, deviation(z), atol=1e-15)
    h = 1e-6
    for k in range(5):
        for step in (h, 1j * h):
            dz = np.zeros_like(z)
            dz[:, k] = step
            num = (deviation(z + dz) - deviation(z - dz)) / (2 * h)
            assert np.allclose(num, (np.conj(g[:, k]) * step).real / h, atol=1e-8)
