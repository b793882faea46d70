"""The ``video`` row of ``freeform bench``: a 10 s loop at 1080p30 of about 300 rosettes.

:func:`bench_video` renders the loop as ``freeform video`` does (interlaced, the live per-frame
path on the headless EGL context, H.264 through imageio-ffmpeg's ffmpeg) into a temporary file
and returns one row: frames, wall time, frames per second of the whole job, and how the time
splits between the frames (evaluate + upload + draw + read back) and the encoder (what is left:
ffmpeg's conversion and compression, which runs in its own process alongside).
"""

from __future__ import annotations

import tempfile
from pathlib import Path


def bench_video(quick: bool = False) -> dict:
    """One row: ``{"what", "rosettes", "frames", "size", "seconds", "fps", "render_s",
    "encode_s", "bytes"}`` (``quick``: 1 s at 320×180, for smoke tests)."""
    from freeform.bench.sizes import ROSETTE_POINTS
    from freeform.engine.animation import Animation
    from freeform.engine.complex.generators import delaunay
    from freeform.engine.design.planar import build_design
    from freeform.export.video.loop import write_video
    from freeform.render.style.look import Look

    seconds, fps, size = (1.0, 10, (320, 180)) if quick else (10.0, 30, (1920, 1080))
    d = build_design(delaunay(ROSETTE_POINTS[300], seed=1))
    with tempfile.TemporaryDirectory(prefix="freeform-bench-") as tmp:
        out = Path(tmp) / "loop.mp4"
        stats = write_video(
            out, d, Look(style="interlaced"), Animation(), 1, seconds, fps, size, progress=False
        )
        nbytes = out.stat().st_size
    return {
        "what": f"video {seconds:g} s at {size[1]}p{fps:g}, MP4",
        "rosettes": int(d.kept.sum()),
        "frames": stats["frames"],
        "size": f"{size[0]}x{size[1]}",
        "seconds": stats["total_s"],
        "fps": stats["frames"] / stats["total_s"],
        "render_s": stats["render_s"],
        "encode_s": stats["encode_s"],
        "bytes": nbytes,
    }


def format_video(row: dict) -> str:
    """The video row as one table line."""
    if "error" in row:
        return f"\nvideo: not measured ({row['error']})"
    return (
        f"\n{row['what']}, {row['rosettes']} rosettes: {row['seconds']:.1f} s "
        f"({row['fps']:.1f} frames/s; render {row['render_s']:.1f} s, encode "
        f"{row['encode_s']:.1f} s), {_size(row['bytes'])}"
    )


def _size(nbytes: int) -> str:
    """A file size in MB, or in kB below a tenth of a MB (a --quick video)."""
    return f"{nbytes / 1e6:.1f} MB" if nbytes >= 100_000 else f"{nbytes / 1e3:.0f} kB"
