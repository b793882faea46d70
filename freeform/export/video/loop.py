"""``freeform video``: the τ/θ animation of the viewer rendered headlessly as a seamless loop.

    freeform video -o loop.mp4|loop.gif|loop.webp [--seconds S] [--fps F] [--size WxH]
                   [design options] [appearance options] [animation options]

**The loop.** The viewer's animation (``freeform.engine.animation``) moves τ and θ with two
independent periods (17 s and 23 s by default), so it repeats only after their least common
multiple. A loop of S seconds instead gives each motion a whole number of sweeps in S
(:func:`loop_animation`: the nearest whole number to S / period, at least one), so the
parameters are a periodic function of time with period S. Frame i of N = round(S·F) is drawn
at t = i·S/N; the frame after the last (t = S) is frame 0 again, so a player that repeats the
file shows no seam.

**The frames.** One structure, one ``LiveDrawing`` on the process's headless EGL context, one
off-screen target: each frame re-evaluates the motif coordinates (``engine.design.planar.evaluate``)
and uploads only them (the live per-frame path of the viewer), draws, and reads the pixels
back. The view is fixed for the whole loop: it fits the union of every frame's bounds (a
periodic design: its window of the wallpaper), kept within the fixed extent that the
structure's polygons bound at any τ and θ, centred, so nothing jumps. Where a bowtie barrel's
X-or-PIC choice flips during the loop, the structure is remade from its patch
(``engine.design.planar.restructure``) and drawn afresh, as the viewer does.

**Encoders.** MP4: H.264 (yuv420p, x264's veryfast preset, ``--crf``) through the ffmpeg
binary that the ``imageio-ffmpeg`` wheel ships (even width and height). GIF (one palette of
``--colors``, unchanged pixels transparent) and WebP (``--quality``, each frame coded as its
change from the last): Pillow, at fewer frames a second by default (``formats.DEFAULT_FPS``;
GIF frame durations are whole centiseconds, so a GIF at 30 fps plays at 1/0.03 = 33.3 fps).
A missing encoder is reported in one line before anything is rendered. Output is written to a
temporary file beside the target and renamed over it when complete.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from freeform.engine.animation import Animation, Motion, sample
from freeform.engine.errors import ParameterError
from freeform.engine.io.atomic import atomic_path
from freeform.engine.limits import check
from freeform.export.video.encoders import Encoding, check_encoder, write_frames

#: shortest sweep (the viewer's lower bound for a period, ``Animation.validated``)
MIN_PERIOD_S = 0.5
#: most pixels a side of a video frame (one off-screen target; also capped by the GPU)
MAX_SIDE = 8192
#: most frames per second (the encoders' timing: GIF counts centiseconds, WebP milliseconds)
MAX_FPS = 1000.0
#: longest loop (a day)
MAX_SECONDS = 86_400.0


# ----------------------------------------------------------------------------- the loop


def whole_sweeps(period_s: float, seconds: float) -> int:
    """Sweeps of a motion in a loop of ``seconds``: the nearest whole number to
    ``seconds / period_s``, at least one and at most one per ``MIN_PERIOD_S``.

    >>> whole_sweeps(17.0, 10.0), whole_sweeps(23.0, 60.0), whole_sweeps(0.5, 1.75)
    (1, 3, 3)
    """
    return max(1, min(round(seconds / period_s), math.floor(seconds / MIN_PERIOD_S)))


def loop_animation(anim: Animation, seconds: float, sweeps: dict | None = None) -> Animation:
    """``anim`` with each motion's period made S / n, n whole (``sweeps[name]``, default
    :func:`whole_sweeps`), so that the animation's values repeat every ``seconds``."""
    if not (MIN_PERIOD_S <= seconds <= MAX_SECONDS and math.isfinite(seconds)):
        raise ParameterError(
            f"--seconds must be at least {MIN_PERIOD_S:g}, at most {MAX_SECONDS:g} "
            f"(got {seconds:g})"
        )
    sweeps = sweeps or {}
    changes = {}
    for name, flag in (("tau", "tau"), ("theta_deg", "theta")):
        m: Motion = getattr(anim, name)
        n = sweeps.get(name)
        n = whole_sweeps(m.period_s, seconds) if n is None else int(n)
        if n < 1:
            raise ParameterError(f"--{flag}-sweeps must be at least 1 (got {n})")
        if seconds / n < MIN_PERIOD_S:
            raise ParameterError(
                f"--{flag}-sweeps {n} in {seconds:g} s is faster than one sweep per "
                f"{MIN_PERIOD_S:g} s"
            )
        changes[name] = replace(m, period_s=seconds / n)
    return replace(anim, **changes)


