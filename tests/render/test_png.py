"""The streaming PNG writer and the test reader (no GL)."""

from __future__ import annotations

import io

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from freeform.render.png import PngWriter, read_png, write_png


@settings(max_examples=30, deadline=None)
@given(
    st.integers(1, 17),
    st.integers(1, 13),
    st.sampled_from([3, 4]),
    st.integers(1, 5),
    st.integers(0, 2**32 - 1),
)
def test_streamed_bands_round_trip(w, h, ch, band, seed) -> None:
    rng = np.random.default_rng(seed)
    img = rng.integers(0, 256, size=(h, w, ch), dtype=np.uint8)
    img[: h // 2] = img[0]  # flat runs exercise the Up filter, noise the others
    buf = io.BytesIO()
    writer = PngWriter(buf, w, h, ch)
    for y in range(0, h, band):
        writer.write_rows(img[y : y + band])
    writer.close()
    assert np.array_equal(read_png(io.BytesIO(buf.getvalue())), img)


def test_reader_handles_all_filter_types() -> None:
    # A hand-made 3×2 grey+alpha-free RGB PNG using filters 3 (Average) and 4 (Paeth).
    import struct
    import zlib

    img = np.arange(18, dtype=np.uint8).reshape(2, 3, 3) * 13
    raw = bytearray()
    prev = np.zeros(9, np.int64)
    for y, ftype in enumerate([3, 4]):
        row = img[y].ravel().astype(np.int64)
        out = []
        for x in range(9):
            left = row[x - 3] if x >= 3 else 0
            up, ul = prev[x], (prev[x - 3] if x >= 3 else 0)
            if ftype == 3:
                pred = (left + up) // 2
            else:
                p = left + up - ul
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - ul)
                pred = left if pa <= pb and pa <= pc else (up if pb <= pc else ul)
            out.append((row[x] - pred) % 256)
        raw += bytes([ftype, *out])
        prev = row

    def chunk(kind, body):
        crc = struct.pack(">I", zlib.crc32(kind + body))
        return struct.pack(">I", len(body)) + kind + body + crc

    data = (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", struct.pack(">IIBBBBB", 3, 2, 8, 2, 0, 0, 0))
        + chunk(b"IDAT", zlib.compress(bytes(raw)))
        + chunk(b"IEND", b"")
    )
    assert np.array_equal(read_png(io.BytesIO(data)), img)


def test_writer_checks_rows(tmp_path) -> None:
    with pytest.raises(ValueError):
        write_png(tmp_path / "x.png", np.zeros((2, 2), np.uint8))
    with pytest.raises(ValueError):  # too few rows: nothing is written
        write_png(
            tmp_path / "y.png", iter([np.zeros((1, 4, 4), np.uint8)]), size=(4, 2), channels=4
        )
    assert list(tmp_path.iterdir()) == []


def test_rgba_written_as_rgb_drops_alpha(tmp_path) -> None:
    img = np.random.default_rng(1).integers(0, 256, (5, 6, 4), dtype=np.uint8)
    write_png(tmp_path / "rgb.png", img, channels=3)
    assert np.array_equal(read_png(tmp_path / "rgb.png"), img[..., :3])


def test_bad_crc_is_detected() -> None:
    buf = io.BytesIO()
    w = PngWriter(buf, 1, 1, 4)
    w.write_rows(np.zeros((1, 1, 4), np.uint8))
    w.close()
    data = bytearray(buf.getvalue())
    data[20] ^= 0xFF  # inside IHDR
    with pytest.raises(ValueError, match="CRC"):
        read_png(io.BytesIO(bytes(data)))
