"""What every SVG writer of ``export`` shares: the namespaces and the number formatter that keeps
the text deterministic (``export.svg``, the pictures; ``export.linework``, the workshop's
paths), kept below both so that neither imports the other."""

from __future__ import annotations

import numpy as np

INKSCAPE_NS = "http://www.inkscape.org/namespaces/inkscape"
XLINK_NS = "http://www.w3.org/1999/xlink"


def number_format(scale: float):
    """A number formatter with about 1e-6 of ``scale`` resolution (deterministic text)."""
    digits = max(0, int(np.ceil(-np.log10(max(scale, 1e-300) * 1e-6))))

    def f(v: float) -> str:
        text = f"{v:.{digits}f}"
        if "." in text:
            text = text.rstrip("0").rstrip(".")
        return "0" if text in ("-0", "") else text

    return f


__all__ = ["INKSCAPE_NS", "XLINK_NS", "number_format"]
