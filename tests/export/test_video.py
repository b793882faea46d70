"""`freeform video`: seamless loops of the τ/θ animation (MP4, GIF, WebP), headless through EGL.

Invariants, not goldens: the parameters and the picture at t = S are those at t = 0; the file
holds S·F frames; the step from its last frame back to its first is no bigger than a step
between neighbours (and much smaller than half a loop's change, the control); a missing encoder
is one line and no file.
"""

from __future__ import annotations

import io
import os
import sys

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from freeform.cli.main import main
from freeform.engine.animation import Animation, Motion, sample
from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design
from freeform.engine.errors import ParameterError
from freeform.export.video import loop
from freeform.render.errors import RenderError
from freeform.render.gl.context import headless_context

SMALL = ["--points", "80", "--seed", "3"]


@pytest.fixture(scope="module")
def gl():
    try:
        ctx = headless_context()
    except RenderError as exc:
        if os.environ.get("FREEFORM_REQUIRE_GL") == "1":
            pytest.fail(f"FREEFORM_REQUIRE_GL=1 but no OpenGL: {exc}", pytrace=False)
        pytest.skip(f"no headless OpenGL: {exc}")
    assert ctx.error == "GL_NO_ERROR"
    yield ctx
    assert ctx.error == "GL_NO_ERROR"


@pytest.fixture(scope="module")
def design():
    return build_design(delaunay(80, seed=3))


def _look():
    from freeform.render.style.look import Look

    return Look(style="interlaced")


# ----------------------------------------------------------------------------- the loop


@given(
    seconds=st.floats(1.0, 300.0),
    t=st.floats(0.0, 300.0),
    seed=st.integers(0, 2**31),
    tau_period=st.floats(0.5, 600.0),
    waveform=st.sampled_from(["sine", "smooth"]),
)
def test_the_looped_animation_has_period_S(seconds, t, seed, tau_period, waveform):
    from freeform.engine.params import Params

    anim = Animation(tau=Motion(period_s=tau_period, waveform=waveform))
    looped = loop.loop_animation(anim, seconds)
    for m in (looped.tau, looped.theta_deg):
        n = seconds / m.period_s
        assert abs(n - round(n)) < 1e-9 and round(n) >= 1
    a = sample(looped, seed, t, Params())
    b = sample(looped, seed, t + seconds, Params())
    assert abs(a.tau - b.tau) < 1e-9 and abs(a.theta_deg - b.theta_deg) < 1e-7


def test_the_loop_keeps_the_sweeps_nearest_the_viewers_periods():
    looped = loop.loop_animation(Animation(), 60.0)  # viewer: 17 s and 23 s
    assert round(60.0 / looped.tau.period_s) == 4 and round(60.0 / looped.theta_deg.period_s) == 3
    forced = loop.loop_animation(Animation(), 10.0, {"tau": 3})
    assert forced.tau.period_s == pytest.approx(10.0 / 3)
    with pytest.raises(ParameterError, match="--tau-sweeps"):
        loop.loop_animation(Animation(), 1.0, {"tau": 3})


def test_frame_times_are_S_F_frames_and_the_next_one_is_S():
    n = loop.frame_count(2.5, 12)
    t = loop.frame_times(2.5, n)
    assert n == 30 and len(t) == 30 and t[0] == 0.0
    assert t[-1] + (t[1] - t[0]) == pytest.approx(2.5)
    with pytest.raises(ParameterError, match="a loop needs 2"):
        loop.frame_count(0.05, 10)


# ----------------------------------------------------------------------------- frames


def _frames(design, ctx, seconds=2.0, size=(160, 120)):
    anim = loop.loop_animation(Animation(), seconds)
    return loop.Frames(design, _look(), anim, 3, seconds, size, ctx=ctx)


