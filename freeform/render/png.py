"""A small streaming PNG writer (8-bit RGBA or RGB) and a reader for tests.

The writer takes the image in horizontal bands, filters each row (None, Sub or Up, chosen per row by
the usual minimum-sum-of-absolute-values heuristic, vectorised over the band), deflates with zlib
and emits IDAT chunks as compressed data accumulates, so a 16384 × 16384 image never has to exist in
memory at once. Files are written atomically (``freeform.engine.io.atomic.atomic_open``): an
interrupted render leaves no half-written PNG behind.
"""

from __future__ import annotations

import os
import struct
import zlib
from collections.abc import Iterable
from typing import BinaryIO

import numpy as np

from freeform.engine.io.atomic import atomic_open

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_CHUNK_BYTES = 1 << 20


def _chunk(fh: BinaryIO, kind: bytes, data: bytes) -> None:
    fh.write(struct.pack(">I", len(data)))
    fh.write(kind)
    fh.write(data)
    fh.write(struct.pack(">I", zlib.crc32(data, zlib.crc32(kind)) & 0xFFFFFFFF))


#: bytes of rows filtered and deflated at once
FILTER_BYTES = 4 << 20


def filter_rows(width: int, channels: int) -> int:
    """Rows the writer filters and deflates at once. The deflated bytes depend on how the
    rows are grouped into ``compress`` calls, so a caller that feeds the writer in pieces
    feeds multiples of this to write the same file as one that feeds whole bands."""
    return max(1, FILTER_BYTES // max(1, width * channels))


class PngWriter:
    """Write a PNG to an open binary file band by band.

    >>> import io
    >>> buf = io.BytesIO()
    >>> w = PngWriter(buf, 2, 1, channels=3)
    >>> w.write_rows(np.zeros((1, 2, 3), np.uint8)); w.close()
    >>> read_png(io.BytesIO(buf.getvalue())).shape
    (1, 2, 3)
    """

    def __init__(
        self,
        fh: BinaryIO,
        width: int,
        height: int,
        channels: int = 4,
        compress_level: int = 6,
        text: dict[str, str] | None = None,
        dpi: float | None = None,
    ) -> None:
        if channels not in (3, 4):
            raise ValueError(f"channels must be 3 (RGB) or 4 (RGBA), got {channels}")
        if not (1 <= width < 2**31 and 1 <= height < 2**31):
            raise ValueError(f"invalid PNG size {width}×{height}")
        self.fh, self.width, self.height, self.channels = fh, width, height, channels
        self.rows_written = 0
        self._prev = np.zeros(width * channels, dtype=np.uint8)
        self._z = zlib.compressobj(compress_level)
        self._pending: list[bytes] = []
        self._pending_size = 0
        fh.write(PNG_SIGNATURE)
        color_type = 6 if channels == 4 else 2
        _chunk(fh, b"IHDR", struct.pack(">IIBBBBB", width, height, 8, color_type, 0, 0, 0))
        if dpi is not None:  # pHYs: pixels per metre on both axes, unit 1 (the metre)
            ppm = int(round(dpi / 0.0254))
            _chunk(fh, b"pHYs", struct.pack(">IIB", ppm, ppm, 1))
        for key, value in (text or {}).items():  # tEXt: Latin-1 keyword, NUL, Latin-1 text
            _chunk(fh, b"tEXt", key.encode("latin-1") + b"\0" + value.encode("latin-1"))

    def _emit(self, data: bytes, final: bool = False) -> None:
        if data:
            self._pending.append(data)
            self._pending_size += len(data)
        if self._pending_size >= _CHUNK_BYTES or (final and self._pending):
            _chunk(self.fh, b"IDAT", b"".join(self._pending))
            self._pending, self._pending_size = [], 0

    def write_rows(self, rows: np.ndarray) -> None:
        """Append rows, ``(n, width, channels) uint8``, top to bottom."""
        rows = np.asarray(rows)
        if rows.dtype != np.uint8 or rows.shape[1:] != (self.width, self.channels):
            raise ValueError(
                f"rows must be (n, {self.width}, {self.channels}) uint8, "
                f"got {rows.shape} {rows.dtype}"
            )
        if self.rows_written + len(rows) > self.height:
            raise ValueError("more rows than the PNG's height")
        if len(rows) == 0:
            return
        # Filter in chunks of about 4 MiB so the heuristic's temporaries stay small.
        step = filter_rows(self.width, self.channels)
        for y in range(0, len(rows), step):
            self._write_chunk(rows[y : y + step])

    def _write_chunk(self, rows: np.ndarray) -> None:
        flat = rows.reshape(len(rows), -1)
        c = self.channels
        prev = np.concatenate([self._prev[None, :], flat[:-1]])
        sub = flat.copy()
        sub[:, c:] -= flat[:, :-c]  # uint8 arithmetic wraps mod 256, as PNG wants
        up = flat - prev
        cands = (flat, sub, up)  # filter types 0, 1, 2
        # Heuristic: smallest sum of the filtered bytes taken as signed values.
        cost = np.stack([np.abs(x.view(np.int8).astype(np.int16)).sum(axis=1) for x in cands])
        choice = np.argmin(cost, axis=0)
        out = np.empty((len(flat), flat.shape[1] + 1), dtype=np.uint8)
        out[:, 0] = choice
        for k, cand in enumerate(cands):
            rows_k = choice == k
            out[rows_k, 1:] = cand[rows_k]
        self._emit(self._z.compress(out.tobytes()))
        self._prev = flat[-1].copy()
        self.rows_written += len(rows)

    def close(self) -> None:
        """Finish the stream; raises if fewer rows than ``height`` were written."""
        if self.rows_written != self.height:
            raise ValueError(f"PNG has {self.rows_written} of {self.height} rows")
        self._emit(self._z.flush(), final=True)
        _chunk(self.fh, b"IEND", b"")


def write_png(
    path: str | os.PathLike,
    image: np.ndarray | Iterable[np.ndarray],
    size: tuple[int, int] | None = None,
    channels: int | None = None,
    compress_level: int = 6,
    dpi: float | None = None,
) -> None:
    """Write a PNG atomically (``dpi``: the resolution its pHYs chunk records).

    image : (H, W, 3 or 4) uint8, or an iterable of row bands ``(h_i, W, C) uint8`` (then
            ``size = (W, H)`` and ``channels`` are required). With ``channels=3`` an RGBA input
            is written as RGB (alpha dropped).
    """
    if isinstance(image, np.ndarray):
        if image.ndim != 3 or image.shape[2] not in (3, 4):
            raise ValueError(f"image must be (H, W, 3|4) uint8, got {image.shape}")
        size = (image.shape[1], image.shape[0])
        channels = channels or image.shape[2]
        bands: Iterable[np.ndarray] = (image,)
    else:
        if size is None or channels is None:
            raise ValueError("streamed bands need size=(W, H) and channels")
        bands = image
    with atomic_open(path) as fh:
        writer = PngWriter(fh, size[0], size[1], channels, compress_level, dpi=dpi)
        for band in bands:
            writer.write_rows(np.ascontiguousarray(band[..., :channels]))
        writer.close()


def _paeth(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    a, b, c = (x.astype(np.int16) for x in (a, b, c))
    p = a + b - c
    pa, pb, pc = np.abs(p - a), np.abs(p - b), np.abs(p - c)
    return np.where((pa <= pb) & (pa <= pc), a, np.where(pb <= pc, b, c)).astype(np.uint8)


def read_png(source: str | os.PathLike | BinaryIO) -> np.ndarray:
    """Decode an 8-bit, non-interlaced RGB/RGBA/grey PNG to ``(H, W, C) uint8`` (for tests:
    slow on big images). Checks chunk CRCs."""
    if hasattr(source, "read"):
        data = source.read()  # type: ignore[union-attr]
    else:
        with open(source, "rb") as fh:
            data = fh.read()
    if data[:8] != PNG_SIGNATURE:
        raise ValueError("not a PNG file")
    pos, idat, header = 8, [], None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos : pos + 4])
        kind, body = data[pos + 4 : pos + 8], data[pos + 8 : pos + 8 + length]
        (crc,) = struct.unpack(">I", data[pos + 8 + length : pos + 12 + length])
        if zlib.crc32(body, zlib.crc32(kind)) & 0xFFFFFFFF != crc:
            raise ValueError(f"bad CRC in {kind!r} chunk")
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
        pos += 12 + length
    if header is None:
        raise ValueError("PNG without IHDR")
    width, height, depth, color_type, _, _, interlace = header
    channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(color_type)
    if depth != 8 or channels is None or interlace:
        raise ValueError(
            f"unsupported PNG (bit depth {depth}, colour type {color_type}, interlace {interlace})"
        )
    raw = np.frombuffer(zlib.decompress(b"".join(idat)), dtype=np.uint8)
    stride = width * channels
    raw = raw.reshape(height, stride + 1)
    out = np.zeros((height, stride), dtype=np.uint8)
    prev = np.zeros(stride, dtype=np.uint8)
    for y in range(height):
        ftype, row = raw[y, 0], raw[y, 1:].copy()
        if ftype == 0:
            pass
        elif ftype == 2:
            row = row + prev
        elif ftype in (1, 3, 4):
            for x in range(stride):  # sequential dependency along the row
                left = row[x - channels] if x >= channels else np.uint8(0)
                upleft = prev[x - channels] if x >= channels else np.uint8(0)
                if ftype == 1:
                    pred = left
                elif ftype == 3:
                    pred = np.uint8((int(left) + int(prev[x])) // 2)
                else:
                    pred = _paeth(np.array(left), np.array(prev[x]), np.array(upleft))
                row[x] = np.uint8((int(row[x]) + int(pred)) & 0xFF)
        else:
            raise ValueError(f"bad PNG filter type {ftype} in row {y}")
        out[y] = row
        prev = row
    return out.reshape(height, width, channels)
