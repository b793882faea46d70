"""Encoders of ``freeform video``: MP4 through imageio-ffmpeg's ffmpeg, GIF and WebP through
Pillow, each behind a check that names a missing one in one line, and a temporary file beside
the target that is renamed over it only when complete (atomic output).

Frames are (H, W, 3) uint8 arrays, row 0 the top, given as an iterator: MP4 and WebP encode them
as they come; a GIF is held whole (Pillow's writer compares every frame with the last).

ffmpeg runs as a child that dies with this process (Linux: ``PR_SET_PDEATHSIG``, set by a
small launcher that then becomes ffmpeg), so a killed ``freeform video`` leaves no encoder
writing on; its ``.part`` file is swept when the same output is next written
(:mod:`freeform.engine.io.atomic`).
"""

from __future__ import annotations

import contextlib
import os
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from fractions import Fraction
from pathlib import Path

import numpy as np

from freeform.engine.errors import FreeformError, ParameterError
from freeform.export.formats import VIDEOS, Encoding, choose

FORMATS = tuple(VIDEOS)


class EncoderError(FreeformError):
    """The encoder for the chosen file type is not installed or not usable."""


def _pil(fmt: str):
    try:
        from PIL import Image, features
    except ImportError:
        raise EncoderError(
            f"{fmt} needs the Pillow package: pip install pillow "
            "(in a checkout of freeform: pip install '.[video]')"
        ) from None
    if fmt == "WebP" and not features.check("webp"):
        raise EncoderError("WebP: this Pillow was built without WebP support (libwebp)")
    return Image


def _ffmpeg_exe() -> str:
    try:
        import imageio_ffmpeg
    except ImportError:
        raise EncoderError(
            "MP4 needs the imageio-ffmpeg package (it ships an ffmpeg binary): "
            "pip install imageio-ffmpeg (in a checkout of freeform: pip install '.[video]')"
        ) from None
    try:
        return imageio_ffmpeg.get_ffmpeg_exe()
    except RuntimeError as e:
        raise EncoderError(f"MP4: imageio-ffmpeg found no ffmpeg binary ({e})") from None


def check_encoder(path: Path, size: tuple[int, int]) -> str:
    """The file type of ``path`` ('.mp4', '.gif', '.webp') once its encoder is known to work;
    one-line errors for an unknown type, a missing encoder, or odd MP4 sizes."""
    ext = path.suffix.lower()
    if ext not in FORMATS:
        raise ParameterError(f"-o {path}: choose {choose(VIDEOS)} file name")
    if ext == ".mp4":
        _ffmpeg_exe()
        if size[0] % 2 or size[1] % 2:
            raise ParameterError(
                f"--size {size[0]}x{size[1]}: MP4 (H.264, yuv420p) needs an even width and height"
            )
    else:
        _pil("GIF" if ext == ".gif" else "WebP")
    return ext


def ffmpeg_command(exe: str, path: Path, size, fps: float, crf: int) -> list[str]:
    """ffmpeg's arguments: raw RGB frames on its standard input, H.264 in an MP4 at ``path``."""
    return [
        *(exe, "-y", "-f", "rawvideo", "-vcodec", "rawvideo", "-s", f"{size[0]}x{size[1]}"),
        *("-pix_fmt", "rgb24", "-r", str(Fraction(fps).limit_denominator()), "-i", "-"),
        *("-vcodec", "libx264", "-pix_fmt", "yuv420p", "-v", "error"),
        # veryfast: about 3x the frames per second of x264's default (medium) on line art
        # at 1080p, files no larger (measured); the encoder shares the cores with llvmpipe
        *("-crf", str(crf), "-preset", "veryfast", "-movflags", "+faststart", "-f", "mp4"),
        str(path),
    ]


#: run by the launcher: the death signal first (it survives exec), then become ffmpeg; if this
#: process is already gone, stop (the signal would never come)
_LAUNCH = (
    "import ctypes, os, signal, sys\n"
    "ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG\n"
    "if os.getppid() != int(sys.argv[1]):\n"
    "    os._exit(1)\n"
    "os.execv(sys.argv[2], sys.argv[2:])\n"
)


def start_ffmpeg(cmd: list[str], log) -> subprocess.Popen:
    """ffmpeg as a child in its own process group (a Ctrl-C reaches only this process, which
    stops it), killed by the kernel when this process dies (Linux; elsewhere ffmpeg stops at
    the end of its input). Its messages go to ``log`` (a binary file), read back on failure."""
    if sys.platform.startswith("linux"):
        cmd = [sys.executable, "-I", "-S", "-c", _LAUNCH, str(os.getpid()), *cmd]
    return subprocess.Popen(
        cmd,
        stdin=subprocess.PIPE,
        stdout=subprocess.DEVNULL,
        stderr=log,
        process_group=0,
    )


def _write_mp4(tmp: Path, frames: Iterator[np.ndarray], size, fps: float, crf: int) -> None:
    with tempfile.TemporaryFile() as log:
        try:
            proc = start_ffmpeg(ffmpeg_command(_ffmpeg_exe(), tmp, size, fps, crf), log)
        except OSError as e:
            raise EncoderError(f"MP4: ffmpeg did not start ({_first_line(e)})") from None
        _send_frames(proc, frames, log)


