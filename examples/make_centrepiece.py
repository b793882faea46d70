"""Builds examples/centrepiece-16.json: the paper's hand-tuned 16-fold centrepiece (§7, its
"high-order" figure: τ = 0.96, α = 0.75 for the big rosette).

The complex: a centre with rings of 8k points at radius k (k = 1 … RINGS), each ring turned by
half a step against the one inside it, triangulated by Delaunay. The centre has degree 8, so its
circle gets a 16-gon and a 16-fold rosette; away from it the rings look like a hexagonal lattice
(a ring of 8k points meets the next one, of 8k + 8, in mostly degree-6 vertices), giving the
12-fold rosettes (and a few 10- and 14-fold ones) that surround the paper's centrepiece.

Run from the repository root:  python examples/make_centrepiece.py
"""

import json
import sys
from pathlib import Path

import numpy as np
from scipy.spatial import Delaunay

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from freeform.engine.complex import make_complex  # noqa: E402
from freeform.engine.designfile import complex_to_dict  # noqa: E402

RINGS = 6
OUT = Path(__file__).with_name("centrepiece-16.json")


def ring_points(rings: int = RINGS) -> np.ndarray:
    pts = [(0.0, 0.0)]
    for k in range(1, rings + 1):
        n = 8 * k
        a = (np.arange(n) + 0.5 * (k % 2)) * (2 * np.pi / n)
        pts += list(zip(k * np.cos(a), k * np.sin(a), strict=True))
    return np.array(pts)


def main() -> None:
    pts = ring_points()
    cx = make_complex(Delaunay(pts).simplices, pts)
    assert cx.topology.degree[0] == 8, "the centre must have degree 8"
    c = complex_to_dict(cx)
    c["rosettes"] = {"0": {"tau": 0.96, "alpha": 0.75, "color": "#8c1c24"}}
    doc = {
        "description": (
            "The paper's hand-tuned 16-fold centrepiece (section 7): vertex 0 has degree 8 and "
            "a ring of neighbours, so its rosette has 16 points; complex.rosettes tunes it to "
            "tau 0.96, alpha 0.75. Made by examples/make_centrepiece.py. Try: freeform render "
            "--complex examples/centrepiece-16.json -o centrepiece.png"
        ),
        "complex": c,
        "params": {"layers": 2},
    }
    tmp = OUT.with_suffix(".tmp")
    tmp.write_text(json.dumps(doc, separators=(",", ":")) + "\n", encoding="utf-8")
    tmp.replace(OUT)


if __name__ == "__main__":
    main()
