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
    Infinity pass, to be refused by name where they stand (vertex 3 has a non-finite ...)."""
    depth = _max_depth(text)
    if depth > limit("json_depth"):
        raise DesignFileError(
            f"{source}: brackets nested {depth} deep; a design file needs at most "
            f"{int(limit('json_depth'))}"
        )
    try:
        return json.loads(text, parse_int=_number(int, source), parse_float=_number(float, source))
    except json.JSONDecodeError as e:
        raise DesignFileError(
            f"{source}: not valid JSON (line {e.lineno}, column {e.colno}: {e.msg})"
        ) from None
    except RecursionError:
        raise DesignFileError(f"{source}: brackets nested too deep") from None


def _number(kind, source: str):
    most = int(limit("number_chars"))

    def parse(text: str):
        if len(text) > most:
            raise DesignFileError(
                f"{source}: a number of {len(text)} characters ({text[:20]}…); numbers in a "
                f"design file have at most {most}"
            )
        return kind(text)

    return parse


def _max_depth(text: str) -> int:
    """Deepest bracket nesting outside strings (one vectorised pass over the bytes)."""
    b = np.frombuffer(text.encode("utf-8"), np.uint8)
    if not len(b):
        return 0
    quote = b == ord('"')
    escaped = np.zeros(len(b), bool)
    escaped[1:] = b[:-1] == ord("\\")  # a \" inside a string; \\" is rare enough to ignore
    quote &= ~escaped
    inside = (np.cumsum(quote) % 2 == 1) & ~quote
    step = np.zeros(len(b), np.int64)
    step[(b == ord("[")) | (b == ord("{"))] = 1
    step[(b == ord("]")) | (b == ord("}"))] = -1
    step[inside] = 0
    return int(np.cumsum(step).max(initial=0))
