"""The finish of a freeform design's edge, checked on renders.

- ``rosettes``: no drawn pixel outside the whole-rosette region. The region is rasterised here
  independently of ``engine.pattern.finish.rosettes``: the star and petal faces of the whole
  rosettes filled as polygons (PIL), the holes of their union filled by a flood from the image
  border;
- every band end is closed: no pixel of band fill touches the background without an outline
  (or other) pixel between, in either finish, while the unpared drawing does have open ends;
- the pared strands are pieces of the structure's strands and keep straight where it does.
"""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image, ImageDraw
from scipy import ndimage

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design
from freeform.engine.pattern.finish.rosettes import pare_to_rosettes, whole_rosette_faces
from freeform.export.png import render_image
from freeform.render.scene.compose import composition_for, drawing_bounds, image_margin
from freeform.render.scene.records import to_uint8
from freeform.render.scene.view import fit_view
from freeform.render.style.look import Look
from freeform.render.style.palettes import palette

SIZE = 700


@pytest.fixture(scope="module", params=[(90, 5, "blue"), (160, 21, "blue")])
def unseen(request):
    """Designs the other render tests do not use (blue-noise points: uniform ones make tiny
    rosettes that clog with bands of one global width, where a face's hole is narrower than two
    outlines; ``--band-width local`` is not done yet)."""
    n, seed, sampler = request.param
    return build_design(delaunay(n, seed, sampler))


def _view(design, look, size=SIZE):
    scene = composition_for(design, look).scene(design)
    layer = scene.layers[0]
    return fit_view(
        drawing_bounds(design, look), (size, size), image_margin(design, look), layer.pad_px()
    )


def test_most_rosettes_are_whole(unseen) -> None:
    s = unseen.structure
    p = pare_to_rosettes(s)
    assert len(p.rosettes) >= 0.7 * s.kept.sum()
    assert set(p.rosettes.tolist()) <= set(np.flatnonzero(s.kept).tolist())


def test_nothing_is_drawn_outside_the_whole_rosettes(ctx, unseen) -> None:
    look = Look(style="lines", line_width=0.12, fill_faces=False)
    img = render_image(unseen, look, (SIZE, SIZE), ctx=ctx)
    view = _view(unseen, look)
    st = unseen.structure.strands
    anchor, _ = whole_rosette_faces(unseen.structure)
    z = unseen.geometry.points
    mask = Image.new("L", (SIZE, SIZE), 0)
    draw = ImageDraw.Draw(mask)
    for g in np.flatnonzero(anchor):
        q = z[st.face_ids[st.face_ptr[g] : st.face_ptr[g + 1]]]
        px = view.world_to_pixel(np.c_[q.real, q.imag])
        draw.polygon([tuple(p) for p in px], fill=255)
    region = np.asarray(mask) > 0
    outside = ~region
    # holes of the union (the small stars between rosettes) belong to it
    lab, _ = ndimage.label(outside)
    border = np.unique(np.r_[lab[0], lab[-1], lab[:, 0], lab[:, -1]])
    region |= outside & ~np.isin(lab, border[border > 0])
    grow = int(np.ceil(0.5 * look.line_width * _ell(unseen) * view.scale)) + 2
    near = ndimage.binary_dilation(region, iterations=grow)
    bg = to_uint8(palette(look.palette).background)[:3]
    drawn = np.abs(img[..., :3].astype(int) - bg).max(axis=-1) > 8
    assert drawn[region].mean() > 0.05  # the control: the lines are there
    assert not (drawn & ~near).any(), f"{(drawn & ~near).sum()} pixels outside the rosettes"
    # and the unpared drawing does reach outside (the fringe this finish removes)
    img0 = render_image(
        unseen, Look(style="lines", finish="none"), (SIZE, SIZE), ctx=ctx, view=view
    )
    drawn0 = np.abs(img0[..., :3].astype(int) - bg).max(axis=-1) > 8
    assert (drawn0 & ~near).sum() > 50


def _ell(design):
    from freeform.render.scene.compose import ell

    return ell(design)


@pytest.mark.parametrize("finish", ["rosettes", "none"])
def test_every_band_end_is_closed(ctx, unseen, finish) -> None:
    """Exact band-fill pixels never touch exact background pixels: an outline lies between
    (across an end, along the sides, in the gap at a crossing)."""
    look = Look(style="interlaced", fill_faces=False, finish=finish, outline=0.06)
    x0, y0, x1, y1 = unseen.bounds()
    n = int(min(2000, 18 * max(x1 - x0, y1 - y0) / _ell(unseen)))  # about 18 px per ℓ
    img = render_image(unseen, look, (n, n), ctx=ctx)[..., :3].astype(int)
    pal = palette(look.palette)
    fill = np.all(np.abs(img - to_uint8(pal.band_fills[0])[:3]) <= 2, axis=-1)
    bg = np.all(np.abs(img - to_uint8(pal.background)[:3]) <= 2, axis=-1)
    assert fill.mean() > 0.05 and bg.mean() > 0.05  # the control
    near_bg = ndimage.binary_dilation(bg, structure=np.ones((3, 3), bool))
    assert not (fill & near_bg).any(), f"{(fill & near_bg).sum()} band pixels touch the ground"


def test_pared_strands_are_pieces_of_the_strands(unseen) -> None:
    s = unseen.structure
    st = s.strands
    p = pare_to_rosettes(s)
    assert np.array_equal(p.ids, st.ids[p.source])
    # every step of a piece is a segment of the structure's strands
    segs = set()
    for i in range(st.n_strands):
        ids = st.ids[st.ptr[i] : st.ptr[i + 1]].tolist()
        ring = ids + ids[:1] if st.closed[i] else ids
        segs |= {frozenset(e) for e in zip(ring[:-1], ring[1:], strict=True)}
    for i in range(len(p.closed)):
        ids = p.ids[p.ptr[i] : p.ptr[i + 1]].tolist()
        ring = ids + ids[:1] if p.closed[i] else ids
        assert all(frozenset(e) in segs for e in zip(ring[:-1], ring[1:], strict=True))
    # every kept crossing's vertices are vertices of the pieces it names
    for w in (p.over, p.under):
        assert np.all(w[:, 1] < np.diff(p.ptr)[w[:, 0]])
    ov = p.ids[p.ptr[p.over[:, 0]] + p.over[:, 1]]
    un = p.ids[p.ptr[p.under[:, 0]] + p.under[:, 1]]
    assert np.array_equal(ov, un)