def test_the_frame_after_the_last_is_the_first(gl, design):
    s = 2.0
    with _frames(design, gl, s) as fr:
        fr.fix_view(loop.frame_times(s, 20))
        p0, pS = fr.params_at(0.0), fr.params_at(s)
        assert abs(p0.tau - pS.tau) < 1e-12 and abs(p0.theta - pS.theta) < 1e-12
        first, again = fr.frame(0.0), fr.frame(s)
        half = fr.frame(s / 2)
    diff = np.abs(first.astype(int) - again.astype(int))
    assert diff.max() <= 1  # at most a rounding step in the last bit of a coordinate
    # control: the harness sees motion (half a loop away the picture has changed)
    assert np.abs(first.astype(int) - half.astype(int)).mean() > 1.0


def test_a_loop_that_flips_bowtie_barrels_wraps_too(gl):
    # θ sweeping 62°–80° makes the bowtie-star's barrels switch between the perfect X and PIC
    # (the structure is remade, as in the viewer); the loop still closes on its first frame
    from freeform.sources import Source, load

    cx, _ = load(Source(complex="bowtie-star"))
    d = build_design(cx)
    s = 4.0
    anim = loop.loop_animation(Animation(theta_deg=Motion(lo=62.0, hi=80.0, period_s=s)), s)
    with loop.Frames(d, _look(), anim, 1, s, (120, 120), ctx=gl) as fr:
        times = loop.frame_times(s, 16)
        fr.fix_view(times)
        first = fr.frame(0.0)
        for t in times[1:]:
            fr.frame(float(t))
        again = fr.frame(s)
        assert fr.restructures > 0  # control: the barrels did flip
    assert np.abs(first.astype(int) - again.astype(int)).max() <= 1


@pytest.mark.parametrize("style", ["lines", "filled", "interlaced", "deviation"])
def test_a_frame_is_the_still_that_render_draws(gl, design, style):
    from freeform.engine.design.planar import evaluate
    from freeform.export.png import render_image
    from freeform.render.style.look import Look

    look = Look(style=style)
    s = 2.0
    anim = loop.loop_animation(Animation(), s)
    with loop.Frames(design, look, anim, 3, s, (96, 80), ctx=gl) as fr:
        fr.fix_view(loop.frame_times(s, 8))
        t = 0.75
        img = fr.frame(t)
        at_t = evaluate(fr.structure, fr.params_at(t))
        still = render_image(at_t, look, (96, 80), view=fr._view, ctx=gl)[..., :3]
    diff = np.abs(img.astype(int) - still.astype(int))
    assert diff.max() <= 2, (style, diff.max())


# -------------------------------------------------------------------- one frame per loop

#: (τ motion, θ motion) of sweeps over the parameters' ranges: θ alone (τ still), τ alone,
#: both together
SWEEPS = [
    (Motion(enabled=False), Motion(lo=40.0, hi=88.0)),
    (Motion(lo=0.5, hi=0.95), Motion(enabled=False)),
    (Motion(lo=0.5, hi=0.95), Motion(lo=40.0, hi=88.0)),
]


def _drawn_points(fr, d):
    """(P,) complex128 points of the strands a frame draws, and (P-1,) lengths of its strokes
    (consecutive points of one piece)."""
    from freeform.render.scene.compose import finished_topology

    net, _ = finished_topology(d.structure, fr.style)
    ptr, ids = np.asarray(net.ptr), np.asarray(net.ids)
    z = d.geometry.points[ids]
    step = np.abs(np.diff(z))
    inner = np.ones(len(step), bool)
    inner[ptr[1:-1] - 1] = False  # a piece's last point does not join the next piece's first
    return z, step[inner]


