"""The globe's commands: ``freeform render`` of a sphere complex (PNG of a view, SVG of the
visible hemisphere), bad ``--view`` input, and the turning globe's video loop."""

from __future__ import annotations

import re
import shutil
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from freeform.cli.main import main
from freeform.engine.params import Params
from freeform.render.png import read_png

SPHERE = ["--complex", "sphere", "--points", "40"]


@pytest.mark.parametrize("ext", ["png", "svg"])
def test_render_of_a_sphere_complex_writes_the_globe(ctx, tmp_path, ext, capsys) -> None:
    a, b = tmp_path / f"a.{ext}", tmp_path / f"b.{ext}"
    for out, view in ((a, "30,20"), (b, "100,-40")):
        assert main(["render", *SPHERE, "--view", view, "--size", "400x300", "-o", str(out)]) == 0
    assert "globe" in capsys.readouterr().out
    if ext == "png":
        img_a, img_b = read_png(a), read_png(b)
        assert img_a.shape == (300, 400, 3)
        assert np.abs(img_a.astype(int) - img_b.astype(int)).max() > 40  # the view moved it
    else:
        root = ET.fromstring(a.read_text())
        ids = {g.get("id") for g in root.iter("{http://www.w3.org/2000/svg}g")}
        assert {"background", "globe", "faces", "bands", "bands-outline"} <= ids
        assert root.get("viewBox") == "0 0 400 300"


@pytest.mark.parametrize(
    "view, words",
    [("30", "LON,LAT"), ("10,95", "latitude"), ("a,b", "LON,LAT")],
)
def test_a_bad_view_is_one_line_naming_the_flag(tmp_path, capsys, view, words) -> None:
    code = main(["render", *SPHERE, "--view", view, "-o", str(tmp_path / "x.png")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and "\n" not in err and "--view" in err and words in err


def test_a_sphere_design_file_is_drawn_at_its_own_parameters(ctx, tmp_path) -> None:
    """``export`` then ``render`` of the file: the globe of the file's τ, not the default's."""
    ico = ["--complex", "icosphere", "--subdivisions", "1"]
    size = ["--size", "200x200", "--view", "20,30", "--style", "lines"]
    f = tmp_path / "ico.json"
    assert main(["export", *ico, "--tau", "0.6", "-o", str(f)]) == 0
    assert main(["render", "--complex", str(f), *size, "-o", str(tmp_path / "f.png")]) == 0
    assert main(["render", *ico, "--tau", "0.6", *size, "-o", str(tmp_path / "a.png")]) == 0
    assert main(["render", *ico, *size, "-o", str(tmp_path / "b.png")]) == 0
    f_img, a_img, b_img = (read_png(tmp_path / n).astype(int) for n in ("f.png", "a.png", "b.png"))
    assert np.abs(f_img - a_img).max() <= 2  # the file's τ (through its stored params)
    assert np.abs(f_img - b_img).max() > 40  # control: the default τ draws another globe


def test_the_video_loop_closes_and_the_globe_turns(ctx) -> None:
    from freeform.engine.animation import Animation
    from freeform.engine.design.sphere import sphere_design
    from freeform.export.video.globe import GlobeFrames
    from freeform.export.video.loop import loop_animation
    from freeform.render.globe.view import GlobeView
    from freeform.render.style.look import Look
    from freeform.sources import Source, load_globe

    d = sphere_design(load_globe(Source(complex="sphere", points=40)), Params())
    seconds = 4.0
    anim = loop_animation(Animation().validated(), seconds)
    view = GlobeView.looking_at((96, 80), 0.0, 20.0)
    with GlobeFrames(d, Look(style="lines"), anim, 1, seconds, view, ctx=ctx) as fr:
        first, after_last = fr.frame(0.0), fr.frame(seconds)
        quarter = fr.frame(0.25 * seconds)
    d = np.abs(first.astype(int) - after_last.astype(int)).max(axis=2)
    assert (d > 24).mean() < 0.002
    assert (np.abs(first.astype(int) - quarter.astype(int)).max(axis=2) > 24).mean() > 0.05


def test_the_video_command_writes_a_turning_globe(ctx, tmp_path, capsys) -> None:
    from PIL import Image

    out = tmp_path / "g.gif"
    args = [*SPHERE, "--seconds", "1", "--fps", "4", "--size", "64x48", "-o", str(out)]
    assert main(["video", *args]) == 0
    assert "turning once" in capsys.readouterr().out
    with Image.open(out) as im:
        assert im.n_frames == 4 and im.size == (64, 48)


def _ring_mean(img: np.ndarray, lo: float, hi: float) -> float:
    """Mean grey of the globe's pixels between lo and hi of its radius (the globe found as
    what differs from the corner's background)."""
    a = img[..., :3].astype(float)
    body = np.abs(a - a[0, 0]).sum(-1) > 30
    ys, xs = np.nonzero(body)
    cx, cy, r = (xs.min() + xs.max()) / 2, (ys.min() + ys.max()) / 2, (xs.max() - xs.min()) / 2
    yy, xx = np.mgrid[: a.shape[0], : a.shape[1]]
    d = np.hypot(xx - cx, yy - cy) / r
    return float(a[(d >= lo) & (d < hi)].mean())


@pytest.mark.skipif(shutil.which("rsvg-convert") is None, reason="rsvg-convert not installed")
def test_the_svg_globes_bands_narrow_toward_the_rim_as_the_pngs(tmp_path) -> None:
    # bands kept at their head-on width crowd the rim, where the pattern is foreshortened, into
    # a ring of their light cores (measured: the outer 4 % was 30 grey levels lighter than the
    # middle); foreshortened like the PNG's, the rim is the middle's grey
    from PIL import Image

    ico = ["--complex", "icosphere", "--subdivisions", "2", "--style", "interlaced"]
    svg, png = tmp_path / "g.svg", tmp_path / "g.png"
    assert main(["render", *ico, "--size", "500x500", "-o", str(svg)]) == 0
    subprocess.run(["rsvg-convert", str(svg), "-o", str(png)], check=True)
    img = np.asarray(Image.open(png).convert("RGB"))
    middle, rim = _ring_mean(img, 0.0, 0.8), _ring_mean(img, 0.96, 0.99)
    assert rim <= middle + 8, (rim, middle)
    # control: the widths written do narrow (one stroke width per group)
    widths = {float(w) for w in re.findall(r'<g stroke-width="([0-9.e-]+)">', svg.read_text())}
    assert len(widths) > 10 and min(widths) < 0.3 * max(widths)
