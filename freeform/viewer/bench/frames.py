"""The ``viewer`` section of ``freeform bench``: frame times of the live viewer, measured.

The viewer runs for real (window, panel, animation of τ and θ) on a Delaunay design of about
1,000 rosettes (1,270 blue-noise points, seed 1) in a 1280×720 window, with vsync off and the
clock stepping 1/60 s per frame; without ``--quick`` also with ``--samples 4`` and in windows
of 1920×1080 and 3840×2160 (``WINDOWS``). Each row names its window (``size``) and its
multisampling (``samples``, and ``msaa`` as before). Three numbers per frame, median and 99th
percentile:

- ``update+upload``: new coordinates for (τ, θ) (``Model.live``) and the drawing's
  ``update`` (what it sends to the GPU): the part with the 16.7 ms (60 fps) target;
- ``pattern draw``: drawing the design into the pattern texture, waited for (``ctx.finish``);
- ``full frame``: everything from polling events to the buffer swap (the UI included).

And, without ``--quick``, a globe of 300 rosettes (``sphere --points 300``) in the lines and
interlaced styles, τ and θ animating and the globe turning as in an exhibition, without the
panel.

Without a display (``DISPLAY`` unset, or glfw cannot open a window) the section is a one-line
note instead of rows; it never fails the benchmark.

The measurement runs in a child process (``python -m freeform.viewer.bench.frames``): the
benchmark's other sections make a headless EGL context current on the main thread, and a glfw
window's GLX context cannot then be made current in the same process (X error BadAccess, fatal),
besides which a fresh process measures the viewer as a user starts it.
"""

from __future__ import annotations

import json
import logging
import os
import subprocess
import sys

import numpy as np

#: the design measured: points of a blue-noise Delaunay complex → about 1,000 rosettes
POINTS = {False: 1300, True: 210}
#: the globe measured (``globe`` rows): points of ``sphere --points N`` (300, as the globe
#: section), in each style, turning as in an exhibition and without the panel (it hides it)
GLOBE_POINTS = {False: 300, True: 60}
GLOBE_STYLES = ("lines", "interlaced")
#: the other windows measured (full run): (size, samples) after the 1280×720 default: that
#: window with 4× multisampling (the default before the strokes' coverage sufficed), 1080p, 4K
WINDOWS = (((1280, 720), 4), ((1920, 1080), 0), ((3840, 2160), 0))


def _stats(name: str, values: list[float], rosettes: int, size, drawing: str, samples: int) -> dict:
    ms = np.asarray(values, dtype=np.float64) * 1e3
    return {
        "part": name,
        "rosettes": rosettes,
        "size": f"{size[0]}x{size[1]}",
        "frames": int(len(ms)),
        "ms_median": float(np.median(ms)) if len(ms) else float("nan"),
        "ms_p99": float(np.percentile(ms, 99)) if len(ms) else float("nan"),
        "drawing": drawing,
        "msaa": samples,
        "samples": samples,  # the same, by the name of the viewer's flag (--samples)
    }


def bench_viewer(quick: bool = False, timeout_s: float = 900.0) -> list[dict] | str:
    """Rows (update+upload, pattern draw, full frame) or a note saying why there are none;
    without ``quick``, also those of the other ``WINDOWS`` and of a turning globe in
    ``GLOBE_STYLES``."""
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        return "no display (DISPLAY is not set): run `xvfb-run -a freeform bench` to measure it"
    rows = _child(["--quick"] if quick else [], timeout_s)
    for (w, h), samples in () if quick or isinstance(rows, str) else WINDOWS:
        more = _child(["--size", f"{w}x{h}", "--samples", str(samples)], timeout_s)
        rows += more if isinstance(more, list) else []
    for style in () if quick or isinstance(rows, str) else GLOBE_STYLES:
        more = _child(["--globe", style], timeout_s)
        rows += more if isinstance(more, list) else []
    return rows


def _child(args: list[str], timeout_s: float) -> list[dict] | str:
    cmd = [sys.executable, "-m", "freeform.viewer.bench.frames", *args]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s)
    except subprocess.TimeoutExpired:
        return f"the viewer benchmark took more than {timeout_s:g} s; stopped"
    try:
        return json.loads(p.stdout.strip().splitlines()[-1])
    except (ValueError, IndexError):
        tail = (p.stderr.strip().splitlines() or ["no output"])[-1]
        return f"the viewer benchmark failed (exit status {p.returncode}): {tail}"


