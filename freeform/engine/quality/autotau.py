"""Per-polygon τ (the paper's future work, §8): a scale for every cyclic polygon chosen to make
the drawn fillers as regular as possible.

Unknowns: τ_v for every circle v whose polygon touches a drawn filler (the *free* circles);
every other circle keeps the start value. Each filler vertex is anchor + τ_owner · spoke, so a
filler's shape depends only on the τ of the two or three circles around it. We minimise

    F(τ) = (1/F) Σ_f S_f(τ)  +  λ (1/|E|) Σ_{uv ∈ E} (τ_u − τ_v)²,     lo ≤ τ_v ≤ hi,

S_f the deviation of filler f from the regular polygon (Zabrodsky's measure, RMS-normalised,
:mod:`freeform.engine.quality.regularity`), E the edges of the complex between free circles. The
smoothness term is what keeps neighbouring stars related: without it each polygon would grow or
shrink independently to suit its own ring of fillers, and a small star next to a large one reads
as noise. It is a mean over edges, like the first term is a mean over fillers, so λ does not
depend on the design's size; λ = 0.5 (the default) keeps the RMS step across an edge near 0.03
(measured: docs/quality.md). The bounds keep every star drawable and inside its circle.

Gradient. dS_f/dz_j is closed-form (:func:`~freeform.engine.quality.regularity.deviation_grad`), and
dz_j/dτ_v = spoke_j for the vertices v owns, so ∂F/∂τ_v is one bincount over the filler vertices:
the whole objective and its exact gradient cost a few dense passes, and L-BFGS-B converges in a
few hundred of them (about a tenth of a second for 1,000 rosettes).

Start: the global τ (0.8 by default). The smoothness term is 0 there, so the optimum's mean
filler deviation is never above the start's; the returned field is additionally checked against
the start on the design error (pentagons only) and falls back to the start if it did not improve
(it can only fail to when gadget fillers other than pentagons pull the other way).
"""

from __future__ import annotations

import collections
import dataclasses
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from freeform.engine.errors import ParameterError
from freeform.engine.quality.deviation import Fillers, filler_deviation, fillers, mean_error
from freeform.engine.quality.regularity import deviation_grad
from freeform.engine.records import frozen


@dataclass(frozen=True)
class AutoTau:
    """Options of the per-polygon τ optimisation.

    start   the global τ the optimisation starts from (and the value of circles not optimised)
    lo, hi  bounds of every τ_v
    smooth  λ, the weight of the mean squared τ step across complex edges
    maxiter L-BFGS-B iterations
    """

    start: float = 0.8
    lo: float = 0.6
    hi: float = 0.95
    smooth: float = 0.5
    maxiter: int = 500

    def validated(self) -> AutoTau:
        if not (0.0 < self.lo <= self.start <= self.hi < 1.0):
            raise ParameterError(
                f"auto τ: need 0 < lo ≤ start ≤ hi < 1 (got lo={self.lo:g}, "
                f"start={self.start:g}, hi={self.hi:g})"
            )
        if not (self.smooth >= 0 and np.isfinite(self.smooth)):
            raise ParameterError(f"auto τ: smoothness must be ≥ 0 (got {self.smooth!r})")
        return self


@dataclass(frozen=True, eq=False)
class TauField:
    """A per-circle τ and how it was found.

    tau : (V,) float64 read-only, one τ per circle (the start value where not optimised)
    free : (k,) int64 the optimised circles
    error_start, error : design error (mean pentagon deviation) at the start and at ``tau``
    objective_start, objective : F at the start and at ``tau``
    step_rms, step_max : RMS and largest |τ_u − τ_v| over complex edges between free circles
    iterations, evaluations, seconds, converged, message : the optimiser's account
    """

    tau: np.ndarray
    free: np.ndarray
    options: AutoTau
    error_start: float
    error: float
    objective_start: float
    objective: float
    step_rms: float
    step_max: float
    iterations: int
    evaluations: int
    seconds: float
    converged: bool
    message: str

    @property
    def reduction(self) -> float:
        """Relative decrease of the design error from the start (0.25 = 25 % lower)."""
        if not self.error_start > 0:
            return 0.0
        return 1.0 - self.error / self.error_start

    def summary(self) -> dict:
        """JSON-ready account (everything but the field itself)."""
        return {
            "start": self.options.start,
            "bounds": [self.options.lo, self.options.hi],
            "smooth": self.options.smooth,
            "free_circles": int(len(self.free)),
            "error_start": self.error_start,
            "error": self.error,
            "reduction": self.reduction,
            "step_rms": self.step_rms,
            "step_max": self.step_max,
            "tau_min": float(self.tau[self.free].min()) if len(self.free) else self.options.start,
            "tau_max": float(self.tau[self.free].max()) if len(self.free) else self.options.start,
            "iterations": self.iterations,
            "evaluations": self.evaluations,
            "seconds": self.seconds,
            "converged": self.converged,
        }


