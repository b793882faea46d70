"""The damped Newton every packing solves with, on small systems whose answers are known."""

import numpy as np
import pytest

from freeform.engine import progress
from freeform.engine.errors import PackingError
from freeform.engine.packing import newton
from freeform.engine.packing.newton import Settings, backtrack, forcing, solve

C = np.array([0.5, -1.0, 2.0])  # the minimiser of the pseudo-Huber function below


def huber_gradient(x):
    """Gradient of f(x) = Σ sqrt(1 + (x − C)²), a strictly convex function minimised at C.
    Newton on it overshoots from farther than 1 away: a full step from offset d lands at −d³."""
    d = x - C
    return d / np.sqrt(1 + d * d)


def huber_linearise(x):
    h = (1 + (x - C) ** 2) ** -1.5  # the (diagonal) Hessian at x
    return lambda _x, res, _rtol: -res / h


def test_newton_finds_the_minimiser_of_a_convex_function():
    sol = solve(huber_gradient, huber_linearise, C + 3.0, Settings(tol=1e-14, accept=1e-12))
    assert np.abs(sol.x - C).max() < 1e-13
    assert sol.error < 1e-14 and sol.steps < 15


def test_backtracking_halves_a_step_that_overshoots():
    x = C + 3.0
    err = newton.worst(huber_gradient(x))
    dx = huber_linearise(x)(x, huber_gradient(x), 0.0)
    assert np.allclose(dx, -30.0)  # the full step lands at C − 27, farther than it started
    assert newton.worst(huber_gradient(x + dx)) > err
    trial, _, terr = backtrack(x, dx, err, huber_gradient, trials=40)
    # 1, 1/2, 1/4 overshoot (offsets −27, −12, −4.5); 1/8 lands at −0.75
    assert np.allclose(trial, C - 0.75) and terr < err
    assert backtrack(x, dx, err, huber_gradient, trials=3) is None


def test_without_backtracking_the_overshoot_is_an_error_naming_the_stage():
    settings = Settings(tol=1e-14, accept=1e-12, trials=1, what="test stage", stage=None)
    with pytest.raises(PackingError, match=r"test stage: Newton did not converge .* at x2"):
        solve(huber_gradient, huber_linearise, C + [1.0, 2.0, 3.0], settings, lambda i: f"x{i}")


def test_an_iterate_outside_the_domain_is_never_taken():
    # F(x) = log x − log 2 (root 2) is defined for x > 0 only; Newton from 10 steps to
    # 10 − 10·log 5 < 0, where the residual is nan: backtracking must stay inside
    seen = []

    def residual(x):
        seen.append(x.copy())
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.log(x) - np.log(2.0)

    def linearise(x):
        return lambda _x, res, _rtol: -res * x  # J = 1/x

    sol = solve(residual, linearise, np.array([10.0]), Settings(tol=1e-14, accept=1e-12))
    assert abs(sol.x[0] - 2.0) < 1e-13
    assert min(float(s[0]) for s in seen) < 0  # an infeasible trial was tried, and rejected


def test_chord_steps_keep_the_factorisation_while_it_contracts():
    # F(x) = x + 0.1 x³ − b, mildly nonlinear: a kept Jacobian still contracts fast
    b = np.array([1.0, 2.0, 0.5])
    made = []

    def residual(x):
        return x + 0.1 * x**3 - b

    def linearise(x):
        made.append(x.copy())
        jac = 1 + 0.3 * x**2
        return lambda _x, res, _rtol: -res / jac

    chord = solve(residual, linearise, np.zeros(3), Settings(tol=1e-14, accept=1e-12))
    kept = len(made)
    made.clear()
    full = solve(
        residual, linearise, np.zeros(3), Settings(tol=1e-14, accept=1e-12, refactor_ratio=0.0)
    )
    assert np.abs(residual(chord.x)).max() < 1e-14 and np.abs(residual(full.x)).max() < 1e-14
    assert len(made) == full.steps  # a fresh Jacobian every step
    assert kept < chord.steps  # some steps reused the factorisation


def test_a_system_without_a_root_stops_with_the_worst_element():
    # F(x) = (x0 − 1, x1² + 1): the second row never vanishes
    def residual(x):
        return np.array([x[0] - 1, x[1] ** 2 + 1])

    def linearise(x):
        def step(_x, res, _rtol):
            with np.errstate(divide="ignore", invalid="ignore"):
                return np.array([-res[0], -res[1] / (2 * x[1])])

        return step

    with pytest.raises(PackingError, match="disk packing: Newton did not converge.* at row 1"):
        solve(
            residual,
            linearise,
            np.array([3.0, 2.0]),
            Settings(tol=1e-14, accept=1e-12, what="disk packing"),
            lambda i: f"row {i}",
        )


def test_a_singular_factor_is_a_packing_error():
    def linearise(x):
        raise RuntimeError("Factor is exactly singular")

    with pytest.raises(PackingError, match="circle packing: Newton's Jacobian is singular"):
        solve(huber_gradient, linearise, C + 1.0, Settings(tol=1e-14, accept=1e-12))


def test_rounding_level_stops_the_iteration_below_stall_below():
    # a residual with a noise floor of 1e-13 (it changes wildly with the last bits of x, as
    # rounding does): below it no step gains, and Newton stops there
    def residual(x):
        return huber_gradient(x) + 1e-13 * np.cos(1e15 * x)

    stalled = solve(
        residual, huber_linearise, C + 0.5, Settings(tol=1e-16, accept=1e-10, stall_below=1e-10)
    )
    assert 1e-16 < stalled.error < 1e-12  # at the floor, short of the unreachable tolerance
    # without the rule it goes on backtracking into the noise, to its last factorisation
    plain = solve(residual, huber_linearise, C + 0.5, Settings(tol=1e-16, accept=1e-10))
    assert plain.steps > stalled.steps


def test_steps_are_reported_under_the_stage():
    got = []
    with progress.listening(lambda *a: got.append(a)):
        sol = solve(huber_gradient, huber_linearise, C + 3.0, Settings(tol=1e-14, accept=1e-12))
    assert got == [("radii", k, None, "Newton steps") for k in range(sol.steps + 1)]


def test_forcing_is_loose_far_away_and_tight_near_the_solution():
    tol = 1e-14
    assert forcing(1.0, tol) == 0.1
    assert forcing(1e-3, tol) == pytest.approx(1e-4)
    near = forcing(1e-12, tol)
    assert near * 1e-12 < tol  # the step it asks for lands below the stopping tolerance
