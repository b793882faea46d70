"""Damped Newton, the one nonlinear solver of the packings (paper §4.2).

Every packing solves a square system F(x) = 0 whose Jacobian is sparse: the angle sums of the
plane (:mod:`freeform.engine.packing.radii`), of the Poincaré disk
(:mod:`freeform.engine.packing.disk`), of a shape's boundary angles
(:mod:`freeform.engine.packing.shape`), and the tangencies of a disk layout
(:mod:`freeform.engine.packing.polish`). They share one iteration, :func:`solve`:

- **the step**: ``linearise(x)`` returns a :data:`Step`, the solver of J(x)·dx = −F, kept for
  later iterates while it is good (below); an inexact solver is told how accurate to be,
  :func:`forcing` of the current error (inexact Newton, Dembo, Eisenstat & Steihaug 1982);
- **backtracking**: the step is halved until the worst residual ``max |F|`` drops (a residual
  that is not finite everywhere counts as infinite, which is how a caller marks an iterate
  outside its domain, e.g. a negative radius);
- **chord steps**: a factorisation costs far more than a solve with it, so it is kept while
  each step still cuts the worst residual by ``refactor_ratio`` (in the plane two
  factorisations typically carry a packing from its first guess to rounding level); where a
  kept one fails to give any decrease it is made afresh at the current iterate, and where a
  fresh one fails Newton stops;
- **stopping**: below ``tol``; or, once below ``stall_below``, when a step gains less than
  ``stall_ratio`` (rounding level reached); or after ``max_steps``. What ends above ``accept``
  is an error naming the stage (``what``) and the element with the worst residual.

Progress goes to :func:`freeform.engine.progress.report` as ``(stage, steps done)``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from freeform.engine.errors import PackingError
from freeform.engine.progress import report

#: ``step(x, res, rtol)``: the Newton direction dx (shaped like x) with J·dx ≈ −res, to relative
#: accuracy ``rtol`` where the linear solver is iterative (a direct one ignores it).
Step = Callable[[np.ndarray, np.ndarray, float], np.ndarray]


@dataclass(frozen=True)
class Settings:
    """How :func:`solve` iterates (see the module docstring).

    tol            stop once the worst residual is below this
    accept         at the end (no more progress, or ``max_steps``), a worst residual below this
                   is still a solution; above it :func:`solve` raises
    max_steps      iterations, counting those that only refactor
    trials         backtracking tries the full step and its halvings, at most this many points
                   (1: the full step only)
    refactor_ratio drop the factorisation after a step that leaves more than this fraction of
                   the residual (None: keep it until a step fails, for iterative solvers that
                   use the current Jacobian anyway)
    stall_below, stall_ratio   below ``stall_below``, stop after a step that leaves more than
                   ``stall_ratio`` of the residual (rounding level)
    stage          the progress stage the steps are reported under (None: not reported)
    what           names the stage in error messages ("disk packing")
    quantity       names the residual in error messages ("angle-sum error")
    unit           the residual's unit in error messages ("rad")
    hint           appended to the error message (what the user can do)
    """

    tol: float
    accept: float
    max_steps: int = 60
    trials: int = 40
    refactor_ratio: float | None = 0.05
    stall_below: float = 0.0
    stall_ratio: float = 0.5
    stage: str | None = "radii"
    what: str = "circle packing"
    quantity: str = "angle-sum error"
    unit: str = "rad"
    hint: str = ""


@dataclass(frozen=True, eq=False)
class Solution:
    """What :func:`solve` found: x (shaped like x0), its residual (n,), the worst residual and
    the number of iterations (each makes at most one step)."""

    x: np.ndarray
    residual: np.ndarray
    error: float
    steps: int


def worst(res: np.ndarray) -> float:
    """max |res|, infinite where any entry is not finite (0 for no entries).

    >>> worst(np.array([0.5, -2.0])), worst(np.array([1.0, np.nan])), worst(np.zeros(0))
    (2.0, inf, 0.0)
    """
    if not np.isfinite(res).all():
        return np.inf
    return float(np.abs(res).max()) if res.size else 0.0


def forcing(err: float, tol: float) -> float:
    """Relative accuracy of an inexact Newton step: a tenth of the error the exact step would
    leave (quadratic convergence: about err², never below the stopping tolerance), within
    [1e-13, 0.1].

    >>> forcing(1.0, 1e-14), forcing(1e-3, 1e-14) == 0.1 * 1e-6 / 1e-3
    (0.1, True)
    """
    return float(np.clip(0.1 * max(err * err, tol) / err, 1e-13, 0.1))


def backtrack(
    x: np.ndarray,
    dx: np.ndarray,
    err: float,
    residual: Callable[[np.ndarray], np.ndarray],
    trials: int,
):
    """The first of x + dx, x + dx/2, x + dx/4, … (at most ``trials`` points) whose worst
    residual is below ``err``: (x, residual, worst), or None when none is."""
    step = 1.0
    for _ in range(trials):
        trial = x + step * dx
        tres = residual(trial)
        terr = worst(tres)
        if terr < err:
            return trial, tres, terr
        step *= 0.5
    return None


def solve(
    residual: Callable[[np.ndarray], np.ndarray],
    linearise: Callable[[np.ndarray], Step],
    x0: np.ndarray,
    settings: Settings,
    name_worst: Callable[[int], str] | None = None,
) -> Solution:
    """Damped Newton from ``x0`` (see the module docstring).

    residual   x -> F(x), (n,) float64 (non-finite: x is outside the domain)
    linearise  x -> a :data:`Step` for J(x); a ``RuntimeError`` it raises (a singular sparse
               factor) becomes a :class:`PackingError` naming the stage
    name_worst index into F -> the element it belongs to ("vertex 12"), for the error message
    """
    s = settings
    x = x0
    res = residual(x)
    err = worst(res)
    step: Step | None = None
    fresh = False
    done = 0
    for it in range(1, s.max_steps + 1):
        if s.stage is not None:
            report(s.stage, it - 1, None, "Newton steps")
        if err < s.tol:
            return Solution(x, res, err, it - 1)
        done = it
        if step is None:
            step, fresh = _linearise(linearise, x, s), True
        dx = step(x, res, forcing(err, s.tol))
        found = backtrack(x, dx, err, residual, s.trials)
        if found is None:
            if fresh:
                break  # a fresh Jacobian cannot reduce the residual: give up
            step = None  # the kept factorisation (or preconditioner) misled: start afresh
            continue
        trial, tres, terr = found
        stalled = err < s.stall_below and terr > s.stall_ratio * err
        if s.refactor_ratio is not None and terr > s.refactor_ratio * err:
            step = None
        fresh = False
        x, res, err = trial, tres, terr
        if stalled:
            return Solution(x, res, err, it)
    if err < s.accept:
        return Solution(x, res, err, done)
    where = ""
    if name_worst is not None and np.isfinite(res).all() and res.size:
        where = f" at {name_worst(int(np.argmax(np.abs(res))))}"
    steps = f"{done} step{'' if done == 1 else 's'}"
    raise PackingError(
        f"{s.what}: Newton did not converge in {steps}: worst {s.quantity} {err:.3g}"
        f"{' ' + s.unit if s.unit else ''}{where}{s.hint}"
    )


def _linearise(linearise, x, s: Settings) -> Step:
    try:
        return linearise(x)
    except RuntimeError as e:  # SuperLU: a singular factor (not for a valid complex)
        raise PackingError(f"{s.what}: Newton's Jacobian is singular ({e})") from None
