"""JSON input the engine can take: bounded nesting, bounded number lengths, bounded gzip.

The standard decoder turns a 5,000-digit integer into a ``ValueError`` deep inside, recurses
into 100,000 nested brackets, and a small .gz file may unpack to gigabytes. These readers
refuse each of those first, with a line naming the file.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np

from freeform.engine.errors import DesignFileError
from freeform.engine.limits import check, limit


def gunzip(raw: bytes, source: str) -> bytes:
    """Decompress, stopping at the file-size limit (a small .gz may unpack to gigabytes)."""
    import zlib

    most = int(limit("file_bytes"))
    try:
        d = zlib.decompressobj(wbits=31)
        out = d.decompress(raw, most + 1)
    except zlib.error as e:
        raise DesignFileError(f"{source}: not a readable gzip file: {e}") from None
    if not d.eof and len(out) <= most:
        raise DesignFileError(f"{source}: not a readable gzip file: it ends too soon")
    check("file_bytes", len(out), f"{source}: size once decompressed")
    return out


def loads_text(text: str, source: str) -> Any:
    """JSON text → data, refusing what the engine cannot take: nesting deeper than the limit,
    a number longer than the limit (a 400-digit coordinate, a 5,000-digit index). NaN and
    Infinity pass, to be refused by name where they stand (vertex 3 has a non-finite ...).

    Both limits are found by a vectorised pass over the bytes (:func:`scan`) before anything is
    parsed; then orjson parses (fast: 10⁶ faces in about a second), and the standard parser
    only where orjson refuses (NaN, Infinity, integers beyond 64 bits, or an error to report)."""
    raw = text.encode("utf-8")
    depth, number = scan(raw)
    if depth > limit("json_depth"):
        raise DesignFileError(
            f"{source}: brackets nested {depth} deep; a design file needs at most "
            f"{int(limit('json_depth'))}"
        )
    if number is not None:
        length, head = number
        raise DesignFileError(
            f"{source}: a number of {length} characters ({head}…); numbers in a design file "
            f"have at most {int(limit('number_chars'))}"
        )
    import orjson

    try:
        return orjson.loads(raw)
    except orjson.JSONDecodeError:
        pass
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise DesignFileError(
            f"{source}: not valid JSON (line {e.lineno}, column {e.colno}: {e.msg})"
        ) from None
    except RecursionError:
        raise DesignFileError(f"{source}: brackets nested too deep") from None


#: the bytes a JSON number is made of
_NUMBER_BYTES = np.zeros(256, bool)
_NUMBER_BYTES[np.frombuffer(b"0123456789+-.eE", np.uint8)] = True
#: bytes scanned at a time (the scan's memory is a few times this)
_CHUNK = 1 << 24


def scan(raw: bytes) -> tuple[int, tuple[int, str] | None]:
    """The deepest bracket nesting outside strings, and the first number (a run of number
    bytes outside strings) longer than the limit as (length, its first 20 characters), or
    None. One vectorised pass, chunk by chunk, carrying the state across chunks: whether a
    string is open, the backslashes before a quote (an odd count escapes it), the depth and
    the number being read.

    >>> scan(b'{"a": [[1, 2], "[[[["], "b": 12345}')
    (3, None)
    """
    most = int(limit("number_chars"))
    b_all = np.frombuffer(raw, np.uint8)
    in_string, slashes, depth, deepest = False, 0, 0, 0
    run, head = 0, b""
    for at in range(0, len(b_all), _CHUNK):
        b = b_all[at : at + _CHUNK]
        n = len(b)
        quote = _unescaped_quotes(b, slashes)
        slashes = _trailing_slashes(b, slashes)
        inside = np.logical_xor.accumulate(quote) ^ in_string
        in_string = bool(inside[-1])
        outside = ~inside & ~quote
        step = np.zeros(n, np.int64)
        step[(b == ord("[")) | (b == ord("{"))] = 1
        step[(b == ord("]")) | (b == ord("}"))] = -1
        step[~outside] = 0
        level = np.cumsum(step) + depth
        deepest, depth = max(deepest, int(level.max(initial=depth))), int(level[-1])
        num = _NUMBER_BYTES[b] & outside
        if run > most and not num[0]:  # the number carried in ended with the last chunk
            return deepest, (run, head.decode("ascii", "replace"))
        edges = np.flatnonzero(np.diff(np.concatenate([[False], num, [False]]).view(np.int8)))
        last = at + n >= len(b_all)
        a, z = edges[0::2], edges[1::2]
        length = z - a + np.where(a == 0, run, 0)
        done = (z < n) | last  # a run reaching the chunk's end is counted in the next one
        long = np.flatnonzero(done & (length > most))
        if len(long):
            k = int(long[0])
            piece = (head if a[k] == 0 else b"") + b[a[k] : a[k] + 20].tobytes()
            return deepest, (int(length[k]), piece[:20].decode("ascii", "replace"))
        if n and num[-1]:  # a number runs on into the next chunk
            a = int(edges[-2])
            run = n - a + (run if a == 0 else 0)
            head = ((head if a == 0 else b"") + b[a : a + 20].tobytes())[:20]
        else:
            run, head = 0, b""
    return deepest, ((run, head.decode("ascii", "replace")) if run > most else None)


def _unescaped_quotes(b: np.ndarray, carried: int) -> np.ndarray:
    """(n,) bool: the quotes of ``b`` not escaped by an odd run of backslashes before them
    (``carried``: the backslashes that ended the previous chunk)."""
    quote = b == ord('"')
    slash = b == ord("\\")
    if not quote.any() or not (carried or slash.any()):
        return quote
    idx = np.arange(len(b))
    last_other = np.maximum.accumulate(np.where(slash, -1, idx))  # last non-backslash so far
    q = np.flatnonzero(quote)
    before = np.where(q > 0, last_other[np.maximum(q - 1, 0)], -1)
    count = q - 1 - before
    count = np.where(before < 0, q + carried, count)  # backslashes back to the chunk's start
    quote[q[count % 2 == 1]] = False
    return quote


def _trailing_slashes(b: np.ndarray, carried: int) -> int:
    other = np.flatnonzero(b != ord("\\"))
    return len(b) - 1 - int(other[-1]) if len(other) else carried + len(b)
