"""Fillers' regularity on the sphere (engine.quality.sphere) and auto τ for designs on the sphere.

Invariants: a regular spherical polygon measures 0 wherever it is on the sphere and however it
is turned, and a distorted one more, growing with the distortion; a small polygon measures what
the plane's measure gives for it; a whole design's deviations do not change when the sphere is
turned; auto τ lowers the design error on two designs against the global τ, never raises it
(the fallback to the start), and its gradient is the objective's (finite differences).
"""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.complex.sphere import icosphere, sphere
from freeform.engine.design.sphere import sphere_design
from freeform.engine.geometry import unit3
from freeform.engine.model import Model
from freeform.engine.params import Params
from freeform.engine.quality.autotau import AutoTau, cached_field
from freeform.engine.quality.deviation import fillers, mean_error
from freeform.engine.quality.regularity import deviation, deviation_grad
from freeform.engine.quality.sphere import (
    SphereObjective,
    chart,
    filler_vertices,
    sphere_deviation,
    sphere_deviation_grad,
    sphere_error,
    sphere_filler_deviation,
    sphere_optimise_tau,
)

#: an exactly regular polygon measures 0 to this (rounding only)
EXACT = 1e-9


def rotation(rng: np.random.Generator) -> np.ndarray:
    """A uniformly random rotation (QR of a Gaussian matrix, signs fixed, det +1)."""
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


def regular(n: int, r: float, phase: float = 0.0) -> np.ndarray:
    """The regular spherical n-gon of angular circumradius r about the north pole,
    counter-clockwise seen from outside: (n, 3)."""
    a = phase + 2 * np.pi * np.arange(n) / n
    return np.stack([np.sin(r) * np.cos(a), np.sin(r) * np.sin(a), np.full(n, np.cos(r))], 1)


@pytest.fixture(scope="module")
def designs():
    """The two designs the brief names: ``sphere --points 300`` (the command line's seed 1)
    and ``icosphere --subdivisions 2``."""
    return {"sphere 300": sphere_design(sphere(300, 1)), "icosphere 2": sphere_design(icosphere(2))}


@pytest.mark.parametrize("n", [3, 4, 5, 6, 9])
def test_a_regular_spherical_polygon_measures_zero_anywhere_and_turned_any_way(n) -> None:
    rng = np.random.default_rng(n)
    for r in (0.01, 0.1, 0.4, 0.9):
        for _ in range(5):
            p = regular(n, r, rng.uniform(0, 2 * np.pi)) @ rotation(rng).T
            assert sphere_deviation(p[None])[0] < EXACT
            shifted = np.roll(p, int(rng.integers(n)), axis=0)  # any vertex first
            assert sphere_deviation(shifted[None])[0] < EXACT


def test_a_distorted_polygon_measures_more_the_more_it_is_distorted() -> None:
    rng = np.random.default_rng(7)
    turn = rotation(rng)
    p = regular(5, 0.1)
    out = np.array([1.0, 0.0, 0.0])  # vertex 0 pushed outward (away from the pole)
    values = []
    for eps in (0.0, 0.002, 0.005, 0.01, 0.02):
        q = p.copy()
        q[0] = unit3(q[0] + eps * out)
        values.append(sphere_deviation((q @ turn.T)[None])[0])
    assert values[0] < EXACT
    assert all(b > a for a, b in zip(values, values[1:], strict=False))
    assert values[-1] > 1e-3
    # control: the clockwise regular pentagon (the mirror image) is far from regular
    assert sphere_deviation(p[::-1][None])[0] > 0.99


def test_a_polygon_reaching_its_charts_horizon_has_no_measure() -> None:
    """A vertex 90° or more from the chart's centre has no place in the gnomonic chart: nan
    (the colour scale draws it red), never a number from a folded picture."""
    p = np.array([[[1.0, 0, 0], [0, 1.0, 0], [-1.0, 0, 0], [0, 0, 1.0]]])  # h = 0 at [1, 0, 0]
    assert np.isnan(sphere_deviation(p)[0])
    q = regular(4, 1.2)[None]  # a large square, still within its hemisphere: a number
    assert sphere_deviation(q)[0] < EXACT


