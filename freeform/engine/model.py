"""The model: the one stateful object that the viewer, the command line and the exhibition drive.

A :class:`Model` owns a complex and everything built from it: the packing, the structure (the
selection, patch, motifs and strands at a reference (τ, θ)), the parameters, the last auto-τ
field and the current :class:`~freeform.engine.design.planar.Design`. Every stage is a pure function
between frozen records (``pack`` → ``build_structure`` → ``restructure`` → ``auto_tau`` →
``evaluate``); the model only decides which of them a change touches:

=================  ==========================================================  ============
change             what runs again                                             where
=================  ==========================================================  ============
complex            everything                                                  background
solver, geometry   pack, build_structure, (auto τ), evaluate                   background
layers             build_structure, (auto τ), evaluate                         background
τ, θ               evaluate                                                    frame
  … X/PIC flip     restructure (a bowtie barrel wants the other of X and PIC)  background
  … auto τ start   auto_tau for the new start                                  background
=================  ==========================================================  ============

Two ways to drive it:

- **synchronously** (the command line, tests, saving a file): :meth:`Model.set` and
  :meth:`Model.settle` run whatever is needed and return the finished design;
- **per frame** (the viewer): :meth:`Model.live` only evaluates coordinates, with the structure
  and auto-τ field it has, and never runs anything expensive. What the new parameters call for
  beyond that is described by :meth:`Model.wanted` (a :class:`Refresh`: pure, runs on any
  thread); the viewer hands it to its builder thread and gives the outcome back with
  :meth:`Model.adopt`, while the old structure stays on screen. While τ animates with auto τ,
  frames draw the last optimised field *shifted* by the change of start
  (:func:`~freeform.engine.quality.autotau.shifted`) until the field for a newer start comes back.
  A new complex, solver or layers is a new model (:meth:`Model.rebuilt`, which shares the
  packing or structure it can), built on the builder thread.

Per-structure values (fillers, auto-τ fields, ℓ, runs) live in ``structure.derived``, never in
module-level caches, so they go when the structure goes.
"""

from __future__ import annotations

import copy
import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

from freeform.engine.complex.sphere import SphereComplex
from freeform.engine.complex.triangulation import Complex
from freeform.engine.design.planar import Design, Structure, build_structure, evaluate, restructure
from freeform.engine.design.sphere import (
    SphereDesign,
    SphereStructure,
    sphere_evaluate,
    sphere_structure,
)
from freeform.engine.packing.disk import pack_disk
from freeform.engine.packing.layout import Packing
from freeform.engine.packing.plane import pack
from freeform.engine.packing.shape import pack_shape
from freeform.engine.packing.sphere import SpherePacking, pack_sphere
from freeform.engine.params import DISK_GEOMETRIES, Params, validate
from freeform.engine.quality.autotau import AutoTau, TauField, auto_tau, cached_field, shifted
from freeform.engine.quality.sphere import sphere_auto_tau

#: the parameters the frame path follows; the others need a new structure (:meth:`Model.rebuilt`)
LIVE_FIELDS = ("tau", "theta_deg", "tau_auto")


@dataclass(frozen=True, eq=False)
class Refresh:
    """Background work the live parameters call for: remake the X/PIC choices and/or optimise
    τ for a new start. Pure (it only reads ``structure``), so it runs on the builder thread."""

    structure: Structure  # the model's structure when the work was asked for
    params: Params
    restructure: bool  # a bowtie barrel wants the other of X and PIC
    optimise: bool  # auto τ has no field for this start yet
    tau: object = None  # what restructure is given: params.tau, or the live per-circle field

    def run(self, minimise: Callable | None = None) -> Refreshed:
        """Do the work (``minimise``: how auto τ's L-BFGS-B runs, see ``optimise_tau``)."""
        s = self.structure
        if self.restructure:
            tau = self.params.tau if self.tau is None else self.tau
            s = restructure(s, tau, self.params.theta)
        field = None
        if self.params.tau_auto:
            tune = sphere_auto_tau if s.is_globe else auto_tau
            field = tune(s, AutoTau(start=self.params.tau), minimise)
        return Refreshed(self, s, field)


@dataclass(frozen=True, eq=False)
class Refreshed:
    """The outcome of a :class:`Refresh`, for :meth:`Model.adopt`."""

    job: Refresh
    structure: Structure
    tau_field: TauField | None