def measure(
    quick: bool = False,
    frames: int | None = None,
    size: tuple[int, int] = (1280, 720),
    samples: int | None = None,
    globe_style: str | None = None,
) -> list[dict] | str:
    """The measurement itself, in this process (see the module docstring). ``globe_style``:
    a globe of ``GLOBE_POINTS`` in that style instead, turning as in an exhibition."""
    from freeform.render.errors import RenderError
    from freeform.viewer.drawing import DRAWING

    frames = frames or (8 if quick else 40)
    warmup = 3
    times: dict[str, list[float]] = {"update": [], "draw": [], "frame": []}
    viewer_log = logging.getLogger("freeform.viewer")
    level = viewer_log.level
    viewer_log.setLevel(logging.WARNING)
    try:
        app = _app(quick, frames + warmup, size, samples, globe_style, _timer(times, warmup))
        status = app.run()
    except RenderError as e:
        return f"no display or no OpenGL window ({e})"
    finally:
        viewer_log.setLevel(level)
    if status != 0 or not times["frame"]:
        return f"the viewer did not run (exit status {status})"
    ros, msaa = app.state.rosettes, app.picture.samples
    name = f"globe {globe_style}" if globe_style else DRAWING.__name__
    return [
        _stats("update+upload", times["update"], ros, size, name, msaa),
        _stats("pattern draw", times["draw"], ros, size, name, msaa),
        _stats("full frame", times["frame"], ros, size, name, msaa),
    ]


def _app(quick: bool, frames: int, size, samples, globe_style: str | None, after):
    """The viewer on the measured design, animating, vsync off, the clock stepping 1/60 s."""
    from freeform.engine.complex.generators import delaunay
    from freeform.render.style.look import Look
    from freeform.sources import Source, load_globe
    from freeform.viewer.app import App, Hooks, Options
    from freeform.viewer.builder import BuildRequest
    from freeform.viewer.state import AppState

    n_points = GLOBE_POINTS[bool(quick)] if globe_style else POINTS[bool(quick)]
    kind = "sphere" if globe_style else "delaunay"
    source = Source(complex=kind, points=n_points, seed=1)
    look = Look(style=globe_style) if globe_style else Look()
    state = AppState(source=source, animate=True, look=look, show_ui=not globe_style)
    opt = Options(
        size=size, vsync=False, frames=frames, dt=1 / 60, finish_draw=True, samples=samples
    )
    cx = load_globe(source) if globe_style else delaunay(n_points, seed=1)
    request = BuildRequest(source, state.params, complex=cx)
    return App(state, opt, request, Hooks(after_frame=after))


def _timer(times: dict[str, list[float]], warmup: int):
    """The after-frame hook that records each frame's (update, draw, frame) seconds once the
    design shows, after ``warmup`` frames; a globe turns slowly, as in an exhibition."""
    from freeform.viewer.globe import GlobeCamera

    seen = {"n": 0}

    def after(app) -> None:
        if isinstance(app.state.camera, GlobeCamera):  # the exhibition's slow turn
            app.state.camera = app.state.camera.spun(app.state.clock_s)
        if app.frames_shown == 0:
            return
        seen["n"] += 1
        if seen["n"] <= warmup:
            return
        upd, drw, frm = app.last_timing
        if upd is not None:
            times["update"].append(upd)
        if drw is not None:
            times["draw"].append(drw)
        times["frame"].append(frm)

    return after


def _option(args: list[str], name: str) -> str | None:
    return args[args.index(name) + 1] if name in args else None


if __name__ == "__main__":
    args = sys.argv[1:]
    size = _option(args, "--size")
    samples = _option(args, "--samples")
    print(
        json.dumps(
            measure(
                quick="--quick" in args,
                size=tuple(int(v) for v in size.split("x")) if size else (1280, 720),
                samples=int(samples) if samples is not None else None,
                globe_style=_option(args, "--globe"),
            )
        )
    )