class _Objective:
    """F(τ_free) and its gradient over a fixed set of fillers (see the module docstring)."""

    def __init__(self, patch, fl: Fillers, edges: np.ndarray, n_circles: int, opts: AutoTau):
        owners = np.concatenate([patch.owner[g.inst].ravel() for g in fl.groups] or [[]])
        self.free = frozen(np.unique(owners[owners >= 0]).astype(np.int64))
        local = np.full(n_circles, -1, np.int64)
        local[self.free] = np.arange(len(self.free))
        self.n_fill = max(fl.count, 1)
        self.parts = self.make_parts(patch, fl, local)
        e = edges[(local[edges[:, 0]] >= 0) & (local[edges[:, 1]] >= 0)]
        self.eu, self.ev = local[e[:, 0]], local[e[:, 1]]
        self.lam = opts.smooth / max(len(e), 1)
        self.calls = 0

    def make_parts(self, patch, fl: Fillers, local: np.ndarray) -> list:
        """Per filler size: what :meth:`filler_sum` reads (``local`` (V,): a circle's index
        among the free ones, or -1). The sphere's objective (:mod:`freeform.engine.quality.sphere`)
        replaces this and :meth:`filler_sum`; the rest is shared."""
        parts = []
        for g in fl.groups:
            own = patch.owner[g.inst]
            has = own >= 0
            parts.append(
                (
                    patch.anchor[g.inst],
                    np.where(has, patch.spoke[g.inst], 0),
                    np.where(has, local[np.maximum(own, 0)], 0),  # owner-less: spoke 0
                )
            )
        return parts

    def filler_sum(self, x: np.ndarray) -> tuple[float, np.ndarray]:
        """Σ_f S_f at the free circles' τ ``x`` and its gradient."""
        f = 0.0
        grad = np.zeros(len(x))
        for anchor, spoke, loc in self.parts:
            s, g = deviation_grad(anchor + x[loc] * spoke)
            f += s.sum()
            # ∂S/∂τ_v = Σ over v's vertices of Re(conj(g_j) · spoke_j)
            grad += np.bincount(loc.ravel(), (np.conj(g) * spoke).real.ravel(), minlength=len(x))
        return f, grad

    def __call__(self, x: np.ndarray) -> tuple[float, np.ndarray]:
        self.calls += 1
        f, grad = self.filler_sum(x)
        f /= self.n_fill
        grad /= self.n_fill
        d = x[self.eu] - x[self.ev]
        f += self.lam * float(d @ d)
        gd = 2.0 * self.lam * d
        grad += np.bincount(self.eu, gd, minlength=len(x)) - np.bincount(
            self.ev, gd, minlength=len(x)
        )
        return f, grad


def lbfgsb(objective: _Objective, x0: np.ndarray, opts: AutoTau) -> tuple:
    """L-BFGS-B on ``objective`` from ``x0`` within the bounds: (x, F(x), iterations,
    converged, message, objective calls). Everything in and out pickles, so a caller may run
    it in another process (``optimise_tau``'s ``minimise``)."""
    res = minimize(
        objective,
        x0,
        jac=True,
        method="L-BFGS-B",
        bounds=[(opts.lo, opts.hi)] * len(x0),
        options={"maxiter": opts.maxiter, "ftol": 1e-12, "gtol": 1e-10},
    )
    return res.x, float(res.fun), int(res.nit), bool(res.success), str(res.message), objective.calls


