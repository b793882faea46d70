"""Can the piece be made? Kerf, the smallest feature a tool makes, islands, and a report.

All lengths here are the sheet's (millimetres on a physical sheet: ``export.sheet``); the plan
(``export.cut.CutPlan``) is in world units, so every function takes the sheet's scale.

- **Kerf** (``--kerf K``): a laser's beam, a router's bit or a blade removes a strip K wide
  centred on the path it follows. For the piece to keep its drawn size, every path runs K/2
  off the material, on the waste side: out from the piece's outline, in from the edge of every
  hole (``kerf_rings``: the material grown by K/2, round at its convex corners, which is where
  a round beam's centre goes). The bands keep their drawn width; a hole's sharp inner corners
  keep a fillet of radius K/2 that no round tool avoids.
- **The smallest feature** (``--min-feature W``): a band between two holes (or between a hole
  and the piece's outline) is as wide as the distance between their outlines; one narrower than
  W breaks or burns. A hole is as large across as the diameter of the largest circle inside it
  (shapely's maximum inscribed circle); one smaller than W cannot be cut clean (a router's bit
  of diameter W does not fit). ``feature_check`` lists both, with the worst value and where
  each is; ``repair`` removes them: the smaller hole of a narrow pair gives up what lies within
  W of its neighbour, and a hole too small is left as material.
- **Islands**: material not joined to the piece's main part (the frame, when there is one) falls
  out when the holes around it are cut; a framed screen must have none.
- **The report** (``--report FILE.json``): areas (the material, its holes, inside its outline),
  the length of every layer and of what cuts through (``through``: cut and frame), the pierces
  (one per outline cut through), an estimate of the time (every path once at ``--cut-speed``,
  the engraving included; no travel, no acceleration), kerf, islands and the feature check.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from freeform.export.cut import ARC_STEPS, CutPlan, polygons_of

#: the default cutting speed of the time estimate, mm/s (a CO₂ laser through 3 mm plywood)
CUT_SPEED = 20.0
#: the repair's aim over the feature width (its buffers are polygons inside their circles, and
#: the inscribed circles are found to ``TOLERANCE`` of the width)
SLACK = 1.02
#: segments per quarter circle of the repair's buffers (a polygon within 0.5 % of its circle)
QUAD_SEGS = 8
#: the inscribed circles' tolerance, in units of the feature width
TOLERANCE = 0.01
#: how many problem places a report line names (the JSON report lists them all)
SHOWN = 5


@dataclass(frozen=True)
class Problem:
    """One place that is too thin or too small: ``value`` (the band's width or the hole's
    size across, sheet units) at ``at`` (complex, sheet units, y up)."""

    value: float
    at: complex


@dataclass(frozen=True)
class FeatureCheck:
    """The feature check at width ``width`` (sheet units): narrow bands and small holes, each
    sorted worst first."""

    width: float
    narrow: list[Problem] = field(default_factory=list)
    small: list[Problem] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.narrow and not self.small

    def line(self, unit: str = "mm") -> str:
        """One line for the terminal: the counts, the worst values and where they are."""
        if self.ok:
            return f"min feature {self.width:g} {unit}: no band narrower, no hole smaller"
        out = [f"min feature {self.width:g} {unit}:"]
        for name, probs in (("bands narrower", self.narrow), ("holes smaller", self.small)):
            if not probs:
                continue
            at = ", ".join(f"({p.at.real:.1f}, {p.at.imag:.1f})" for p in probs[:SHOWN])
            more = f" and {len(probs) - SHOWN} more" if len(probs) > SHOWN else ""
            out.append(f"{len(probs)} {name} (worst {probs[0].value:.3g} {unit}) at {at}{more};")
        return " ".join(out).rstrip(";")

    def as_dict(self) -> dict:
        def rows(probs):
            return [[round(p.at.real, 3), round(p.at.imag, 3), round(p.value, 4)] for p in probs]

        return {
            "width": self.width,
            "narrow_bands": {
                "count": len(self.narrow),
                "worst": self.narrow[0].value if self.narrow else None,
                "at": rows(self.narrow),
            },
            "small_holes": {
                "count": len(self.small),
                "worst": self.small[0].value if self.small else None,
                "at": rows(self.small),
            },
        }


# ----------------------------------------------------------------------------- islands ---


def islands(plan: CutPlan) -> int:
    """Pieces of material that fall out: every connected part but the main one (the largest:
    the frame's, when there is one)."""
    return max(len(polygons_of(plan.material)) - 1, 0)


# -------------------------------------------------------------------------------- kerf ---


def kerf_plan(plan: CutPlan, kerf: float, scale: float) -> CutPlan:
    """The plan whose outlines are the tool's path for a kerf of ``kerf`` sheet units (sheet
    units per world unit ``scale``): the material grown by half the kerf (see the module
    docstring). Engraving is left where it is: a scoring pass follows its line."""
    if kerf <= 0:
        return plan
    import shapely

    grown = shapely.buffer(plan.material, 0.5 * kerf / scale, quad_segs=ARC_STEPS)
    return replace(plan, material=_polygonal(grown))


def closed_by_kerf(plan: CutPlan, kerf: float, scale: float) -> int:
    """Holes of the piece that a kerf of ``kerf`` sheet units closes up (narrower than the
    kerf everywhere: the tool's path inside them is empty), so they are not cut at all."""
    if kerf <= 0:
        return 0
    import shapely

    holes = [shapely.Polygon(r) for g in polygons_of(plan.material) for r in g.interiors]
    if not holes:
        return 0
    inner = shapely.buffer(np.array(holes, dtype=object), -0.5 * kerf / scale)
    return int(np.count_nonzero(shapely.is_empty(inner)))


def _polygonal(geom):
    import shapely

    parts = polygons_of(geom)
    return shapely.MultiPolygon(parts) if len(parts) != 1 else parts[0]


# ----------------------------------------------------------------------- feature check ---


def _holes(plan: CutPlan) -> tuple[list, list]:
    """The holes of the material (shapely Polygons, world): the pattern's, and a region
    frame's (whose size is the frame's, not the tool's: they are never checked or changed)."""
    import shapely

    faces, frame = [], []
    for g in polygons_of(plan.material):
        for r in g.interiors:
            h = shapely.Polygon(r)
            of_frame = plan.frame_holes is not None and shapely.intersects(
                h.representative_point(), plan.frame_holes
            )
            (frame if of_frame else faces).append(h)
    return faces, frame


def feature_check(plan: CutPlan, width: float, sheet) -> FeatureCheck:
    """Bands narrower than ``width`` (sheet units) between two outlines, holes smaller than it
    across; positions on the sheet (``sheet.page``)."""
    import shapely

    w = width / sheet.scale
    holes, frame_holes = _holes(plan)
    narrow = [
        Problem(d * sheet.scale, complex(sheet.page(p)))
        for d, p in _narrow_pairs(plan, holes, frame_holes, w)
    ]
    small = []
    if holes:
        circles = shapely.maximum_inscribed_circle(holes, tolerance=TOLERANCE * w)
        radius = shapely.length(circles)
        centres = shapely.get_coordinates(shapely.get_point(circles, 0))
        for r, (x, y) in zip(radius, centres, strict=True):
            if 2 * r < w:
                small.append(Problem(2 * r * sheet.scale, complex(sheet.page(complex(x, y)))))
    return FeatureCheck(width, sorted(narrow, key=_value), sorted(small, key=_value))


def _value(p: Problem) -> float:
    return p.value


def _narrow_pairs(plan: CutPlan, holes: list, frame_holes: list, w: float) -> list:
    """(distance, midpoint) world of every pair of outlines closer than ``w``: two holes, or a
    hole and the piece's outline or a frame hole."""
    import shapely

    others = [g.exterior for g in polygons_of(plan.material)] + [h.exterior for h in frame_holes]
    rings = np.array([shapely.LinearRing(h.exterior) for h in holes] + others)
    if not len(holes):
        return []
    tree = shapely.STRtree(rings)
    i, j = tree.query(rings[: len(holes)], predicate="dwithin", distance=w)
    keep = i < j  # each pair once (the first of them a hole)
    i, j = i[keep], j[keep]
    if not len(i):
        return []
    dist = shapely.distance(rings[i], rings[j])
    lines = shapely.shortest_line(rings[i], rings[j])
    xy = shapely.get_coordinates(shapely.line_interpolate_point(lines, 0.5, normalized=True))
    return [(float(d), complex(x, y)) for d, (x, y) in zip(dist, xy, strict=True) if 0 < d < w]


def repair(plan: CutPlan, width: float, scale: float) -> CutPlan:
    """The plan with its narrow bands widened and its small holes filled (``width`` sheet
    units, ``scale`` sheet units per world unit): the holes from the largest down, each less
    what lies within ``width`` of a hole already kept, of the piece's outside or of a frame
    hole, and kept only where what remains is at least ``width`` across. It aims ``SLACK``
    over ``width``, so that the check's own tolerances pass what it leaves."""
    import shapely

    w = SLACK * width / scale
    holes, frame_holes = _holes(plan)
    solid = shapely.union_all([shapely.Polygon(g.exterior) for g in polygons_of(plan.material)])
    outside = shapely.difference(shapely.box(*solid.buffer(2 * w).bounds), solid)
    fixed = [outside, *frame_holes]
    for g in fixed:
        shapely.prepare(g)
    tree = shapely.STRtree(holes) if holes else None
    kept: dict[int, object] = {}
    for k in sorted(range(len(holes)), key=lambda k: -holes[k].area):
        h = holes[k]
        near = [g for g in fixed if shapely.dwithin(g, h, w)]
        near += [kept[m] for m in tree.query(h, predicate="dwithin", distance=w) if m in kept]
        if near:  # what lies within w of h, only: the outside's outline is long
            around = shapely.box(*h.buffer(2 * w).bounds)
            close = shapely.union_all([shapely.intersection(g, around) for g in near])
            h = shapely.difference(h, shapely.buffer(close, w, quad_segs=QUAD_SEGS))
        big = [p for p in polygons_of(h) if _across(p, w) >= w]
        if big:
            kept[k] = shapely.union_all(big)
    cut_out = shapely.union_all([*kept.values(), *frame_holes])
    return replace(plan, material=_polygonal(shapely.difference(solid, cut_out)))


def _across(p, w: float) -> float:
    """The diameter of the largest circle inside a polygon (to 1 % of ``w``)."""
    import shapely

    return 2 * float(shapely.length(shapely.maximum_inscribed_circle(p, tolerance=TOLERANCE * w)))


# ----------------------------------------------------------------------------- overlay ---

#: the overlay's circles: their radius in feature widths, and their sides
OVERLAY_RADIUS = 1.5
OVERLAY_SIDES = 24


def overlay_svg(lw, sheet, check: FeatureCheck) -> str:
    """The feature check over the outlines, as SVG on ``sheet``: the linework, then a circle
    about every narrow band (layer ``narrow``) and every small hole (layer ``small``)."""
    from freeform.export.linework import LineLayer, Linework, linework_svg

    t = np.exp(2j * np.pi * np.arange(OVERLAY_SIDES) / OVERLAY_SIDES)
    r = OVERLAY_RADIUS * check.width

    def circles(probs):
        return tuple(((p.at + r * t - sheet.offset) / sheet.scale, True) for p in probs)

    marked = Linework(
        (
            *lw.layers,
            LineLayer("narrow", circles(check.narrow)),
            LineLayer("small", circles(check.small)),
        )
    )
    return linework_svg(marked, sheet, f"freeform rosettes: {check.line(sheet.unit)}")


# ------------------------------------------------------------------------------ report ---


def report(plan: CutPlan, lw, sheet, kerf: float, speed: float, check: FeatureCheck | None):
    """The JSON report (a dict) of a plan written as linework ``lw`` on ``sheet``."""
    import shapely

    s = sheet.scale
    unit = sheet.unit
    outline_area = sum(shapely.Polygon(g.exterior).area for g in polygons_of(plan.material))
    lengths = {g.name: round(g.length() * s, 3) for g in lw.layers}
    through = sum(v for k, v in lengths.items() if k != "engrave")  # cut through the sheet
    out = {
        "unit": unit,
        "sheet": [sheet.width, sheet.height],
        "scale": s,
        "areas": {
            "material": plan.material.area * s * s,
            "holes": (outline_area - plan.material.area) * s * s,
            "outline": outline_area * s * s,
        },
        "outlines": {g.name: g.count for g in lw.layers},
        "length": {**lengths, "through": round(through, 3)},
        "pierces": sum(g.count for g in lw.layers if g.name != "engrave"),
        "speed": speed,
        "time_s": round(sum(lengths.values()) / speed, 1),
        "kerf": kerf,
        "islands": islands(plan),
    }
    if check is not None:
        out["min_feature"] = check.as_dict()
    return out
