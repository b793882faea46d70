"""Encoders of ``freeform video``: MP4 through imageio-ffmpeg's ffmpeg, GIF and WebP through
Pillow, each behind a check that names a missing one in one line, and a temporary file beside
the target that is renamed over it only when complete (atomic output).

Frames are (H, W, 3) uint8 arrays, row 0 the top, given as an iterator: MP4 and WebP encode them
as they come; a GIF is held whole (Pillow's writer compares every frame with the last).
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from freeform.engine.errors import FreeformError, ParameterError
from freeform.export.formats import VIDEOS, choose

FORMATS = tuple(VIDEOS)

#: frames per second by format when none is asked for: a GIF or a WebP holds every frame's
#: pixels (no motion coding), so fewer frames keep a loop's file small (a 6 s 640x640 torus-hex
#: loop at its default grid: MP4 4.5 MB at 30 fps, GIF 9.6 MB at 12.5 fps, WebP 7.2 MB at 15 fps,
#: measured)
DEFAULT_FPS = {".mp4": 30.0, ".gif": 12.5, ".webp": 15.0}


@dataclass(frozen=True)
class Encoding:
    """How each format trades size for quality.

    crf     MP4 (H.264): 0 (lossless) to 51; 20 shows no loss on line art
    quality WebP: 0 to 100; with each frame coded as its change from the last, lossy or
            lossless, whichever is smaller (90: no visible loss, measured)
    colors  GIF: the one palette's size, 2 to 255 (one index more marks unchanged pixels);
            the designs' flat colours need few, and 32 leave no visible banding
    """

    crf: int = 20
    quality: int = 90
    colors: int = 32

    def __post_init__(self) -> None:
        for name, lo, hi in (("crf", 0, 51), ("quality", 0, 100), ("colors", 2, 255)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
                raise ParameterError.about(name, f" must be an integer from {lo} to {hi} (got {v})")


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


@contextlib.contextmanager
def temp_beside(path: Path) -> Iterator[Path]:
    """A temporary file name beside ``path`` (same suffix) renamed over it on success."""
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise FileNotFoundError(f"{path}: the folder {parent} does not exist")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part" + path.suffix, dir=parent)
    os.close(fd)
    try:
        yield Path(tmp)
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def _write_mp4(tmp: Path, frames: Iterator[np.ndarray], size, fps: float, crf: int) -> None:
    import imageio_ffmpeg

    w = imageio_ffmpeg.write_frames(
        str(tmp),
        size,
        fps=fps,
        codec="libx264",
        pix_fmt_in="rgb24",
        pix_fmt_out="yuv420p",
        macro_block_size=2,  # never rescale: the size was checked to be even
        # veryfast: about 3x the frames per second of x264's default (medium) on line art
        # at 1080p, files no larger (measured); the encoder shares the cores with llvmpipe
        output_params=[
            *("-crf", str(crf), "-preset", "veryfast"),
            *("-movflags", "+faststart", "-f", "mp4"),
        ],
        ffmpeg_log_level="error",
    )
    try:
        w.send(None)  # start ffmpeg
    except (OSError, RuntimeError) as e:
        raise EncoderError(f"MP4: ffmpeg did not start ({_first_line(e)})") from None
    try:
        for f in frames:
            try:
                w.send(f)
            except (OSError, RuntimeError) as e:  # ffmpeg died: disk full, killed, ...
                raise EncoderError(f"MP4: ffmpeg stopped ({_first_line(e)})") from None
    finally:
        with contextlib.suppress(OSError, RuntimeError):
            w.close()


def _first_line(e: BaseException) -> str:
    text = str(e).strip()
    return text.splitlines()[0] if text else type(e).__name__


def _write_gif(tmp: Path, frames: Iterator[np.ndarray], fps: float, colors: int) -> None:
    """One palette of ``colors`` for the whole loop, from the first frame (a palette per frame
    would flicker), no dithering (it would shimmer frame to frame); every later frame stores only
    the pixels that changed, the others in one transparent index drawn over the last frame (a
    loop of line art changes along its lines, not in its faces: a third of the size)."""
    Image = _pil("GIF")
    it = iter(frames)
    first = Image.fromarray(next(it)).quantize(colors, dither=Image.Dither.NONE)
    pal = first.getpalette()[: 3 * colors]
    pal += [0, 0, 0] * (256 - colors)
    clear = colors  # the index of "unchanged"

    def indexed() -> Iterator:
        last = np.asarray(first)
        for f in it:
            now = np.asarray(Image.fromarray(f).quantize(palette=first, dither=Image.Dither.NONE))
            im = Image.fromarray(np.where(now == last, clear, now).astype(np.uint8), mode="P")
            im.putpalette(pal)
            last = now
            yield im

    head = Image.fromarray(np.asarray(first), mode="P")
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
