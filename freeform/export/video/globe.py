"""``freeform video`` of a globe: the τ/θ loop of ``export.video.loop`` on a globe that turns once
about its axis (the north pole, +z) per loop, so the loop is seamless in both: the frame after
the last is the first.

Each frame re-evaluates the design at the loop's τ and θ (a sphere design's fast path,
``engine.design.sphere.evaluate_sphere``; a lifted plane design's ``engine.design.planar.evaluate``)
and uploads its unit vectors once; the turn is the view's rotation, a uniform.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from freeform.engine.animation import Animation, sample
from freeform.engine.io.atomic import atomic_path
from freeform.export.video.encoders import Encoding, check_encoder, write_frames
from freeform.export.video.loop import Progress, frame_count, frame_times, loop_animation, read_rgb
from freeform.render.globe.view import GlobeView


def design_at(design, params):
    """``design``'s structure at ``params``' τ and θ (a design on the sphere keeps its auto-τ
    field: the loop does not move τ then, ``cli.video``)."""
    if params == design.params:
        return design
    if design.is_globe:
        from freeform.engine.design.sphere import sphere_evaluate

        field = design.auto_tau if params.tau_auto else None
        return sphere_evaluate(design.structure, params, tau_field=field)
    from freeform.engine.design.planar import evaluate

    return evaluate(design.structure, params)


def points_at(design, params) -> np.ndarray:
    """``(P, 3)`` unit vectors of ``design``'s structure at ``params``' τ and θ."""
    from freeform.export.globe import globe_points

    return globe_points(design_at(design, params))[1]


class GlobeFrames:
    """Frames of a globe's loop: ``frame(t)`` is ``(H, W, 3) uint8``, row 0 the top.

    view : the view at t = 0; the globe turns by 2π t / seconds about its axis (the view
    turns the other way about the world's z axis, so the same longitude comes round).
    """

    def __init__(
        self, design, look, anim: Animation, seed: int, seconds: float, view: GlobeView, ctx=None
    ) -> None:
        from freeform.render.gl.context import headless_context
        from freeform.render.gl.target import Target
        from freeform.render.globe.draw import GlobeDrawing, globe_samples, globe_straight

        self.design, self.anim, self.seed, self.seconds = design, anim, seed, float(seconds)
        self.view = view
        self.ctx = ctx or headless_context()
        strands = design.structure.strands
        self.drawing = GlobeDrawing(
            self.ctx, strands, look, straight=globe_straight(design.structure)
        )
        self.target = Target.offscreen(self.ctx, view.size, globe_samples(look))

    def view_at(self, t: float) -> GlobeView:
        """The view at loop time ``t``: the globe turned by 2π t / seconds, east to west."""
        a = 2.0 * math.pi * (t / self.seconds)
        c, s = math.cos(a), math.sin(a)
        turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])  # about the world's z
        return GlobeView(
            self.view.size,
            self.view.rotation @ turn,
            self.view.distance,
            self.view.radius_px,
            self.view.center_px,
        )

    def frame(self, t: float) -> np.ndarray:
        from freeform.export.globe import globe_points
        from freeform.render.globe.deviation import globe_face_colors

        d = design_at(self.design, sample(self.anim, self.seed, t, self.design.params))
        p3 = globe_points(d)[1]
        style = self.drawing.style_for(p3)  # resolved at the first frame, read after
        self.drawing.update(p3, globe_face_colors(d, style))
        self.drawing.draw(self.view_at(t), self.target)
        return read_rgb(self.ctx, self.target, self.view.size)

    def release(self) -> None:
        self.drawing.release()
        self.target.release()

    def __enter__(self) -> GlobeFrames:
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()


def write_globe_video(
    path,
    design,
    look,
    anim: Animation,
    seed: int,
    seconds: float,
    fps: float,
    view: GlobeView,
    *,
    crf: int = 20,
    encoding: Encoding | None = None,
    progress: bool | None = None,
) -> dict:
    """Render the turning globe's loop to ``path`` (.mp4, .gif or .webp), atomically; returns
    frames, render_s, encode_s, total_s."""
    path = Path(path)
    ext = check_encoder(path, view.size)
    n = frame_count(seconds, fps, view.size, ext)
    anim = loop_animation(anim.validated(), seconds)
    times = frame_times(seconds, n)
    t_start = time.perf_counter()
    stats = {"frames": n, "render_s": 0.0, "restructures": 0}
    bar = Progress(n, f"{path.name}", enabled=progress)
    with GlobeFrames(design, look, anim, seed, seconds, view) as fr:

        def frames():
            for t in times:
                t0 = time.perf_counter()
                img = fr.frame(float(t))
                stats["render_s"] += time.perf_counter() - t0
                bar.step()
                yield img

        with atomic_path(path) as tmp:
            write_frames(ext, tmp, frames(), view.size, fps, encoding or crf)
    stats["total_s"] = time.perf_counter() - t_start
    stats["encode_s"] = stats["total_s"] - stats["render_s"]
    return stats


__all__ = ["GlobeFrames", "design_at", "points_at", "write_globe_video"]
