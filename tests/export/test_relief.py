"""The printed relief (``export.relief``): watertight, its volume the bands' area times their
height (the weave's bumps cancel along a strand), its size the sheet's, and woven: at every
crossing the over band stands above the top and the under band dips below it."""

from __future__ import annotations

import io

import numpy as np
import pytest
import shapely

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design
from freeform.export.cut import cut_plan, polygons_of
from freeform.export.linework import cut_linework
from freeform.export.relief import WEAVE_REACH
from freeform.export.workshop import Physical, linework_sheet
from freeform.render.scene.compose import stroke_style
from freeform.render.style.look import Look
from freeform.render.style.resolved import resolve_style

trimesh = pytest.importorskip("trimesh")
pytest.importorskip("manifold3d")


@pytest.fixture(scope="module")
def design():
    return build_design(delaunay(40, 8, "blue"))


def _relief(design, look, size=(200.0, 200.0), **sizes):
    from freeform.export.relief import Relief, relief_mesh

    style = resolve_style(look, design.structure)
    plan = cut_plan(design, style)
    sheet = linework_sheet(cut_linework(plan), style.look, physical=Physical(size))
    return relief_mesh(design, style, sheet, Relief(**sizes), plan), plan, sheet, style


@pytest.mark.parametrize(
    "look, sizes, rtol",
    [
        (Look(style="lines", finish="none"), {"height": 2.0}, 1e-6),  # flat: exact
        (Look(style="interlaced", finish="none"), {"height": 3.0, "weave": 0.0}, 1e-6),
        (Look(style="interlaced", finish="none"), {"height": 3.0}, 0.03),  # woven
        (Look(style="interlaced", finish="frame", frame="rect"), {"height": 3.0}, 0.03),
        (Look(style="interlaced", finish="frame"), {"height": 3.0, "base": 1.0}, 0.03),
    ],
)
def test_watertight_and_the_volume_of_the_bands(design, look, sizes, rtol) -> None:
    mesh, plan, sheet, _ = _relief(design, look, **sizes)
    assert mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0
    area = plan.material.area * sheet.scale**2  # mm²
    expected = area * sizes["height"]
    base = sizes.get("base", 0.0)
    if base:  # the plate fills the piece's outline
        outline = sum(shapely.Polygon(g.exterior).area for g in polygons_of(plan.material))
        expected += outline * sheet.scale**2 * base
    assert abs(mesh.volume - expected) < rtol * expected, (mesh.volume, expected)


def test_dimensions_from_the_physical_size(design) -> None:
    mesh, _, _, _ = _relief(
        design, Look(style="interlaced", finish="frame"), (150.0, 100.0), height=4.0, base=1.0
    )
    lo, hi = mesh.bounds
    assert lo[2] == pytest.approx(0.0, abs=1e-9)
    # the piece fitted to the page: its constraining side is the page's, the other within it
    span = hi[:2] - lo[:2]
    assert np.isclose(span, (150.0, 100.0), rtol=1e-6).any() and (span <= (150.0, 100.0)).all()
    assert lo[0] >= -1e-9 and lo[1] >= -1e-9
    # the plate, the bands and half the weave's depth (a third of the height) over a crossing
    # (its top's points lie every half band-width: at most a few hundredths of the depth low)
    assert hi[2] == pytest.approx(1.0 + 4.0 + 0.5 * 4.0 / 3.0, abs=0.03 * 4.0 / 3.0)
    data = mesh.export(file_type="stl")
    back = trimesh.load(io.BytesIO(data), file_type="stl")
    assert back.is_watertight and back.volume == pytest.approx(mesh.volume, rel=1e-6)


def _top(mesh, xy: np.ndarray) -> np.ndarray:
    """The height of the mesh's upper surface above each point ``(n, 2)`` (mm; NaN off it):
    the highest of the upward faces over it, by barycentric coordinates."""
    tri = mesh.triangles[mesh.face_normals[:, 2] > 1e-6]
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    d = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1])
    out = np.full(len(xy), np.nan)
    for k, p in enumerate(xy):
        u = ((b[:, 0] - p[0]) * (c[:, 1] - p[1]) - (c[:, 0] - p[0]) * (b[:, 1] - p[1])) / d
        v = ((c[:, 0] - p[0]) * (a[:, 1] - p[1]) - (a[:, 0] - p[0]) * (c[:, 1] - p[1])) / d
        w = 1 - u - v
        inside = (u >= -1e-9) & (v >= -1e-9) & (w >= -1e-9)
        if inside.any():
            z = u[inside] * a[inside, 2] + v[inside] * b[inside, 2] + w[inside] * c[inside, 2]
            out[k] = z.max()
    return out


def test_woven_at_the_crossings(design) -> None:
    height, depth = 3.0, 1.2
    look = Look(style="interlaced", finish="none")
    mesh, plan, sheet, style = _relief(design, look, height=height, weave=depth)
    w = stroke_style(design, style).half_width
    pieces, _ = design.strand_listing()
    reach = WEAVE_REACH * w
    probes = {"over": ([], []), "under": ([], [])}  # points just off the other band, heights
    for x in design.crossings():
        c = complex(*x["point"])
        ahead = {}
        for role in ("over", "under"):
            pts, closed = pieces[x[role][0]]
            i = x[role][1]
            if closed or 0 < i < len(pts) - 1:
                a = pts[(i + 1) % len(pts)] - c
                ahead[role] = a / abs(a)
        if len(ahead) < 2:
            continue
        # along one band, the other band's edge is w / sin(angle) away: a half-width beyond
        sin = abs((ahead["over"].conjugate() * ahead["under"]).imag)
        d = w / sin + 0.5 * w
        if d >= reach:
            continue
        bump = 0.5 * depth * np.cos(0.5 * np.pi * d / reach) ** 2
        for role, sign in (("over", 1.0), ("under", -1.0)):
            probes[role][0].append(c + d * ahead[role])
            probes[role][1].append(height + sign * bump)
    assert all(len(p) > 20 for p, _ in probes.values())

    def top(zs):
        p = sheet.page(np.asarray(zs))
        return _top(mesh, np.c_[p.real, p.imag])

    # the top is flat between points every half band-width along a band's sides: its bump is
    # a few hundredths of the depth under the cos² curve between them
    tol = 0.05 * depth
    centre = top([complex(*x["point"]) for x in design.crossings()])
    assert np.allclose(centre, height + depth / 2, atol=tol)  # the over band, raised
    # just off the other band, along each band: the over band up and the under band down
    # by the bump there (both whole strands, no other band reaches these points)
    for role, (zs, expected) in probes.items():
        assert np.allclose(top(zs), expected, atol=tol), role


def test_3mf_holds_the_same_solid(design) -> None:
    from freeform.export.relief import relief_bytes

    mesh, _, _, _ = _relief(design, Look(style="interlaced", finish="none"), height=2.0)
    back = trimesh.load(io.BytesIO(relief_bytes(mesh, ".3mf")), file_type="3mf", force="mesh")
    assert back.is_watertight and back.volume == pytest.approx(mesh.volume, rel=1e-6)