@pytest.mark.parametrize("tau, theta", SWEEPS)
def test_a_loop_keeps_one_centred_frame_and_no_stray_stroke(gl, design, tau, theta):
    from freeform.render.scene.compose import reach_bounds

    s, n, size = 4.0, 16, (200, 120)
    anim = loop.loop_animation(Animation(tau=tau, theta_deg=theta), s)
    ink = np.zeros((size[1], size[0]), bool)
    with loop.Frames(design, _look(), anim, 3, s, size, ctx=gl) as fr:
        times = loop.frame_times(s, n)
        fr.fix_view(times)
        view = fr._view
        seen = set()
        for t in times:
            d = fr.design_at(float(t))
            seen.add((round(d.params.tau, 3), round(d.params.theta_deg, 1)))
            z, strokes = _drawn_points(fr, d)
            # no stroke longer than the frame's own longest motif segment: nothing strays
            seg = d.segments
            longest = np.hypot(seg[:, 2] - seg[:, 0], seg[:, 3] - seg[:, 1]).max()
            assert strokes.max() <= longest * (1 + 1e-9), (d.params, strokes.max(), longest)
            x0, y0, x1, y1 = reach_bounds(d, fr.style)
            assert x0 <= z.real.min() and z.real.max() <= x1 and y0 <= z.imag.min()
            assert z.imag.max() <= y1
            img = fr.frame(float(t))
            bg = img[0, 0].astype(int)
            here = np.abs(img.astype(int) - bg).sum(axis=2) > 24
            rows, cols = np.nonzero(here)
            # every frame whole: nothing touches the image's edge
            assert rows.min() > 0 and cols.min() > 0
            assert rows.max() < size[1] - 1 and cols.max() < size[0] - 1
            ink |= here
    # control: each moving parameter swept (nearly) its whole range
    for k, m in enumerate((tau, theta)):
        values = [v[k] for v in seen]
        if m.enabled:
            assert max(values) - min(values) >= 0.9 * (m.hi - m.lo)
    rows, cols = np.nonzero(ink)
    # the loop's ink is centred in the image, to a pixel and a half
    assert abs((cols.min() + cols.max()) / 2 - (size[0] - 1) / 2) <= 1.5
    assert abs((rows.min() + rows.max()) / 2 - (size[1] - 1) / 2) <= 1.5
    # and fills the height (the limiting side) to the margin: the frame was fitted, not lost
    margin = _look().margin * min(size)
    assert rows.max() - rows.min() >= size[1] - 2 * margin - 3
    assert view.scale > 0


def test_the_loops_view_stays_within_the_structures_reach(gl, design, monkeypatch):
    # one frame whose bounds stray far out (a motif point off its polygon) does not shrink the
    # loop's view beyond the structure's fixed reach
    from freeform.render.scene import compose
    from freeform.render.scene.view import fit_view

    s = 2.0
    times = loop.frame_times(s, 6)
    with _frames(design, gl, s) as fr:
        honest = fr.view_for(times)
        reach = compose.reach_bounds(fr.design_at(0.0), fr.style)
        calls = []
        real = compose.drawing_bounds

        def one_strays(d, look):
            calls.append(1)
            b = real(d, look)
            return (b[0] - 100.0, b[1] - 100.0, b[2], b[3]) if len(calls) == 3 else b

        monkeypatch.setattr(compose, "drawing_bounds", one_strays)
        kept = fr.view_for(times)
    assert len(calls) == len(times)  # control: the stray frame was seen
    margin = _look().margin
    widest = fit_view(reach, (160, 120), margin)
    assert widest.scale * (1 - 1e-9) <= kept.scale <= honest.scale * (1 + 1e-9)
    # control: without the reach the stray would have shrunk the picture several times over
    b = real(fr.design_at(0.0), fr.style)
    lost = fit_view((b[0] - 100.0, b[1] - 100.0, b[2], b[3]), (160, 120), margin)
    assert lost.scale < 0.5 * kept.scale


def _decode_gif_or_webp(path):
    from PIL import Image, ImageSequence

    with Image.open(path) as im:
        return [np.asarray(f.convert("RGB")) for f in ImageSequence.Iterator(im)]


def _decode_mp4(path):
    import imageio_ffmpeg

    gen = imageio_ffmpeg.read_frames(str(path))
    meta = next(gen)
    w, h = meta["size"]
    return [np.frombuffer(f, np.uint8).reshape(h, w, 3) for f in gen]


