"""``freeform view`` in a window (Xvfb): it shows the pattern, the screenshot is the headless
renderer's picture, animation moves it, and the same seed and clock give the same frame."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
from viewer_support import REPO, SMALL, read

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design
from freeform.engine.params import Params
from freeform.export.png import render_image
from freeform.render.scene.compose import drawing_bounds
from freeform.render.scene.records import to_uint8
from freeform.render.style.look import Look
from freeform.render.style.palettes import PALETTES
from freeform.viewer import camera
from freeform.viewer.drawing import samples_for

SIZE = ["--size", "320x240", "--no-ui"]


def test_window_shows_the_pattern_and_matches_the_headless_renderer(view, tmp_path, ctx):
    r = view(*SMALL, *SIZE, "--frames", "2", "--screenshot", "shot.png", "--tau", "0.75")
    assert r.returncode == 0, r.stderr
    shot = read(tmp_path / "shot.png")
    assert shot.shape == (240, 320, 3)
    bg = to_uint8(PALETTES["ivory-indigo"].background)[:3]
    assert (shot[0, 0] == bg).all() and (shot[-1, -1] == bg).all()
    assert (np.abs(shot.astype(int) - bg).max(axis=2) > 40).mean() > 0.1  # a pattern is there
    design = build_design(delaunay(90, seed=3), Params(tau=0.75))
    # the viewer's fitted camera: the drawing's bounds, zoomed in where its bands would be
    # lines at this size (camera.legible_scale)
    fitted = camera.fit(
        drawing_bounds(design, Look()),
        (320, 240),
        Look().margin,
        0.0,
        camera.legible_scale(design, Look()),
    )
    # the headless renderer with the window's samples (single-sampled by default: its
    # difference from a multisampled PNG is tests/viewer/test_drawing_samples.py's)
    ref = render_image(
        design,
        Look(),
        (320, 240),
        view=fitted.view((320, 240)),
        samples=samples_for(Look()),
        ctx=ctx,
    )[..., :3]
    diff = np.abs(shot.astype(int) - ref.astype(int)).max(axis=2)
    assert np.percentile(diff, 99.5) <= 4 and diff.mean() < 0.5, (diff.mean(), diff.max())


def _core_share(img: np.ndarray) -> float:
    """Share of the pixels in the default palette's band fill: the cores of ribbons."""
    core = to_uint8(PALETTES["ivory-indigo"].band_fills[0])[:3].astype(int)
    return float((np.abs(img.astype(int) - core).max(axis=2) <= 12).mean())


def test_the_default_view_shows_interlaced_bands_as_bands(view, tmp_path, ctx):
    # 300 points fitted into 1280×720 are 4.7 px per ℓ: the bands would be dark lines; the
    # viewer opens zoomed in to where they are ribbons with a light core
    r = view("--size", "1280x720", "--frames", "2", "--screenshot", "shot.png")
    assert r.returncode == 0, r.stderr
    shot = read(tmp_path / "shot.png")
    assert shot.shape == (720, 1280, 3)
    right = shot[:, 400:]  # right of the panel
    design = build_design(delaunay(300, seed=1))
    look = Look()
    assert look.style == "interlaced"
    fitted = render_image(design, look, (880, 720), ctx=ctx)[..., :3]
    assert _core_share(fitted) < 0.01  # control: at the plain fit the cores are gone
    assert _core_share(right) > 0.08, _core_share(right)


def test_animation_moves_the_pattern_and_is_reproducible(view, tmp_path):
    common = [*SMALL, *SIZE, "--animate", "--dt", "0.4", "--tau-period", "5"]
    for name, n in (("a", "2"), ("b", "6"), ("c", "6")):
        r = view(*common, "--frames", n, "--screenshot", f"{name}.png")
        assert r.returncode == 0, r.stderr
    a, b, c = (read(tmp_path / f"{x}.png").astype(int) for x in "abc")
    changed = (np.abs(a - b).max(axis=2) > 16).mean()
    assert changed > 0.02, f"only {changed:.3%} of the pixels moved"
    assert (b == c).all()  # same seed, same clock: the same frame


def test_static_frames_are_identical(view, tmp_path):
    for name, n in (("a", "1"), ("b", "4")):
        assert view(*SMALL, *SIZE, "--frames", n, "--screenshot", f"{name}.png").returncode == 0
    assert (read(tmp_path / "a.png") == read(tmp_path / "b.png")).all()