def optimise_tau(
    structure, options: AutoTau | None = None, minimise: Callable | None = None
) -> TauField:
    """Choose a τ per cyclic polygon minimising the drawn fillers' deviation from regularity.

    structure : a :class:`~freeform.engine.design.planar.Structure` (any patch: fillers are whatever
    non-cyclic polygons are drawn, of any size; on a torus the edges are the torus complex's).
    Returns a :class:`TauField`; ``field.tau`` (V,) goes to ``evaluate(structure, params,
    tau_field=...)``, ``patch.points`` and ``motifs.evaluate`` as a per-circle τ.
    ``minimise`` replaces :func:`lbfgsb` (same arguments and result): the viewer's builder
    runs it in a worker process, where the optimiser's Python loop does not hold this
    process's interpreter lock while frames are drawn.
    """
    opts = (options or AutoTau()).validated()
    t0 = time.perf_counter()
    patch = structure.patch
    n_circles = structure.packing.radii.shape[0]
    fl = fillers(structure)
    obj = _Objective(patch, fl, structure.complex.topology.edges, n_circles, opts)
    return optimised(
        obj,
        lambda tau: mean_error(fl, filler_deviation(fl, patch.points(tau))),
        n_circles,
        opts,
        minimise,
        t0,
    )


def optimised(
    obj,
    error_of: Callable,
    n_circles: int,
    opts: AutoTau,
    minimise: Callable | None = None,
    t0: float | None = None,
) -> TauField:
    """The optimisation of :func:`optimise_tau` for any objective with ``_Objective``'s calls
    (``free``, ``eu``, ``ev``, ``calls``; ``obj(x) -> (F, ∇F)``): L-BFGS-B from the start, then the
    check against the start on the design error ``error_of(tau (V,) or float)``, falling back to the
    start when it did not improve. The sphere's (:mod:`freeform.engine.quality.sphere`) comes
    through here too."""
    t0 = time.perf_counter() if t0 is None else t0
    x0 = np.full(len(obj.free), opts.start)
    tau_start = np.full(n_circles, opts.start)
    error_start = error_of(opts.start)
    f0 = obj(x0)[0]
    calls = obj.calls
    if len(x0):
        x, fx, nit, ok, msg, calls = (minimise or lbfgsb)(obj, x0, opts)
    else:
        x, fx, nit, ok, msg = x0, f0, 0, True, "no drawn fillers"
    tau = tau_start.copy()
    tau[obj.free] = np.clip(x, opts.lo, opts.hi)
    error = error_of(tau)
    if not error <= error_start:  # never worse than the start on the design error
        tau, x, fx, error = tau_start, x0, f0, error_start
        msg = f"{msg}; kept the start (the design error did not improve)"
    d = x[obj.eu] - x[obj.ev]
    return TauField(
        tau=frozen(tau),
        free=obj.free,
        options=opts,
        error_start=float(error_start),
        error=float(error),
        objective_start=float(f0),
        objective=float(fx),
        step_rms=float(np.sqrt(np.mean(d * d))) if len(d) else 0.0,
        step_max=float(np.abs(d).max()) if len(d) else 0.0,
        iterations=nit,
        evaluations=int(calls),
        seconds=time.perf_counter() - t0,
        converged=ok,
        message=str(msg),
    )


#: optimised fields kept per structure (the newest starts): τ animated with auto τ on asks for a
#: new start several times a second, so the store is bounded, not one entry per start ever seen
FIELDS_KEPT = 4
_fields_lock = threading.Lock()


def auto_tau(
    structure,
    options: AutoTau | None = None,
    minimise: Callable | None = None,
    optimise: Callable | None = None,
) -> TauField:
    """:func:`optimise_tau`, kept per (structure, options) in ``structure.derived`` (the
    :data:`FIELDS_KEPT` newest): re-evaluating a design (θ animation, a redraw) does not
    re-run the optimisation, and nothing outlives the structure. ``minimise``: see
    :func:`optimise_tau` (it does not change the result, so it is not part of the key).
    ``optimise`` replaces :func:`optimise_tau` (same arguments: the sphere's,
    ``sphere_quality.sphere_optimise_tau``)."""
    opts = options or AutoTau()
    store = structure.derived.get(("autotau", "fields"), collections.OrderedDict)
    with _fields_lock:
        if opts in store:
            store.move_to_end(opts)
            return store[opts]
    field = (optimise or optimise_tau)(structure, opts, minimise)  # outside the lock: slow
    with _fields_lock:
        store[opts] = field
        while len(store) > FIELDS_KEPT:
            store.popitem(last=False)
    return field


