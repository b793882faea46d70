"""Helpers for image invariants in the render tests (pure numpy, no GL)."""

from __future__ import annotations

import numpy as np


def seg_distance(px: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance of points ``px (..., 2)`` to the segment a–b (float64)."""
    ab = b - a
    t = np.clip(((px - a) @ ab) / max(float(ab @ ab), 1e-300), 0.0, 1.0)
    return np.linalg.norm(px - (a + t[..., None] * ab), axis=-1)


def butt_distance(px: np.ndarray, a: np.ndarray, b: np.ndarray, trim: float = 0.0) -> np.ndarray:
    """Distance of ``px (..., 2)`` to the line a–b where it projects inside the segment
    shortened by ``trim`` at both ends, inf elsewhere (the core of a butt-capped stroke)."""
    ab = b - a
    length = max(float(np.hypot(*ab)), 1e-300)
    t = ((px - a) @ ab) / length
    d = np.abs((px - a) @ np.array([-ab[1], ab[0]])) / length
    return np.where((t >= trim) & (t <= length - trim), d, np.inf)


def pixel_centres(width: int, height: int) -> np.ndarray:
    """``(H, W, 2)`` array-pixel centres (u right, v down)."""
    v, u = np.mgrid[0:height, 0:width] + 0.5
    return np.stack([u, v], axis=-1)


def flat_core(image: np.ndarray, mask: np.ndarray, tol: int = 4) -> tuple[bool, int]:
    """Whether the pixels under ``mask`` all lie within ``tol`` levels of their median; and the
    largest deviation (the translucent-line invariant)."""
    vals = image[mask].astype(int)
    med = np.median(vals, axis=0)
    dev = int(np.abs(vals - med).max()) if len(vals) else 0
    return dev <= tol, dev


def over(bg, fg, alpha: float) -> np.ndarray:
    """Straight-alpha "over" of colour ``fg`` with coverage·alpha ``alpha`` on opaque ``bg``."""
    return np.asarray(bg, float) * (1 - alpha) + np.asarray(fg, float) * alpha