def test_a_small_polygon_measures_what_the_plane_measures() -> None:
    """Laid on the sphere by the exponential map (distances along geodesics kept from its
    first vertex's foot), a planar polygon of size ε measures the plane's value to O(ε²)."""
    rng = np.random.default_rng(3)
    z = np.exp(2j * np.pi * np.arange(5) / 5) + 0.3 * (rng.normal(size=5) + 1j * rng.normal(size=5))
    plane = deviation(z)
    assert plane > 0.01  # far from regular: the agreement is not both being 0
    turn = rotation(rng)
    c = turn[:, 2]
    e1, e2 = turn[:, 0], turn[:, 1]
    gaps = []
    for eps in (0.04, 0.02, 0.01, 0.005):
        w = eps * z
        r, a = np.abs(w), np.angle(w)
        p = np.cos(r)[:, None] * c + np.sin(r)[:, None] * (
            np.cos(a)[:, None] * e1 + np.sin(a)[:, None] * e2
        )
        gaps.append(abs(sphere_deviation(p[None])[0] - plane))
        rmax = float(np.arccos(np.clip(chart(p[None])[2], -1, 1)).max())
        assert gaps[-1] <= rmax**2 * plane  # the module's bound: O(r²) of the measure
    ratios = np.array(gaps[:-1]) / np.array(gaps[1:])
    assert np.all((ratios > 3.0) & (ratios < 5.0))  # second order: halving ε quarters it


def test_the_chart_distorts_measures_by_at_most_r_squared_of_themselves(designs) -> None:
    """The module docstring's bound, on both designs at τ 0.7 to 0.9: the gnomonic measure
    against the azimuthal equidistant chart's (isometric along geodesics from the centre)."""
    for d in designs.values():
        s = d.structure
        fl = fillers(s)
        for tau in (0.7, 0.8, 0.9):
            for p in filler_vertices(s, fl, tau):
                z, _, h, _ = chart(p)
                r = np.arccos(np.clip(h, -1, 1))
                isometric = deviation(z / np.abs(z) * r)
                gap = np.abs(deviation(z) - isometric)
                assert np.all(gap <= r.max(axis=1) ** 2 * isometric)
                assert r.max() < 0.1  # these designs' fillers are small (module docstring)


def test_a_designs_deviations_do_not_change_when_the_sphere_is_turned(designs) -> None:
    rng = np.random.default_rng(11)
    for d in designs.values():
        s = d.structure
        fl = fillers(s)
        pts = s.sphere_patch.points(0.75)
        ref = sphere_filler_deviation(fl, pts)
        assert ref.max() > 0.01  # not all regular
        for _ in range(3):
            turned = sphere_filler_deviation(fl, pts @ rotation(rng).T)
            assert np.allclose(turned, ref, rtol=1e-9, atol=1e-12)


def test_the_gradient_of_the_measure_matches_finite_differences() -> None:
    rng = np.random.default_rng(5)
    p = unit3(0.08 * rng.normal(size=(6, 5, 3)) + rng.normal(size=(6, 1, 3)))
    _, g = sphere_deviation_grad(p)
    h = 1e-6
    for _ in range(4):
        dp = rng.normal(size=p.shape)
        fd = (sphere_deviation(p + h * dp) - sphere_deviation(p - h * dp)) / (2 * h)
        exact = (g * dp).sum(axis=(1, 2))
        assert np.allclose(exact, fd, rtol=1e-5, atol=1e-9)
    # control: without the chart's own move (its centre follows the vertices) it is off
    z, (n, e1, e2), hz, _ = chart(p)
    _, gz = deviation_grad(z)
    k = (np.conj(gz) * z).real[..., None]
    fixed = gz.real[..., None] * e1[:, None] + gz.imag[..., None] * e2[:, None] - k * n[:, None]
    fixed /= hz[..., None]
    fd = (sphere_deviation(p + h * dp) - sphere_deviation(p - h * dp)) / (2 * h)
    assert not np.allclose((fixed * dp).sum(axis=(1, 2)), fd, rtol=1e-5, atol=1e-9)


def test_the_auto_tau_gradient_matches_finite_differences(designs) -> None:
    d = designs["icosphere 2"]
    s = d.structure
    obj = SphereObjective(s, fillers(s), AutoTau())
    rng = np.random.default_rng(2)
    x = 0.8 + 0.03 * rng.normal(size=len(obj.free))
    _, grad = obj(x)
    h = 1e-6
    for k in rng.choice(len(x), 8, replace=False):
        e = np.zeros(len(x))
        e[k] = h
        fd = (obj(x + e)[0] - obj(x - e)[0]) / (2 * h)
        assert abs(grad[k] - fd) <= 1e-5 * abs(fd) + 1e-10
    # and along a random direction, every circle at once
    v = rng.normal(size=len(x))
    fd = (obj(x + h * v)[0] - obj(x - h * v)[0]) / (2 * h)
    assert abs(grad @ v - fd) <= 1e-5 * abs(fd)