def cached_field(structure, options: AutoTau) -> TauField | None:
    """The field :func:`auto_tau` would return if it is already computed, else None (never
    optimises: the viewer's frame path asks this)."""
    store = structure.derived.get(("autotau", "fields"), collections.OrderedDict)
    with _fields_lock:
        return store.get(options)


def shifted(tau_field: TauField, start: float) -> TauField:
    """A field optimised from one start, moved to another: every τ_v shifted by the change of
    start and clipped to the bounds (circles not optimised get the new start exactly).

    What the viewer draws while τ animates with auto τ on, until the optimisation for the new
    start (run in the background) comes back. Only ``tau`` and ``options.start`` change; the
    optimiser's account (errors, iterations) is the original's, and ``message`` says so.
    This is an approximation, not an optimum: the optimum does not move rigidly with the start
    (the bounds and the smoothness term see to that), but for small moves it is close and it
    moves continuously, so the picture does not jump.

    >>> f = TauField(np.array([0.7, 0.8]), np.array([0]), AutoTau(start=0.8), 0, 0, 0, 0, 0, 0,
    ...              0, 0, 0.0, True, "")
    >>> g = shifted(f, 0.9)
    >>> np.round(g.tau, 9).tolist(), g.options.start
    ([0.8, 0.9], 0.9)
    >>> np.round(shifted(f, 0.94).tau, 9).tolist()  # circle 1 is not free: it gets the start
    [0.84, 0.94]
    >>> np.round(shifted(f, 0.6).tau, 9).tolist()  # clipped at lo = 0.6
    [0.6, 0.6]
    """
    o = tau_field.options
    if start == o.start:
        return tau_field
    tau = np.clip(tau_field.tau + (start - o.start), o.lo, o.hi)
    tau[np.setdiff1d(np.arange(len(tau)), tau_field.free)] = start
    return dataclasses.replace(
        tau_field,
        tau=frozen(tau),
        options=dataclasses.replace(o, start=start),
        message=f"shifted from start {o.start:g} (not optimised for this start)",
    )


def relaxed_bound(structure, lo: float = 0.3, hi: float = 0.99) -> float:
    """A lower bound on the design error any per-circle τ can reach (a diagnostic).

    Relaxation: let every filler choose its own τ for each circle it touches, independently of
    its neighbours (a pentagon: two scales). Any per-circle field is one such choice, so the
    relaxed optimum (the mean pentagon deviation, each pentagon at its own best) is at most the
    per-circle optimum. Each pentagon's problem has two unknowns; L-BFGS-B solves them all at
    once (they are separable). Bounds default wider than :class:`AutoTau`'s, which loosens the
    bound further.
    """
    patch = structure.patch
    fl = fillers(structure)
    total, count = 0.0, 0
    for g in fl.groups:
        rows = fl.pentagon[g.rows]
        if not rows.any():
            continue
        inst = g.inst[rows]
        own = patch.owner[inst]
        m = len(inst)
        # one unknown per (filler, circle) pair
        key = np.where(own >= 0, np.arange(m)[:, None] * (own.max() + 2) + own, -1)
        _, loc = np.unique(key, return_inverse=True)
        loc = loc.reshape(own.shape)
        nvar = int(loc.max()) + 1
        anchor = patch.anchor[inst]
        spoke = np.where(own >= 0, patch.spoke[inst], 0)

        def fun(x, anchor=anchor, spoke=spoke, loc=loc, nvar=nvar, m=m):
            s, gr = deviation_grad(anchor + x[loc] * spoke)
            return s.sum() / m, np.bincount(
                loc.ravel(), (np.conj(gr) * spoke).real.ravel(), minlength=nvar
            ) / m

        res = minimize(
            fun,
            np.full(nvar, 0.8),
            jac=True,
            method="L-BFGS-B",
            bounds=[(lo, hi)] * nvar,
            options={"maxiter": 5000, "ftol": 1e-15, "gtol": 1e-12},
        )
        total += float(res.fun) * m
        count += m
    return total / count if count else float("nan")
