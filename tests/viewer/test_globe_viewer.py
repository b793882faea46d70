"""The viewer's globe: the window's picture of a sphere design is the headless render of the
same view; the globe camera's drag, zoom, spin and fit; sphere sources in the builder and in a
playlist folder mixed with plane and disk designs."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from viewer_support import read

from freeform.engine.params import Params
from freeform.render.globe.view import GlobeView
from freeform.render.style.look import Look
from freeform.viewer import camera as cam
from freeform.viewer.globe import GlobeBounds, GlobeCamera, fit_bounds

SPHERE = ["--complex", "sphere", "--points", "60"]


def _sphere_design(points: int = 60):
    from freeform.engine.design.sphere import sphere_design
    from freeform.sources import Source, load_globe

    return sphere_design(load_globe(Source(complex="sphere", points=points)), Params())


def test_the_window_shows_the_headless_render_of_the_same_view(view, tmp_path, ctx) -> None:
    from freeform.render.globe.draw import globe_straight, render_globe

    r = view(*SPHERE, "--size", "320x240", "--no-ui", "--frames", "2", "--screenshot", "g.png")
    assert r.returncode == 0, r.stderr
    shot = read(tmp_path / "g.png")
    d = _sphere_design()
    look = Look()
    gv = GlobeCamera(margin=look.margin).view((320, 240))
    ref = render_globe(
        d.structure.strands,
        d.geometry.points3,
        look,
        gv,
        ctx=ctx,
        straight=globe_straight(d.structure),
    )[..., :3]
    diff = np.abs(shot.astype(int) - ref.astype(int)).max(axis=2)
    assert np.percentile(diff, 99.5) <= 4 and diff.mean() < 0.5, (diff.mean(), diff.max())
    bg = ref[0, 0].astype(int)
    assert (np.abs(ref.astype(int) - bg).max(axis=2) > 40).mean() > 0.2  # a globe is there


def test_a_drag_turns_the_point_under_the_cursor_along_with_it() -> None:
    c = GlobeCamera()
    size = (400, 400)
    v0 = c.view(size)
    front = v0.rotation.T @ np.array([0.0, 0.0, 1.0])  # the world point at the centre
    c2 = cam.pan(c, (12.0, 0.0), size)
    (px,), _ = c2.view(size).project(front[None])
    (p0,), _ = v0.project(front[None])
    # it moves right with the drag (to second order in the angle)
    assert px[0] - p0[0] == pytest.approx(12.0, rel=2e-3)
    assert px[1] == pytest.approx(p0[1], abs=1e-9)
    m = c2.view(size).rotation
    assert np.allclose(m @ m.T, np.eye(3), atol=1e-12) and not c2.fitted


def test_zoom_spin_and_fit() -> None:
    c = GlobeCamera()
    z = cam.zoom_about(c, (300, 200), (10.0, 10.0), 2.0)
    assert z.view((300, 200)).radius_px == pytest.approx(2 * c.view((300, 200)).radius_px)
    assert cam.zoom_about(c, (300, 200), (0, 0), 1e9).zoom == pytest.approx(8.0)
    s = c.spun(30.0)  # 30 s of the exhibition's spin
    axis = np.array([0.0, 0.0, 1.0])
    assert np.allclose(s.view((8, 8)).rotation @ axis, c.view((8, 8)).rotation @ axis)
    a = math.acos(np.clip(np.trace(s.matrix() @ c.matrix().T) / 2 - 0.5, -1, 1))
    from freeform.viewer.globe import SPIN_DEG_PER_S

    assert a == pytest.approx(math.radians(30.0 * SPIN_DEG_PER_S))
    f = cam.fit(GlobeBounds((-1.0, -1.0, 1.0, 1.0)), (640, 400), 0.04, 200.0)
    v = f.view((640, 400))
    assert isinstance(v, GlobeView) and v.center_px[0] == pytest.approx(200 + 220)
    assert v.radius_px == pytest.approx(0.46 * 400)


def test_fit_bounds_tell_a_globe_from_a_plane_design() -> None:
    from freeform.engine.complex.generators import hex_lattice
    from freeform.engine.model import design_for

    assert isinstance(fit_bounds(_sphere_design(), Look()), GlobeBounds)
    plane = design_for(hex_lattice((6, 6)), Params())
    assert not isinstance(fit_bounds(plane, Look()), GlobeBounds)


def test_a_playlist_folder_mixes_planes_disks_and_spheres(tmp_path) -> None:
    from freeform.engine.complex.generators import hex_lattice
    from freeform.engine.complex.hyperbolic import hyperbolic_triangulation
    from freeform.engine.complex.sphere import sphere, sphere_to_dict
    from freeform.engine.io.encode import encode
    from freeform.engine.model import design_for
    from freeform.sources import Source
    from freeform.viewer.builder import Builder, BuildRequest
    from freeform.viewer.exhibition import playlist

    (tmp_path / "a-plane.json").write_bytes(encode(design_for(hex_lattice((6, 6)), Params())))
    disk = design_for(hyperbolic_triangulation(3), Params().with_(geometry="disk"))
    (tmp_path / "b-disk.json").write_bytes(encode(disk))
    (tmp_path / "c-sphere.json").write_text(json.dumps({"complex": sphere_to_dict(sphere(40))}))
    items = playlist.from_folder(tmp_path, Source())
    b = Builder()
    try:
        kinds = []
        for _ in range(3):
            item = next(items)
            b.request(BuildRequest(item.source, Params(), file_params=item.file_params))
            assert b.wait(120)
            (res,) = [x for x in b.poll() if hasattr(x, "design")]
            assert res.error is None, res.error
            kinds.append(
                "sphere" if hasattr(res.design.geometry, "points3") else res.design.params.geometry
            )
    finally:
        b.close()
    assert kinds == ["plane", "disk", "sphere"]


def test_the_editor_refuses_a_globe_in_one_message() -> None:
    from types import SimpleNamespace

    from freeform.viewer.edit.editor import Editor
    from freeform.viewer.state import AppState

    d = _sphere_design(20)
    st = AppState()
    app = SimpleNamespace(state=st, model=SimpleNamespace(design=d, complex=None))
    assert Editor().start(app) is False
    assert not st.editing and st.message_error and "globe" in st.message and "\n" not in st.message


def test_choosing_the_sphere_generator_in_a_running_viewer_shows_a_globe(drive, tmp_path):
    r, rec = drive(
        "to_sphere", "--complex", "delaunay", "--points", "60", "--size", "320x240", "--no-ui"
    )
    assert r.returncode == 0, r.stderr
    assert rec["before"] is False and rec["after"] is True, rec
    assert rec["rosettes"] == 80  # every circle of a sphere is a rosette
    im = read(tmp_path / "sphere.png").astype(int)
    h, w = im.shape[:2]
    ground = im[2, w - 3]
    # the globe: drawn ink around the middle of the picture, ground in its corners
    mid = im[h // 2 - 10 : h // 2 + 10, w // 2 - 10 : w // 2 + 10]
    assert (np.abs(mid - ground).max(-1) > 30).mean() > 0.3
    assert np.abs(im[h - 3, w - 3] - ground).max() < 10


def test_the_window_shows_auto_tau_and_the_deviation_colours_of_a_globe(view, tmp_path, ctx):
    """The viewer's frame path on a globe (``engine.model`` with auto τ on the sphere, the
    globe's face colours per frame) gives the headless render of the same design."""
    from freeform.engine.model import Model
    from freeform.render.globe.deviation import globe_face_colors
    from freeform.render.globe.draw import globe_straight, render_globe
    from freeform.sources import Source, load_globe

    args = ("--style", "deviation", "--tau", "auto", "--size", "320x240", "--no-ui")
    r = view(*SPHERE, *args, "--frames", "6", "--screenshot", "g.png")
    assert r.returncode == 0, r.stderr
    shot = read(tmp_path / "g.png")
    d = Model(load_globe(Source(complex="sphere", points=60)), Params(tau_auto=True)).design
    assert d.auto_tau is not None and d.auto_tau.error < d.auto_tau.error_start
    look = Look(style="deviation")
    gv = GlobeCamera(margin=look.margin).view((320, 240))
    ref = render_globe(
        d.structure.strands,
        d.geometry.points3,
        look,
        gv,
        ctx=ctx,
        straight=globe_straight(d.structure),
        colors=globe_face_colors(d, look),
    )[..., :3]
    diff = np.abs(shot.astype(int) - ref.astype(int)).max(axis=2)
    assert np.percentile(diff, 99.5) <= 4 and diff.mean() < 0.5, (diff.mean(), diff.max())
    # controls: one τ (the start) in the same style, and auto τ drawn as filled, are others
    plain = _sphere_design()
    for design, colors in ((plain, globe_face_colors(plain, look)), (d, None)):
        other = render_globe(
            design.structure.strands,
            design.geometry.points3,
            look,
            gv,
            ctx=ctx,
            straight=globe_straight(design.structure),
            colors=colors,
        )[..., :3]
        far = np.abs(shot.astype(int) - other.astype(int)).max(axis=2)
        assert far.mean() > 4 * max(diff.mean(), 0.1)