def frame_count(
    seconds: float, fps: float, size: tuple[int, int] | None = None, ext: str = ""
) -> int:
    """Frames of a loop: round(S·F), at least 2 and within the limits (a GIF of ``size``: its
    pixels too), checked before anything is drawn; a value that is not a finite number is
    named."""
    if not (0 < seconds <= MAX_SECONDS and math.isfinite(seconds)):
        raise ParameterError(
            f"--seconds must be at least {MIN_PERIOD_S:g}, at most {MAX_SECONDS:g} "
            f"(got {seconds:g})"
        )
    if not (0 < fps <= MAX_FPS and math.isfinite(fps)):
        raise ParameterError(f"--fps must be a positive number, at most {MAX_FPS:g} (got {fps:g})")
    where = f"--seconds {seconds:g} at --fps {fps:g}"
    check("video_frames", seconds * fps, where)  # a float: 1e300 frames are just over
    n = round(seconds * fps)
    if n < 2:
        raise ParameterError(f"{where} gives {n} frame(s); a loop needs 2 or more")
    if ext == ".gif" and size is not None:
        check("gif_pixels", n * size[0] * size[1], f"{where}, --size {size[0]}x{size[1]}")
    return n


def frame_times(seconds: float, n: int) -> np.ndarray:
    """(n,) float64 clock times of the frames, i·S/n: the frame after the last is t = S."""
    return seconds * np.arange(n, dtype=np.float64) / n


# ----------------------------------------------------------------------------- the frames


def _drawing_api():
    """The renderer names this module uses (one place to change when they move)."""
    from freeform.render.plane.live import LiveDrawing
    from freeform.render.scene.compose import drawing_bounds, image_margin, reach_bounds

    return LiveDrawing, drawing_bounds, image_margin, reach_bounds


@dataclass
class Frames:
    """Renders frames of one design's animation at a fixed view, through the live path.

    design : the design (its structure and base parameters); look : a ``Look`` (resolved once
    per structure: ``style``) or its resolved style; anim : a looping animation; seed : the
    seed that gives the animation's phases (the design source's, as in the viewer); seconds :
    the loop's length. ``frame(t)`` returns (H, W, 3) uint8, row 0 the top.
    """

    design: object
    look: object
    anim: Animation
    seed: int
    seconds: float
    size: tuple[int, int]
    ctx: object = None

    def __post_init__(self) -> None:
        from freeform.render.gl.context import headless_context
        from freeform.render.gl.renderer import Target

        LiveDrawing, *_ = _drawing_api()
        self.ctx = self.ctx or headless_context()
        limit = min(
            MAX_SIDE,
            int(self.ctx.info["GL_MAX_RENDERBUFFER_SIZE"]),
            *(int(v) for v in self.ctx.info["GL_MAX_VIEWPORT_DIMS"]),
        )
        if max(self.size) > limit:
            raise ParameterError(
                f"--size {self.size[0]}x{self.size[1]}: a video frame is at most {limit} "
                "pixels a side here"
            )
        from freeform.render.style.resolved import resolve_style

        self.structure = self.design.structure
        self.style = resolve_style(self.look, self.structure)  # once per structure
        self.look = self.style.look
        self.base = self.design.params
        self.drawing = LiveDrawing(self.ctx, self.structure, self.style)
        # multisampling where the scene needs it, as a still decides (render.gl.offscreen), so
        # that a frame is the picture `render` draws
        from freeform.render.scene.compose import scene_for

        samples = 4 if scene_for(self.design, self.style).needs_msaa() else 0
        self.target = Target.offscreen(self.ctx, self.size, samples)
        self._view = None
        self.restructures = 0

    def params_at(self, t: float):
        """The parameters at loop time ``t`` (the viewer's ``sample``)."""
        return sample(self.anim, self.seed, t, self.base)

    def design_at(self, t: float):
        """The design at loop time ``t``; remakes the structure where an X/PIC choice flips."""
        from freeform.engine.design.planar import evaluate, restructure

        p = self.params_at(t)
        d = evaluate(self.structure, p)
        if d.geometry.x_mismatch:
            new = restructure(self.structure, p.tau, p.theta)
            if new is not self.structure:
                from freeform.render.style.resolved import resolve_style

                self.structure = new
                self.style = resolve_style(self.look, new)  # the new structure's faces and ℓ
                self.restructures += 1
                self.drawing.release()
                LiveDrawing, *_ = _drawing_api()
                self.drawing = LiveDrawing(self.ctx, new, self.style)
            d = evaluate(self.structure, p)
        return d

    def view_for(self, times: np.ndarray):
        """The one view of the whole loop: the union of the frames' bounds, kept inside the
        structure's fixed reach (``reach_bounds``, which a frame's drawing cannot leave unless
        a motif point strayed from its polygon: such a point must not shrink and shift every
        frame of the loop), fitted and centred."""
        from freeform.render.scene.view import fit_view

        _, drawing_bounds, image_margin, reach_bounds = _drawing_api()
        box = np.array([np.inf, np.inf, -np.inf, -np.inf])
        d = self.design
        for t in times:
            d = self.design_at(float(t))
            b = drawing_bounds(d, self.style)
            box = np.concatenate([np.minimum(box[:2], b[:2]), np.maximum(box[2:], b[2:])])
            if d.periodic:  # a wallpaper's window does not move with τ and θ
                break
        reach = np.asarray(reach_bounds(d, self.style))
        inside = np.concatenate([np.maximum(box[:2], reach[:2]), np.minimum(box[2:], reach[2:])])
        if np.all(inside[:2] < inside[2:]):
            box = inside
        return fit_view(tuple(float(v) for v in box), self.size, image_margin(d, self.style))

    def fix_view(self, times: np.ndarray) -> None:
        self._view = self.view_for(times)

    def frame(self, t: float) -> np.ndarray:
        """(H, W, 3) uint8 picture at loop time ``t`` (row 0 the top)."""
        if self._view is None:
            self.fix_view(np.array([t]))
        d = self.design_at(t)  # first: it may remake the structure and the drawing
        self.drawing.update(d)
        self.drawing.draw(self._view, self.target)
        return read_rgb(self.ctx, self.target, self.size)

    def release(self) -> None:
        self.drawing.release()
        self.target.release()

    def __enter__(self) -> Frames:
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()