def test_the_panel_is_drawn_over_the_pattern(view, tmp_path):
    r = view(*SMALL, "--size", "640x400", "--frames", "2", "--screenshot", "ui.png")
    assert r.returncode == 0, r.stderr
    with_ui = read(tmp_path / "ui.png").astype(int)
    bg = to_uint8(PALETTES["ivory-indigo"].background)[:3]
    left, right = with_ui[:, :300], with_ui[:, 360:]
    assert (np.abs(left - bg).max(axis=2) > 40).mean() > 0.9  # the dark panel
    assert (np.abs(right - bg).max(axis=2) > 40).mean() > 0.05  # the pattern beside it


@pytest.mark.parametrize(
    ("args", "shape"), [(["--fullscreen"], (720, 1280, 3)), (["--size", "320x240"], (240, 320, 3))]
)
def test_a_monitor_that_is_not_there_falls_back_to_the_primary_one(view, tmp_path, args, shape):
    """Xvfb reports one monitor (a second X screen under Xinerama is not a second glfw monitor:
    tried), so only the fallback can be seen here: full screen on the primary monitor, or the
    window centred on it."""
    r = view(*SMALL, *args, "--monitor", "3", "--no-ui", "--frames", "1", "--screenshot", "m.png")
    assert r.returncode == 0, r.stderr
    # one line, naming the monitors there are
    fallback = r'--monitor 3: no monitor 3 \(have 1: 0 "[^"]*" 1280x720\); using the primary'
    assert len(r.lines(fallback)) == 1, r.stderr
    assert read(tmp_path / "m.png").shape == shape


@pytest.mark.parametrize(
    "args, message",
    [
        (["--frames", "0"], "--frames must be at least 1"),
        (["--tau-range", "0.5:1.5", "--animate"], "--tau-range must lie strictly between"),
        (["--complex", "nosuch"], "unknown generator 'nosuch'"),
        (["--seeds", "1:3"], "--playlist and --seeds need --exhibition"),
        (["--monitor", "-1"], "--monitor must be between 0 and 64"),
        (["--exhibition", "--playlist", "/nonexistent"], "is not a folder"),
    ],
)
def test_bad_options_exit_2_with_one_line(args, message, tmp_path):
    p = subprocess.run(
        [sys.executable, "-m", "freeform", "view", *args],
        cwd=tmp_path,
        env=dict(os.environ, PYTHONPATH=str(REPO), DISPLAY=""),
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert p.returncode == 2 and message in p.stderr, p.stderr
    assert len(p.stderr.strip().splitlines()) == 1


def test_no_display_is_an_error_naming_xvfb(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    p = subprocess.run(
        [sys.executable, "-m", "freeform", "view", *SMALL, "--frames", "1"],
        cwd=tmp_path,
        env=dict(env, PYTHONPATH=str(REPO)),
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert p.returncode == 2
    assert "cannot open a window" in p.stderr and "xvfb-run" in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1, p.stderr


def test_a_periodic_design_pans_forever(drive, tmp_path):
    """Far from the first periods, zoomed out, the window is still covered by the wallpaper,
    drawn from the same prepared period (``render.wallpaper.live``: the copies follow)."""
    r, rec = drive(
        "pan",
        "--complex",
        "torus-hex",
        "--grid",
        "6x6",
        "--size",
        "320x240",
        "--no-ui",
        "--frames",
        "10",
        "--dt",
        "0.05",
    )
    assert r.returncode == 0, r.stderr
    w0, w1, (cx, cy) = rec["window0"], rec["window1"], rec["center1"]
    assert not (w0[0] <= cx <= w0[2] and w0[1] <= cy <= w0[3])  # far beyond the first periods
    assert w1[0] < cx < w1[2] and w1[1] < cy < w1[3]  # the stamped periods moved with the view
    assert rec["prepared0"] == rec["prepared1"]  # by instances of the one period: no rebuild
    shot = read(tmp_path / "far.png")
    bg = to_uint8(PALETTES["ivory-indigo"].background)[:3]
    is_bg = np.all(np.abs(shot.astype(int) - bg) <= 2, axis=2)
    blocks = is_bg[: 240 // 16 * 16, : 320 // 16 * 16].reshape(15, 16, 20, 16).mean(axis=(1, 3))
    assert blocks.max() < 0.9
