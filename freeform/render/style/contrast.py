"""How different two colours look: CIEDE2000 between sRGB colours.

A palette is readable when every pair of colours that meet in a drawing is told apart at a
glance; ΔE2000 ≈ 1 is a just noticeable difference, and 10 a plain one. The formula is the CIE's
ΔE00 as set out by Sharma, Wu and Dalal, "The CIEDE2000 color-difference formula:
implementation notes, supplementary test data, and mathematical observations" (Color Research
and Application 30(1), 2005), with k_L = k_C = k_H = 1; colours go from sRGB (IEC 61966-2-1)
through CIE XYZ to CIELAB under the D65 white.
"""

from __future__ import annotations

import numpy as np

#: linear sRGB → XYZ (D65): IEC 61966-2-1's matrix to seven places (the inverse of the one
#: ``palettes.lab_to_rgb`` uses, so that a colour goes there and back unchanged)
_SRGB_TO_XYZ = np.array(
    [
        [0.4124564, 0.3575761, 0.1804375],
        [0.2126729, 0.7151522, 0.0721750],
        [0.0193339, 0.1191920, 0.9503041],
    ]
)
#: the D65 white point, Y = 1
_D65 = np.array([0.95047, 1.0, 1.08883])


def hex_to_lab(color: str) -> np.ndarray:
    """(3,) CIELAB (L*, a*, b*) of an sRGB hex colour ``#rrggbb`` (alpha, if any, ignored)."""
    h = color.lstrip("#")
    rgb = np.array([int(h[i : i + 2], 16) for i in (0, 2, 4)], dtype=np.float64) / 255.0
    return srgb_to_lab(rgb)


def srgb_to_lab(rgb: np.ndarray) -> np.ndarray:
    """(..., 3) CIELAB of (..., 3) sRGB values in [0, 1]."""
    rgb = np.asarray(rgb, dtype=np.float64)
    lin = np.where(rgb <= 0.04045, rgb / 12.92, ((rgb + 0.055) / 1.055) ** 2.4)
    xyz = lin @ _SRGB_TO_XYZ.T / _D65
    eps, kappa = 216.0 / 24389.0, 24389.0 / 27.0
    f = np.where(xyz > eps, np.cbrt(xyz), (kappa * xyz + 16.0) / 116.0)
    fx, fy, fz = f[..., 0], f[..., 1], f[..., 2]
    return np.stack([116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)], axis=-1)


def delta_e2000(lab1: np.ndarray, lab2: np.ndarray) -> np.ndarray:
    """(...,) CIEDE2000 difference of (..., 3) CIELAB colours (Sharma et al. 2005, eqs. 1–22).

    One formula, kept whole so that it reads against the paper's numbered equations.

    >>> round(float(delta_e2000([50.0, 2.6772, -79.7751], [50.0, 0.0, -82.7485])), 4)
    2.0425
    """
    L1, a1, b1 = np.moveaxis(np.asarray(lab1, dtype=np.float64), -1, 0)
    L2, a2, b2 = np.moveaxis(np.asarray(lab2, dtype=np.float64), -1, 0)
    # eqs. 2–7: a* stretched by G where colours are near grey, then C' and h' (degrees)
    c_bar = 0.5 * (np.hypot(a1, b1) + np.hypot(a2, b2))
    g = 0.5 * (1.0 - np.sqrt(c_bar**7 / (c_bar**7 + 25.0**7)))
    a1p, a2p = (1.0 + g) * a1, (1.0 + g) * a2
    c1p, c2p = np.hypot(a1p, b1), np.hypot(a2p, b2)
    h1p = np.where(c1p == 0, 0.0, np.degrees(np.arctan2(b1, a1p)) % 360.0)
    h2p = np.where(c2p == 0, 0.0, np.degrees(np.arctan2(b2, a2p)) % 360.0)
    # eqs. 8–11: the differences, the hue difference taken the short way round
    d_lp = L2 - L1
    d_cp = c2p - c1p
    dh = h2p - h1p
    dh = np.where(dh > 180.0, dh - 360.0, np.where(dh < -180.0, dh + 360.0, dh))
    dh = np.where(c1p * c2p == 0, 0.0, dh)
    d_hp = 2.0 * np.sqrt(c1p * c2p) * np.sin(np.radians(0.5 * dh))
    # eqs. 12–14: the means, the mean hue also the short way round
    l_bar = 0.5 * (L1 + L2)
    cp_bar = 0.5 * (c1p + c2p)
    hsum = h1p + h2p
    far = np.abs(h1p - h2p) > 180.0
    hp_bar = np.where(far, np.where(hsum < 360.0, hsum + 360.0, hsum - 360.0), hsum) * 0.5
    hp_bar = np.where(c1p * c2p == 0, hsum, hp_bar)
    # eqs. 15–21: the weighting functions and the rotation term of the blue region
    t = (
        1.0
        - 0.17 * np.cos(np.radians(hp_bar - 30.0))
        + 0.24 * np.cos(np.radians(2.0 * hp_bar))
        + 0.32 * np.cos(np.radians(3.0 * hp_bar + 6.0))
        - 0.20 * np.cos(np.radians(4.0 * hp_bar - 63.0))
    )
    d_theta = 30.0 * np.exp(-(((hp_bar - 275.0) / 25.0) ** 2))
    r_c = 2.0 * np.sqrt(cp_bar**7 / (cp_bar**7 + 25.0**7))
    s_l = 1.0 + 0.015 * (l_bar - 50.0) ** 2 / np.sqrt(20.0 + (l_bar - 50.0) ** 2)
    s_c = 1.0 + 0.045 * cp_bar
    s_h = 1.0 + 0.015 * cp_bar * t
    r_t = -np.sin(np.radians(2.0 * d_theta)) * r_c
    # eq. 22
    dl, dc, dhh = d_lp / s_l, d_cp / s_c, d_hp / s_h
    return np.sqrt(dl**2 + dc**2 + dhh**2 + r_t * dc * dhh)


def hex_delta_e(c1: str, c2: str) -> float:
    """CIEDE2000 between two sRGB hex colours."""
    return float(delta_e2000(hex_to_lab(c1), hex_to_lab(c2)))
