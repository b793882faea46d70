"""Motifs (paper §3, §4.4): wheel stars in cyclic polygons, PIC in the fillers.

Combinatorics first, coordinates second. :func:`build_motifs` decides, once, which polygons are
drawn, which segment joins which point, and collects every quantity that is linear in τ (edge
midpoints, chords, edge vectors) as rows of one sparse matrix over the patch's vertex instances.
:func:`evaluate` then computes every coordinate for a (τ, θ) in a few vectorised passes: the
linear quantities (one fused multiply-add for a global τ, a sparse product for per-circle τ),
the star points (a line-circle intersection per star point), the star crossings and the filler
apexes (a ray-ray intersection per filler corner). The passes run over chunks of whole polygons
so that their temporaries stay in cache: at 10^4 rosettes that halves the time.

Wheel star. For edge j of the n-gon P with midpoints m, the star point x_j is where the
perpendicular bisector of the chord m_{j-1} m_{j+1} meets the circle of radius α · r_in about the
circle centre, on m_j's side; segments x_j–m_{j-1} and x_j–m_{j+1}. r_in = τ r cos(π/n) (the
paper's r cos(π/2k) is for the unscaled circle). α is exact, not the paper's Eqn 2: in a regular
n-gon the line from m_{j+1} to x_j meets the edge at the contact angle θ iff

    cos θ = α cos(θ - 2π/n),   i.e.   α = cos θ / cos(θ - 2π/n)

(paper §4.4; Eqn 2 gives 0.412 for n = 10, θ = 72°, where this gives 0.382 = PIC's second
intersection). Stars whose line misses the circle fall back to the foot of the perpendicular.

PIC fillers. Each filler edge has two rays from its midpoint, one leaning toward each end. Across
an edge shared with a cyclic polygon they continue the two star lines that meet at that
midpoint (so strands run straight through it); across any other edge they make angle θ with it.
The apex of a corner is where the ray of the edge ending there meets the ray of the edge starting
there. *Fallback*: if those rays do not meet ahead of both midpoints, meet outside the filler's
kernel, or would make the filler's motif cross itself, the apex is put at the centroid of the
triangle (midpoint, corner, midpoint), which lies inside a convex corner and inside its sector;
such fillers are counted (``broken_fillers``), and their strands bend at those midpoints instead
of running straight. Self-crossing is judged first by a cheap sufficient rule (the motif
star-shaped about the mean of its apexes) and, for the few fillers that rule rejects, exactly
(every apex inside the filler, no two segments crossing), which keeps most of them straight.
Where a fallback remains, its apex is then moved, if the motif stays sound, onto one of its two
rays (the star's continued line first), so that one of its two strands runs straight.

Layout of the package (each module imports only the ones above it, and the planar primitives of
:mod:`freeform.engine.geometry`):

- ``tables``    the records: :class:`Motifs` (combinatorics, fixed per structure) and
                :class:`MotifGeometry` (the point table for one (τ, θ))
- ``xcross``    the bowtie barrels and their perfect X (:class:`XCross`, :func:`x_overlap`)
- ``chunks``    runs of whole polygons for the per-frame passes (:class:`StarChunk`,
                :class:`FillChunk`)
- ``build``     :func:`build_motifs`: what is drawn, the segments, the linear rows
- ``evaluate``  :func:`evaluate`: the per-frame path (linear rows, star points, apexes)
"""

from freeform.engine.pattern.motifs.build import build_motifs
from freeform.engine.pattern.motifs.chunks import CHUNK, FillChunk, StarChunk
from freeform.engine.pattern.motifs.evaluate import (
    LinearCache,
    alpha,
    evaluate,
    linear_cache,
    linear_values,
)
from freeform.engine.pattern.motifs.tables import MotifGeometry, Motifs
from freeform.engine.pattern.motifs.xcross import XCross, x_crossings, x_overlap

__all__ = [
    "CHUNK",
    "FillChunk",
    "LinearCache",
    "MotifGeometry",
    "Motifs",
    "StarChunk",
    "XCross",
    "alpha",
    "build_motifs",
    "evaluate",
    "linear_cache",
    "linear_values",
    "x_crossings",
    "x_overlap",
]
