"""``freeform video [design options] -o FILE.mp4|.gif|.webp``: the viewer's τ/θ animation as a
seamless loop, rendered headlessly (:mod:`freeform.export.video.loop`); a globe turns once per
loop (:mod:`freeform.export.video.globe`)."""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

from freeform.cli.args import (
    add_look_options,
    animation_from_args,
    design_from_args,
    look_for,
    look_from_args,
    periodic_source,
    refuse_unused_look,
    source_from_args,
    summary,
    warn_design,
)
from freeform.cli.globe import globe_design_from_args, view_from_args, wants_globe
from freeform.cli.values import parse_size
from freeform.engine.errors import ParameterError
from freeform.engine.io.atomic import check_output
from freeform.export.formats import DEFAULT_FPS, VIDEOS, default_encoding, metavar, names

if TYPE_CHECKING:
    from freeform.export.formats import Encoding


def add_command(
    subparsers: argparse._SubParsersAction, design_options: argparse.ArgumentParser
) -> None:
    """Add the ``video`` subcommand."""
    v = subparsers.add_parser(
        "video",
        parents=[design_options],
        help=f"render the τ/θ animation as a seamless loop ({names(VIDEOS)})",
        description="Render the viewer's τ/θ animation headlessly (EGL) as a loop of S seconds "
        "whose frame after the last is its first. MP4 needs imageio-ffmpeg, GIF and WebP need "
        "Pillow.",
    )
    v.add_argument("-o", "--output", required=True, metavar=metavar(VIDEOS))
    v.add_argument("--seconds", type=float, default=10.0, metavar="S", help="loop length (10)")
    v.add_argument(
        "--fps",
        type=float,
        default=None,
        metavar="F",
        help="frames per second (default: "
        + ", ".join(f"{DEFAULT_FPS[s]:g} for {VIDEOS[s]}" for s in VIDEOS)
        + ")",
    )
    v.add_argument("--size", default="1280x720", metavar="WxH", help="frame size (1280x720)")
    v.add_argument(
        "--crf",
        type=int,
        default=None,
        metavar="Q",
        help=f"MP4 quality, 0 (lossless) to 51 ({default_encoding('crf')})",
    )
    v.add_argument(
        "--quality",
        type=int,
        default=None,
        metavar="Q",
        help=f"WebP quality, 0 to 100 ({default_encoding('quality')}); each frame is coded as its "
        "change from the last",
    )
    v.add_argument(
        "--colors",
        type=int,
        default=None,
        metavar="N",
        help=f"GIF palette size, 2 to 255 ({default_encoding('colors')}); more colours, a larger "
        "file",
    )
    v.add_argument(
        "--view",
        default=None,
        metavar="LON,LAT",
        help="a globe (a sphere complex; any other design lifted onto the sphere): the point "
        "facing the eye at the start, in degrees (30,20); it turns once per loop",
    )
    add_look_options(v)
    a = v.add_argument_group(
        "animation (as the viewer's, θ in degrees; each sweep's period is made a whole "
        "fraction of the loop)"
    )
    a.add_argument("--tau-range", metavar="A:B", help="τ sweep (0.7:0.9)")
    a.add_argument("--theta-range", metavar="A:B", help="θ sweep in degrees (62:80)")
    a.add_argument(
        "--tau-sweeps",
        type=int,
        metavar="N",
        help="τ sweeps out and back per loop (default: nearest to S/17 s, at least 1)",
    )
    a.add_argument(
        "--theta-sweeps",
        type=int,
        metavar="N",
        help="θ sweeps per loop (default: nearest to S/23 s, at least 1)",
    )
    a.add_argument("--waveform", choices=("sine", "smooth"), help="shape of both sweeps (sine)")
    a.add_argument("--still", choices=("tau", "theta"), help="keep this one still")
    v.set_defaults(func=cmd_video)


