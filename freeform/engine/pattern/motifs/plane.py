"""The one planar primitive the motif passes share (points as complex numbers)."""

from __future__ import annotations

import numpy as np


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """z of the cross product of a and b taken as plane vectors (> 0: b is to the left of a)."""
    return (np.conj(a) * b).imag
