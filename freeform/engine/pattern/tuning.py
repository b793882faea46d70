"""Per-rosette tuning (paper §7): τ, α and a colour for chosen rosettes.

The paper's high-order centrepiece (its Fig. "high-order") sets τ = 0.96 and α = 0.75 by hand for
one cyclic polygon. A :class:`Tuning` lists such overrides per circle (vertex of the complex):

- ``tau`` scales that circle's cyclic polygon instead of the design's τ (or its auto-τ value).
  Every patch vertex is ``anchor + τ_owner · spoke`` (:mod:`freeform.engine.pattern.patch`), so the
  fillers around the polygon follow its new corners: the patch stays consistent by construction.
- ``alpha`` replaces the wheel star's inner-circle ratio ``cos θ / cos(θ − 2π/n)`` (paper §4.4)
  for that star only: its star points lie on the circle of radius ``α · τ · r cos(π/n)`` about
  the circle's centre. The fillers around it continue the star's own lines through the shared
  midpoints (``motifs.evaluate._apex``), so strands stay straight whatever α is; their contact
  angle there is no longer θ, which is the point of tuning.
- ``color`` paints the rosette's faces (its star and petals) in the drawing.

The tuning rides on the :class:`~freeform.engine.complex.triangulation.Complex`
(``complex.tuning``), like the keep mask and the gadgets, and is written to and read from
``complex.rosettes`` in complex and design files: ``{"VERTEX": {"tau": T, "alpha": A, "color":
"#rrggbb"}}``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from freeform.engine.errors import DesignFileError
from freeform.engine.records import frozen

#: per-rosette τ may go closer to 1 than the design's τ (the paper's centrepiece uses 0.96)
TAU_MAX = 0.99
_COLOR = re.compile(r"^#[0-9a-fA-F]{6}$")
FIELDS = ("tau", "alpha", "color")


@dataclass(frozen=True, eq=False)
class Tuning:
    """Overrides for some circles, sorted by vertex.

    vertex : (k,) int64     tuned circles, increasing
    tau    : (k,) float64   τ of each, nan where not set
    alpha  : (k,) float64   α of each, nan where not set
    color  : tuple of k     "#rrggbb" or None
    """

    vertex: np.ndarray
    tau: np.ndarray
    alpha: np.ndarray
    color: tuple

    def __len__(self) -> int:
        return len(self.vertex)

    def entry(self, v: int) -> dict[str, Any]:
        """The overrides of circle ``v`` as a dict (empty when it is not tuned)."""
        i = np.flatnonzero(self.vertex == v)
        if not len(i):
            return {}
        i = int(i[0])
        out: dict[str, Any] = {}
        if np.isfinite(self.tau[i]):
            out["tau"] = float(self.tau[i])
        if np.isfinite(self.alpha[i]):
            out["alpha"] = float(self.alpha[i])
        if self.color[i] is not None:
            out["color"] = self.color[i]
        return out

    def entries(self) -> dict[int, dict[str, Any]]:
        return {int(v): self.entry(int(v)) for v in self.vertex}

    def __eq__(self, other) -> bool:
        return isinstance(other, Tuning) and self.entries() == other.entries()

    __hash__ = None  # type: ignore[assignment]


def make_tuning(entries: dict[int, dict[str, Any]]) -> Tuning | None:
    """A Tuning from ``{vertex: {"tau": .., "alpha": .., "color": ..}}`` (values already
    checked, see :func:`check_entry`); None when nothing is tuned.

    >>> t = make_tuning({3: {"tau": 0.9}, 1: {"color": "#ff0000"}})
    >>> t.vertex.tolist(), t.entry(3), t.entry(2)
    ([1, 3], {'tau': 0.9}, {})
    """
    entries = {int(v): e for v, e in entries.items() if e}
    if not entries:
        return None
    vs = sorted(entries)
    nan = float("nan")
    return Tuning(
        vertex=frozen(np.array(vs, np.int64)),
        tau=frozen(np.array([entries[v].get("tau", nan) for v in vs], np.float64)),
        alpha=frozen(np.array([entries[v].get("alpha", nan) for v in vs], np.float64)),
        color=tuple(entries[v].get("color") for v in vs),
    )


def with_entry(t: Tuning | None, v: int, entry: dict[str, Any]) -> Tuning | None:
    """``t`` with circle ``v``'s overrides replaced by ``entry`` (empty: untuned)."""
    entries = {} if t is None else t.entries()
    entries[int(v)] = dict(entry)
    return make_tuning(entries)