def _send_frames(proc: subprocess.Popen, frames: Iterator[np.ndarray], log) -> None:
    """Every frame to ffmpeg's input, then its end; ffmpeg is killed if the frames fail."""
    try:
        for f in frames:
            try:
                proc.stdin.write(memoryview(np.ascontiguousarray(f, np.uint8)).cast("B"))
            except OSError as e:  # ffmpeg died: disk full, killed, ...
                raise EncoderError(f"MP4: ffmpeg stopped ({_first_line(e)})") from None
        with contextlib.suppress(OSError):
            proc.stdin.close()
        if proc.wait() != 0:
            raise EncoderError(f"MP4: ffmpeg stopped ({_said(log, proc.returncode)})")
    finally:
        if proc.poll() is None:  # the frames failed: the part is deleted, stop at once
            proc.kill()
            proc.wait()


def _said(log, status: int) -> str:
    """ffmpeg's first line of messages, or its exit status."""
    with contextlib.suppress(OSError, ValueError):
        log.seek(0)
        text = log.read(400).decode("utf-8", "replace").strip()
        if text:
            return text.splitlines()[0]
    return f"exit status {status}"


def _first_line(e: BaseException) -> str:
    text = str(e).strip()
    return text.splitlines()[0] if text else type(e).__name__


def _write_gif(tmp: Path, frames: Iterator[np.ndarray], fps: float, colors: int) -> None:
    """One palette of ``colors`` for the whole loop, from frames spread over it (a palette per
    frame would flicker; the first frame's alone misses colours the loop shows later: as τ and
    θ move, a face colour grows from a few pixels to a seventh of the picture), no dithering (it
    would shimmer frame to frame); every later frame stores only the pixels that changed, the
    others in one transparent index drawn over the last frame (a loop of line art changes along
    its lines, not in its faces: a third of the size). The loop's frames are held until the
    palette is made (Pillow's writer holds them all anyway, as palette indices)."""
    Image = _pil("GIF")
    held = list(frames)
    palette_of = _loop_palette(Image, held, colors)
    pal = palette_of.getpalette()[: 3 * colors]
    pal += [0, 0, 0] * (256 - colors)
    clear = colors  # the index of "unchanged"

    def quantized(f: np.ndarray) -> np.ndarray:
        return np.asarray(Image.fromarray(f).quantize(palette=palette_of, dither=Image.Dither.NONE))

    first = quantized(held[0])

    def indexed() -> Iterator:
        last = first
        for i in range(1, len(held)):
            now = quantized(held[i])
            held[i] = None  # the RGB frame is no longer needed
            im = Image.fromarray(np.where(now == last, clear, now).astype(np.uint8), mode="P")
            im.putpalette(pal)
            last = now
            yield im

    head = Image.fromarray(first, mode="P")
    head.putpalette(pal)
    head.save(
        tmp,
        format="GIF",
        save_all=True,
        append_images=indexed(),
        duration=max(2, round(100.0 / fps)) * 10,  # GIF counts centiseconds
        loop=0,
        optimize=False,
        disposal=1,  # draw over the last frame
        transparency=clear,
    )


#: how many frames, spread over the loop, a GIF's palette is made from
PALETTE_FRAMES = 8


def _loop_palette(Image, frames: list[np.ndarray], colors: int):
    """A palette image of ``colors`` for the whole loop: median cut over every other pixel of
    :data:`PALETTE_FRAMES` frames spread over it, refined by three k-means passes (at 18
    colours the antialiased edges come near what median cut alone gets at 32: a mean error of
    8-10 in the sum of the channels against 11, measured on a torus-hex loop)."""
    picks = np.unique(np.linspace(0, len(frames) - 1, PALETTE_FRAMES).round().astype(int))
    sample = np.concatenate([frames[i][::2, ::2] for i in picks], axis=0)
    return Image.fromarray(np.ascontiguousarray(sample)).quantize(
        colors, dither=Image.Dither.NONE, kmeans=3
    )


def _write_webp(tmp: Path, frames: Iterator[np.ndarray], fps: float, quality: int) -> None:
    """Lossy at ``quality``, each frame coded as its change from the last where that is smaller
    (keyframes only at the start: a loop is watched, not scrubbed), lossless where that is
    smaller still (``allow_mixed``): at 640x640 about a third of the size of frames coded whole,
    the outlines as sharp."""
    Image = _pil("WebP")
    it = iter(frames)
    first = Image.fromarray(next(it))
    first.save(
        tmp,
        format="WEBP",
        save_all=True,
        append_images=(Image.fromarray(f) for f in it),
        duration=round(1000.0 / fps),
        loop=0,
        lossless=False,
        quality=quality,
        method=1,  # at 640x640: method 0 doubles the file, 2 costs twice the time for 1 % less
        minimize_size=True,
        allow_mixed=True,
        kmin=9999,
        kmax=10000,
    )


def write_frames(
    ext: str, tmp: Path, frames: Iterator[np.ndarray], size, fps, encoding: Encoding | int
) -> None:
    """Encode ``frames`` into ``tmp`` as ``ext`` ('.mp4', '.gif' or '.webp') with the
    ``encoding``'s setting for it (an int: the MP4's crf); a failing encoder (a full disk, a
    dead ffmpeg) is an ``EncoderError`` of one line."""
    enc = encoding if isinstance(encoding, Encoding) else Encoding(crf=encoding)
    if ext == ".mp4":
        _write_mp4(tmp, frames, size, fps, enc.crf)
        return
    try:
        if ext == ".gif":
            _write_gif(tmp, frames, fps, enc.colors)
        else:
            _write_webp(tmp, frames, fps, enc.quality)
    except OSError as e:
        what = ext[1:].upper()
        raise EncoderError(f"{what}: Pillow could not write ({_first_line(e)})") from None