class Model:
    """See the module docstring. Not thread-safe: one thread calls its methods (the viewer's
    render thread, or the command line); other threads only run :class:`Refresh` jobs and
    :meth:`rebuilt`, which does not change the model it is called on."""

    def __init__(
        self,
        cx: Complex | SphereComplex,
        params: Params | None = None,
        packing: Packing | None = None,
        settle: bool = True,
    ) -> None:
        self.complex = cx
        self.params = validate(params or Params())
        self.packing: Packing | SpherePacking | None = packing
        self.structure: Structure | SphereStructure | None = None
        self.design: Design | SphereDesign | None = None
        self._field: TauField | None = None  # the last optimised field (any start)
        self._wanted: Refresh | None = None
        self._restructured_at: tuple | None = None  # the parameters of the last restructure
        if settle:
            self.settle()

    def __repr__(self) -> str:
        """``<Model: 300 vertices, plane, τ 0.8, θ 72°, settled>``."""
        p = self.params
        tau = "auto" if p.tau_auto else f"{p.tau:g}"
        where = "sphere" if isinstance(self.complex, SphereComplex) else p.geometry
        state = "settled" if self.design is not None else "not settled"
        return (
            f"<Model: {self.complex.n_vertices} vertices, {where}, τ {tau}, "
            f"θ {p.theta_deg:g}°, {state}>"
        )

    # -- synchronous ------------------------------------------------------------------------

    def settle(self, on_stage: Callable[[str], None] | None = None) -> Design:
        """Run every stage the parameters need, here and now; returns the finished design.
        ``on_stage("pack")`` and ``on_stage("structure")`` are called before those stages
        run (the builder's progress indicator)."""
        p = self.params
        if isinstance(self.complex, SphereComplex):  # the sphere's own pipeline
            return self._settle_sphere(on_stage)
        if self.packing is None:
            if on_stage is not None:
                on_stage("pack")
            if p.geometry in DISK_GEOMETRIES:  # the maximal packing in the Poincaré disk
                self.packing = pack_disk(self.complex, p.solver)
            elif p.boundary == "shape":  # boundary angle sums from the drawing
                self.packing = pack_shape(self.complex)
            else:
                self.packing = pack(self.complex, p.solver)
        if self.structure is None:
            if on_stage is not None:
                on_stage("structure")
            self.structure = build_structure(
                self.complex,
                p.layers,
                packing=self.packing,
                tau=p.tau,
                theta=p.theta,
                hyperbolic=p.geometry == "disk",
            )
        self.live(p)
        for _ in range(2):  # a restructure, then (auto τ) the field for the new structure
            job = self._wanted
            if job is None:
                break
            self.adopt(job.run())
        return self.design

    def _settle_sphere(self, on_stage) -> SphereDesign:
        """A sphere complex: its balanced packing and :class:`SphereStructure` (the layers,
        solver and geometry parameters do not apply: every circle is a rosette); τ and θ are
        followed by :meth:`live` as in the plane."""
        p = self.params
        if self.packing is None:
            if on_stage is not None:
                on_stage("pack")
            self.packing = pack_sphere(self.complex)
        if self.structure is None:
            if on_stage is not None:
                on_stage("structure")
            self.structure = sphere_structure(self.complex, self.packing, p.tau, p.theta)
        self.live(p)
        if self._wanted is not None:  # auto τ: the field for this start
            self.adopt(self._wanted.run())
        return self.design

    def set(self, **changes) -> Design:
        """Change parameters and bring everything up to date (re-runs only what they touch)."""
        self._apply(self.params.with_(**changes))
        return self.settle()

    def set_complex(self, cx: Complex) -> Design:
        """Another complex: everything is built again."""
        self.complex = cx
        self.packing = self.structure = self._field = None
        return self.settle()

    def rebuilt(self, params: Params) -> Model:
        """A new, settled model of this complex at ``params``, sharing this one's packing (same
        solver) and structure (same layers too); this model is not changed (the builder thread
        calls it while the render thread draws this one)."""
        m = copy.copy(self)
        m._apply(validate(params))
        m.settle()
        return m

    def _apply(self, new: Params) -> None:
        old = self.params
        changed = (new.solver, new.geometry, new.boundary) != (
            old.solver,
            old.geometry,
            old.boundary,
        )
        if changed:
            self.packing = self.structure = self._field = None
        elif new.layers != old.layers:
            self.structure = self._field = None
        self.params = new
        self._wanted = self._restructured_at = None

    # -- per frame --------------------------------------------------------------------------

    def live(self, params: Params) -> Design:
        """The design at ``params``' τ, θ and auto τ, with the structure and field at hand:
        coordinates only, never a restructure or an optimisation (see :meth:`wanted`). Layers
        and solver are not followed here (they need :meth:`rebuilt`)."""
        s = self.structure
        if s is None:
            raise RuntimeError("Model.live before the model was settled")
        keep = {f: getattr(self.params, f) for f in ("layers", "solver", "geometry", "boundary")}
        p = self.params = dataclasses.replace(params, **keep)
        field = None
        optimise = False
        if p.tau_auto:
            opts = AutoTau(start=p.tau)
            field = cached_field(s, opts)
            if field is not None:
                self._field = field
            else:
                optimise = True
                if self._field is not None:  # the last optimum, moved to the new start
                    field = shifted(self._field, p.tau)
        if s.is_globe:  # the sphere: points3, auto τ, no X/PIC choices
            self.design = sphere_evaluate(s, p, tau_field=field, optimise=False)
            self._wanted = Refresh(s, p, False, True, None) if optimise else None
            return self.design
        self.design = evaluate(s, p, tau_field=field, optimise=False)
        # one restructure per parameters: with auto τ the new structure's own field may call
        # for the old choice again, and asking again would flip back and forth for ever
        x = bool(self.design.geometry.x_mismatch) and _key(p) != self._restructured_at
        tau = None if field is None else field.tau
        self._wanted = Refresh(s, p, x, optimise, tau) if (x or optimise) else None
        return self.design

    def wanted(self) -> Refresh | None:
        """The background work the last :meth:`live` parameters call for, or None."""
        return self._wanted

    def adopt(self, done: Refreshed, evaluate: bool = True) -> bool:
        """Take a finished :class:`Refresh`: its structure (if the X/PIC choices changed) and
        its field, then evaluate the current parameters again (the viewer passes
        ``evaluate=False``: its frame calls :meth:`live` next anyway, and ``design`` is the
        old one until then). A result computed from a structure this model no longer has is
        dropped (returns False)."""
        if done.job.structure is not self.structure:
            return False
        self.structure = done.structure
        if done.job.restructure:
            self._restructured_at = _key(done.job.params)
        if done.tau_field is not None:
            self._field = done.tau_field
        if evaluate:
            self.live(self.params)
        return True


def _key(p: Params) -> tuple:
    return (p.tau, p.theta_deg, p.tau_auto)


def design_for(cx: Complex, params: Params | None = None) -> Design:
    """The finished design of a complex at ``params`` (what the command line draws and saves)."""
    return Model(cx, params).design