def check_entry(v: int, e: Any, where: str) -> dict[str, Any]:
    """Validate one rosette's overrides; raises ValueError naming ``where.field``."""
    if not isinstance(e, dict):
        raise ValueError(f"{where}: expected an object with tau, alpha or color")
    unknown = sorted(set(e) - set(FIELDS))
    if unknown:
        raise ValueError(f"{where}.{unknown[0]}: not a rosette field (known: tau, alpha, color)")
    out: dict[str, Any] = {}
    for k in ("tau", "alpha"):
        if k not in e:
            continue
        x = e[k]
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not np.isfinite(x):
            raise ValueError(f"{where}.{k}: expected a number, got {x!r}")
        hi, closed = (TAU_MAX, True) if k == "tau" else (1.0, False)
        if not (0.0 < x < hi or (closed and x == hi)):
            rng = f"(0, {TAU_MAX}]" if k == "tau" else "(0, 1)"
            raise ValueError(f"{where}.{k}: {x:g} is outside {rng}")
        out[k] = float(x)
    if "color" in e:
        c = e["color"]
        if not isinstance(c, str) or not _COLOR.match(c):
            raise ValueError(f"{where}.color: expected '#rrggbb', got {c!r}")
        out["color"] = c.lower()
    return out


def parse_rosettes(obj: Any, n_vertices: int, boundary: np.ndarray, source: str, key: str):
    """The ``rosettes`` object of a complex or design file → Tuning or None.

    Raises :class:`DesignFileError` as ``source: key.VERTEX.field: problem``.
    """
    if obj is None:
        return None
    if not isinstance(obj, dict):
        raise DesignFileError(f'{source}: {key} must be an object {{"VERTEX": {{...}}}}')
    entries = {}
    for name, e in obj.items():
        where = f"{key}.{name}"
        try:
            v = int(name)
        except (TypeError, ValueError):
            raise DesignFileError(f"{source}: {where}: {name!r} is not a vertex index") from None
        if not 0 <= v < n_vertices:
            raise DesignFileError(
                f"{source}: {where}: no vertex {v} (the complex has {n_vertices})"
            )
        if boundary[v]:
            raise DesignFileError(f"{source}: {where}: vertex {v} is on the boundary (no rosette)")
        try:
            entries[v] = check_entry(v, e, where)
        except ValueError as err:
            raise DesignFileError(f"{source}: {err}") from None
    return make_tuning(entries)


def tuning_to_dict(t: Tuning | None) -> dict[str, dict[str, Any]]:
    """``{"VERTEX": {...}}`` for the file (JSON object keys are strings)."""
    return {} if t is None else {str(v): e for v, e in t.entries().items()}


# ----------------------------------------------------------------------------- evaluation


def tuned_tau(t: Tuning | None, tau, n_vertices: int):
    """τ with the tuned circles' overrides: ``tau`` itself (a float or (V,)) when no τ is
    tuned, else a (V,) float64 array."""
    if t is None or not np.isfinite(t.tau).any():
        return tau
    out = np.full(n_vertices, float(tau)) if np.ndim(tau) == 0 else np.array(tau, np.float64)
    ok = np.isfinite(t.tau)
    out[t.vertex[ok]] = t.tau[ok]
    return out


def alpha_per_circle(t: Tuning | None, n_vertices: int) -> np.ndarray | None:
    """(V,) float64 α override per circle (nan: the θ rule), or None when no α is tuned."""
    if t is None or not np.isfinite(t.alpha).any():
        return None
    out = np.full(n_vertices, np.nan)
    out[t.vertex] = t.alpha
    return out


def face_rosettes(structure) -> np.ndarray:
    """(G,) int64: the circle whose rosette each face of the strand arrangement belongs to (its
    star and petals: every corner of the face is a point of that circle's star), else -1.
    Cached on ``structure.derived``."""

    def make():
        st, mt = structure.strands, structure.motifs
        S = mt.n_star
        ids = st.face_ids
        star_pt = ids < 3 * S
        owner = np.where(star_pt, mt.star_owner[np.where(star_pt, ids, 0) % max(S, 1)], -1)
        fptr = st.face_ptr
        n = np.diff(fptr)
        if not len(n):
            return frozen(np.zeros(0, np.int64))
        first = owner[fptr[:-1]]
        same = np.repeat(first, n) == owner
        whole = np.add.reduceat(same.astype(np.int64), fptr[:-1]) == n
        return frozen(np.where(whole & (first >= 0), first, -1))

    return structure.derived.get(("tuning", "face_rosettes"), make)


def face_color_overrides(structure) -> tuple[np.ndarray, list[str]] | None:
    """The faces a tuned colour paints: (faces (k,) int64, "#rrggbb" per face), or None."""
    t = structure.complex.tuning
    if t is None or all(c is None for c in t.color):
        return None
    fr = face_rosettes(structure)
    colour = {int(v): c for v, c in zip(t.vertex, t.color, strict=True) if c is not None}
    faces = np.flatnonzero(np.isin(fr, list(colour)))
    return faces, [colour[int(fr[f])] for f in faces]