def _err(a, b) -> float:
    """Mean absolute difference of 4×4 block means (H.264's yuv420p keeps colour at half
    resolution and blurs thin lines: compare what the codec keeps)."""
    h, w = a.shape[0] // 4 * 4, a.shape[1] // 4 * 4

    def blocks(x):
        return x[:h, :w].astype(np.float64).reshape(h // 4, 4, w // 4, 4, 3).mean(axis=(1, 3))

    return float(np.abs(blocks(a) - blocks(b)).mean())


@pytest.mark.parametrize("ext", [".gif", ".webp", ".mp4"])
def test_a_short_loop_has_S_F_frames_and_wraps(gl, design, tmp_path, ext):
    s, fps, size = 1.5, 8, (192, 128)
    out = tmp_path / f"loop{ext}"
    anim = Animation(tau=Motion(lo=0.72, hi=0.88))
    stats = loop.write_video(out, design, _look(), anim, 3, s, fps, size, crf=12)
    assert stats["frames"] == 12
    frames = _decode_mp4(out) if ext == ".mp4" else _decode_gif_or_webp(out)
    assert len(frames) == 12 and frames[0].shape == (128, 192, 3)
    assert not [p for p in tmp_path.iterdir() if p.name != out.name]  # no temp file left
    with loop.Frames(design, _look(), loop.loop_animation(anim, s), 3, s, size, ctx=gl) as fr:
        fr.fix_view(loop.frame_times(s, 12))
        after_last, next_one = fr.frame(s), fr.frame(s + s / 12)
        last = fr.frame(s * 11 / 12)
    # the file's first frame is the frame after its last (up to the encoder's error), and the
    # file's last frame is the one before it: the step one frame further is a larger change
    e_first, e_next = _err(frames[0], after_last), _err(frames[0], next_one)
    print(ext, e_first, e_next, _err(frames[-1], last), _err(frames[-1], after_last))
    assert e_first < 0.5 * e_next, (e_first, e_next)
    assert _err(frames[-1], last) < 0.5 * _err(frames[-1], after_last)


def test_the_command_writes_a_loop(gl, tmp_path, capsys):
    out = tmp_path / "loop.gif"
    args = ["video", "-o", str(out), "--seconds", "1", "--fps", "6", "--size", "64x48", *SMALL]
    assert main(args) == 0
    assert "6 frames, 1 s at 6 fps, 64x48" in capsys.readouterr().out
    assert len(_decode_gif_or_webp(out)) == 6


def test_a_gif_palette_holds_the_colours_the_loop_shows_later(tmp_path):
    """The GIF's one palette is made from frames over the whole loop: a colour that is a few
    pixels in the first frame and a quarter of a later one is drawn as itself, not as the
    nearest colour of the first frame's."""
    from freeform.export.video.encoders import Encoding, write_frames

    ivory, navy, gold, cream = (255, 252, 243), (38, 51, 106), (201, 161, 78), (233, 220, 188)
    frames = []
    for i in range(12):
        f = np.empty((64, 64, 3), np.uint8)
        f[:], f[:32] = ivory, navy
        f[32:, :8] = gold
        f[40 : 40 + (i * 2), 32:64] = cream  # from nothing to a quarter of the frame
        frames.append(f)
    out = tmp_path / "late.gif"
    write_frames(".gif", out, iter(frames), (64, 64), 6.0, Encoding(colors=4))
    decoded = _decode_gif_or_webp(out)
    late = decoded[-1].astype(int)
    for colour in (ivory, navy, gold, cream):
        at = (frames[-1] == colour).all(-1)
        assert np.abs(late[at] - colour).max() <= 2, colour


# ----------------------------------------------------------------------------- errors


@pytest.mark.parametrize(
    "ext, module, name",
    [
        (".mp4", "imageio_ffmpeg", "imageio-ffmpeg"),
        (".gif", "PIL", "Pillow"),
        (".webp", "PIL", "Pillow"),
    ],
)
def test_a_missing_encoder_is_one_line_and_no_file(
    tmp_path, capsys, monkeypatch, ext, module, name
):
    monkeypatch.setitem(sys.modules, module, None)  # import raises ImportError
    out = tmp_path / f"x{ext}"
    assert main(["video", "-o", str(out), "--size", "64x64"] + SMALL) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and name in err and err.startswith("freeform: error:")
    assert "pip install '.[video]'" in err  # an install line that works from a checkout
    assert not list(tmp_path.iterdir())


def test_an_encoder_that_dies_is_one_line_and_no_file(gl, tmp_path, capsys, monkeypatch):
    from freeform.export.video import encoders

    class Dying:  # ffmpeg's pipe breaks at the third frame (a full disk, a kill)
        def __init__(self):
            self.frames, self.stdin = 0, self

        def write(self, data):
            self.frames += 1
            if self.frames == 3:
                raise BrokenPipeError("[Errno 32] Broken pipe\nffmpeg said more")

        def poll(self):
            return 1

    monkeypatch.setattr(encoders, "start_ffmpeg", lambda cmd, log: Dying())
    out = tmp_path / "x.mp4"
    assert main(["video", "-o", str(out), "--size", "64x64", "--seconds", "1", *SMALL]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "ffmpeg stopped" in err and "Broken pipe" in err
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize(
    "args, message",
    [
        (["-o", "x.avi"], "choose a .mp4, .gif or .webp"),
        (["-o", "x.mp4", "--size", "65x64"], "even width and height"),
        (["-o", "x.gif", "--fps", "0"], "--fps must be a positive"),
        (["-o", "x.gif", "--seconds", "-1"], "--seconds must be at least 0.5"),
        (["-o", "x.gif", "--theta-range", "50:99"], "--theta-range must lie"),
        (["-o", "x.gif", "--tau-sweeps", "0"], "--tau-sweeps must be at least 1"),
        (["-o", "x.gif", "--crf", "20"], "--crf is for MP4 files, not GIF"),
        (["-o", "x.mp4", "--colors", "16"], "--colors is for GIF files, not MP4"),
        (["-o", "x.webp", "--quality", "101"], "--quality must be an integer from 0 to 100"),
        (["-o", "x.gif", "--colors", "1"], "--colors must be an integer from 2 to 255"),
    ],
)
def test_bad_options_are_one_line_and_no_file(tmp_path, capsys, monkeypatch, args, message):
    monkeypatch.chdir(tmp_path)
    size = [] if "--size" in args else ["--size", "64x64"]
    assert main(["video", *args, *size, *SMALL]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err
    assert not list(tmp_path.iterdir())


def test_a_failed_render_leaves_no_file(gl, design, tmp_path):
    out = tmp_path / "loop.gif"

    def boom(i, img):
        if i == 3:
            raise RuntimeError("stop")

    with pytest.raises(RuntimeError):
        loop.write_video(out, design, _look(), Animation(), 3, 1.0, 8, (64, 48), on_frame=boom)
    assert not list(tmp_path.iterdir())


def test_the_progress_bar_is_drawn_only_on_a_terminal():
    quiet = io.StringIO()
    loop.Progress(3, "x", stream=quiet).step()
    assert quiet.getvalue() == ""  # a StringIO is not a terminal
    loud = io.StringIO()
    bar = loop.Progress(2, "x", stream=loud, enabled=True)
    bar.step()
    bar.step()
    assert loud.getvalue().count("\r") == 2 and "2/2" in loud.getvalue()
    assert loud.getvalue().endswith("\n")


def test_the_bench_row_reports_what_it_rendered(gl):
    from freeform.bench.video import bench_video

    row = bench_video(quick=True)
    assert row["frames"] == 10 and row["size"] == "320x180" and row["bytes"] > 0
    assert 250 <= row["rosettes"] <= 350  # the bench's "300 rosettes" design
    assert row["render_s"] > 0 and row["seconds"] >= row["render_s"]