@pytest.mark.parametrize("name", ["sphere 300", "icosphere 2"])
def test_auto_tau_lowers_the_mean_filler_deviation_against_the_global_tau(designs, name):
    s = designs[name].structure
    fl = fillers(s)
    field = sphere_optimise_tau(s)
    assert field.error < 0.95 * field.error_start  # at least 5 % lower (measured: 9-10 %)
    assert field.error == pytest.approx(sphere_error(s, field.tau), rel=1e-12)
    assert field.error_start == pytest.approx(sphere_error(s, 0.8), rel=1e-12)
    every = sphere_filler_deviation(fl, s.sphere_patch.points(field.tau)).mean()
    assert every < sphere_filler_deviation(fl, s.sphere_patch.points(0.8)).mean()
    assert len(field.free) == len(s.packing.radii)  # a sphere has no boundary
    assert np.all((field.tau >= 0.6) & (field.tau <= 0.95))


def test_auto_tau_keeps_the_start_when_the_optimiser_makes_things_worse(designs) -> None:
    s = designs["icosphere 2"].structure
    opts = AutoTau()

    def worse(obj, x0, o):  # an optimiser that lands every circle on the lower bound
        x = np.full(len(x0), o.lo)
        return x, obj(x)[0], 1, True, "made up", obj.calls

    field = sphere_optimise_tau(s, opts, minimise=worse)
    assert np.all(field.tau == opts.start)
    assert field.error == field.error_start
    assert "kept the start" in field.message
    # control: the made-up optimum really is worse
    fl = fillers(s)
    low = mean_error(fl, sphere_filler_deviation(fl, s.sphere_patch.points(opts.lo)))
    assert low > field.error_start


def test_the_model_draws_auto_tau_on_the_sphere_and_keeps_the_field(designs) -> None:
    m = Model(icosphere(2), Params(tau_auto=True))
    d = m.design
    assert d.auto_tau is not None and d.tau_field.shape == (len(m.structure.packing.radii),)
    assert d.auto_tau.error < d.auto_tau.error_start
    assert np.array_equal(d.tau, d.auto_tau.tau)
    assert cached_field(m.structure, AutoTau(start=0.8)) is d.auto_tau
    # a new start on the frame path: the old field shifted, the optimisation wanted
    live = m.live(Params(tau_auto=True, tau=0.82))
    assert m.wanted() is not None and m.wanted().optimise
    assert np.allclose(live.tau, np.clip(d.tau + 0.02, 0.6, 0.95))
    m.adopt(m.wanted().run())
    assert m.design.auto_tau.options.start == 0.82
    # off again: one τ
    assert m.set(tau_auto=False).tau_field is None


def test_the_sphere_design_file_writes_auto_tau_and_reads_it_back(designs) -> None:
    from freeform.engine.io.sphere import parse_sphere, sphere_design_to_dict
    from freeform.engine.model import design_for

    d = design_for(icosphere(1), Params(tau_auto=True, tau=0.78))
    data = sphere_design_to_dict(d, with_geometry=True)
    assert data["params"]["tau"] == "auto" and data["params"]["tau_start"] == 0.78
    assert np.allclose(data["tau_field"], d.tau_field)
    assert data["stats"]["auto_tau"]["error"] == d.auto_tau.error
    sc, params = parse_sphere(data, "auto.json")
    again = design_for(sc, Params().with_(**_params(params)))
    assert again.params.tau_auto and again.params.tau == 0.78
    assert np.allclose(again.tau_field, d.tau_field, atol=1e-12)


def _params(stored: dict) -> dict:
    from freeform.engine.io.decode import params_from_dict

    p = params_from_dict(stored)
    return {"tau": p.tau, "tau_auto": p.tau_auto, "theta_deg": p.theta_deg}


def test_the_fallback_warning_of_an_auto_tau_globe_keeps_the_field_and_tries_theta() -> None:
    from freeform.engine.design.sphere import evaluate_sphere

    d = Model(sphere(300, 1), Params(tau_auto=True, theta_deg=45.0)).design
    line = d.fallback_warning()
    assert d.broken_fillers > 0 and line.startswith(
        f"{d.broken_fillers} fillers fall back at τ auto"
    )
    theta = float(line.split("; θ ")[1].split("°")[0])
    left = evaluate_sphere(d.structure, d.tau, np.radians(theta)).broken_fillers
    assert ("leaves none" in line) == (left == 0) and left < d.broken_fillers