def cmd_video(a: argparse.Namespace) -> int:
    """Check the encoder and the options, then write the plane's loop or the globe's turn."""
    from freeform.export.video.encoders import check_encoder
    from freeform.export.video.loop import frame_count, loop_animation

    out = Path(a.output)
    size = parse_size(a.size)
    ext = check_encoder(out, size)  # before the design is built: a missing encoder fails at once
    a.encoding = _encoding(a, ext)
    if a.fps is None:
        a.fps = DEFAULT_FPS[ext]
    frame_count(a.seconds, a.fps, size, ext)  # the frames within the limits, before any work
    check_output(out)
    look = look_from_args(a)
    a.tau_period = a.theta_period = None  # the loop sets the periods
    anim = animation_from_args(a, exhibition=False)
    sweeps = {"tau": a.tau_sweeps, "theta_deg": a.theta_sweeps}
    anim = loop_animation(anim, a.seconds, sweeps)
    src = source_from_args(a)
    refuse_unused_look(a, periodic_source(src))
    if wants_globe(a, src):  # a sphere complex, or --view: a turning globe
        return _globe_video(a, src, out, size, look, anim)
    return _plane_video(a, src, out, size, look, anim)


#: each encoding flag and the file type it is for
ENCODING_FLAGS = {"crf": ".mp4", "quality": ".webp", "colors": ".gif"}


def _encoding(a: argparse.Namespace, ext: str) -> Encoding:
    """The encoder's settings the flags give; a flag for another file type is refused."""
    from freeform.export.formats import Encoding

    given = {k: getattr(a, k) for k in ENCODING_FLAGS if getattr(a, k) is not None}
    for name in given:
        if ENCODING_FLAGS[name] != ext:
            kind = ENCODING_FLAGS[name][1:].upper()
            raise ParameterError(f"--{name} is for {kind} files, not {ext[1:].upper()}")
    try:
        return Encoding(**given)
    except ParameterError as e:
        raise e.named(lambda n: f"--{n}") from None


def _plane_video(a: argparse.Namespace, src, out: Path, size, look, anim) -> int:
    from freeform.export.video.loop import write_video

    d = design_from_args(a, src)
    look = look_for(look, a, d.structure.packing.geometry)
    anim = _auto_tau_still(d, anim)
    seed = src.seed  # the viewer's phases for the seed
    stats = write_video(
        out, d, look, anim, seed, a.seconds, a.fps, size, encoding=a.encoding, progress=None
    )
    print(
        f"wrote {out}: {stats['frames']} frames, {a.seconds:g} s at {a.fps:g} fps, "
        f"{size[0]}x{size[1]}, in {stats['total_s']:.1f} s; {summary(d, look)}"
    )
    warn_design(d, src)  # at the design's own parameters (the loop sweeps around them)
    return 0


def _auto_tau_still(d, anim):
    """The loop's animation for design ``d``: with auto τ, τ does not move (one optimised τ
    field; a moving start would re-optimise every frame), with a note saying so."""
    if d.params.tau_auto and anim.tau.enabled:
        anim = replace(anim, tau=replace(anim.tau, enabled=False))
        print(
            "freeform: note: --tau auto keeps the optimised per-circle τ; only θ moves",
            file=sys.stderr,
        )
    return anim


def _globe_video(a: argparse.Namespace, src, out: Path, size, look, anim) -> int:
    from freeform.export.video.globe import write_globe_video

    d = globe_design_from_args(a, src)
    anim = _auto_tau_still(d, anim)
    view = view_from_args(a, size)
    stats = write_globe_video(
        out, d, look, anim, src.seed, a.seconds, a.fps, view, encoding=a.encoding
    )
    print(
        f"wrote {out}: {stats['frames']} frames, {a.seconds:g} s at {a.fps:g} fps, "
        f"{size[0]}x{size[1]}, a globe turning once, in {stats['total_s']:.1f} s"
    )
    return 0
