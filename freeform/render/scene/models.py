"""Pictures of the hyperbolic plane: a hyperbolic design (``--geometry disk``) drawn in the
Klein disk, the upper half-plane or the band instead of the Poincaré disk (``Look.model``).

The design's point table is Poincaré points, and its drawing subdivides every segment along its
geodesic (``render.scene.geodesic``); a model maps that whole virtual table point by point
(``engine.pattern.hyperbolic.lorentz``), so the pieces follow the model's geodesics too: straight
chords in the Klein disk, semicircles and vertical lines in the half-plane. Band widths follow the
picture's local scale |f′| at every point (the geometric mean of the two principal scales in the
Klein disk, which is not conformal), so a band keeps its width in the hyperbolic plane.
"""

from __future__ import annotations

import numpy as np

from freeform.engine.pattern.hyperbolic.lorentz import (
    band_of_poincare,
    half_plane_of_poincare,
    klein_of_poincare,
)


def _klein_scale(z):
    s = np.abs(z) ** 2
    return 2 * np.sqrt(np.maximum(1 - s, 0.0)) / (1 + s) ** 1.5


#: name → (the map of Poincaré points, its local scale)
MAPS = {
    "klein": (klein_of_poincare, _klein_scale),
    "half-plane": (half_plane_of_poincare, lambda z: 2 / np.abs(1 - z) ** 2),
    "band": (band_of_poincare, lambda z: (2 / np.pi) / np.abs(1 - z * z)),
}


def model_map(model: str):
    """The map of Poincaré points (..., complex) to the picture ``model``, or None for the
    Poincaré disk itself."""
    return MAPS[model][0] if model in MAPS else None


def model_scale(model: str, z: np.ndarray) -> np.ndarray:
    """(...,) the picture's local scale at Poincaré points z (1 in the Poincaré disk)."""
    return MAPS[model][1](z) if model in MAPS else np.ones(np.shape(z))