def read_rgb(ctx, target, size: tuple[int, int]) -> np.ndarray:
    """(H, W, 3) uint8 picture of a video's target (row 0 the top), resolved if multisampled.

    RGB straight from GL (a third less to read and no alpha to drop): the colours are
    premultiplied, i.e. composited over black, which is what a video without alpha shows of a
    translucent background; an opaque one (every palette's) is exact."""
    w, h = size
    src = target.fbo
    if target.resolve is not None:
        ctx.copy_framebuffer(target.resolve, target.fbo)
        src = target.resolve
    data = src.read(viewport=(0, 0, w, h), components=3, alignment=1)
    return np.frombuffer(data, np.uint8).reshape(h, w, 3)[::-1].copy()


class Progress:
    """A progress bar on stderr, drawn only when stderr is a terminal."""

    def __init__(self, total: int, label: str, stream=None, enabled: bool | None = None):
        self.total, self.label = total, label
        self.stream = stream or sys.stderr
        isatty = getattr(self.stream, "isatty", lambda: False)
        self.enabled = isatty() if enabled is None else enabled
        self.t0 = time.perf_counter()
        self.done = 0

    def step(self) -> None:
        self.done += 1
        if not self.enabled:
            return
        el = time.perf_counter() - self.t0
        rate = self.done / el if el > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else 0.0
        k = round(30 * self.done / self.total)
        self.stream.write(
            f"\r{self.label} [{'#' * k}{'.' * (30 - k)}] {self.done}/{self.total} "
            f"{rate:5.1f} fps, {eta:4.0f} s left "
        )
        if self.done == self.total:
            self.stream.write("\n")
        self.stream.flush()


def write_video(
    path,
    design,
    look,
    anim: Animation,
    seed: int,
    seconds: float,
    fps: float,
    size: tuple[int, int],
    *,
    crf: int = 20,
    encoding: Encoding | None = None,
    progress: bool | None = None,
    on_frame: Callable[[int, np.ndarray], None] | None = None,
) -> dict:
    """Render the loop to ``path`` (.mp4, .gif or .webp), atomically. ``anim`` is made to
    loop in ``seconds`` by :func:`loop_animation` first. Returns counts and timings: frames,
    restructures, render_s (evaluate + upload + draw + read back), encode_s, total_s."""
    path = Path(path)
    ext = check_encoder(path, size)
    n = frame_count(seconds, fps, size, ext)
    anim = loop_animation(anim.validated(), seconds)
    times = frame_times(seconds, n)
    t_start = time.perf_counter()
    stats = {"frames": n, "render_s": 0.0}
    bar = Progress(n, f"{path.name}", enabled=progress)
    with Frames(design, look, anim, seed, seconds, size) as fr:
        fr.fix_view(times)

        def frames() -> Iterator[np.ndarray]:
            for i, t in enumerate(times):
                t0 = time.perf_counter()
                img = fr.frame(float(t))
                stats["render_s"] += time.perf_counter() - t0
                if on_frame is not None:
                    on_frame(i, img)
                bar.step()
                yield img

        with atomic_path(path) as tmp:
            write_frames(ext, tmp, frames(), size, fps, encoding or crf)
        stats["restructures"] = fr.restructures
    stats["total_s"] = time.perf_counter() - t_start
    stats["encode_s"] = stats["total_s"] - stats["render_s"]
    return stats
