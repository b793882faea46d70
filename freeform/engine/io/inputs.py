"""Reading an input file's bytes, bounded: the one reader under every file a command is given
(design and complex files, regions, frames, points, density images).

It refuses, naming the file: a folder, a missing file, something that is not a regular file (a
FIFO or a device would block or never end), an unreadable file, and one over its byte limit
(engine/limits.py). It reads at most one byte past the limit, never the whole of a huge file.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

from freeform.engine.errors import DesignFileError, FreeformError
from freeform.engine.limits import check, limit


def read_input(
    path: str | os.PathLike,
    what: str = "file",
    limit_name: str = "input_bytes",
    error: type[FreeformError] = DesignFileError,
    name: str | None = None,
) -> bytes:
    """The bytes of ``path``; ``what`` names the kind of file in messages ("region file"),
    ``error`` is the exception raised, ``name`` how the file is named (default: the path).

    >>> read_input("/", "points file", name="pts")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    freeform.engine.errors.DesignFileError: pts: is a directory, not a points file
    """
    p = Path(path)
    name = str(path) if name is None else name
    try:
        st = os.stat(p)
    except FileNotFoundError:
        raise error(f"{name}: no such {what}") from None
    except (OSError, ValueError) as e:  # a loop of links, a name too long, a NUL
        raise error(f"{name}: cannot read: {_reason(e)}") from None
    if stat.S_ISDIR(st.st_mode):
        raise error(f"{name}: is a directory, not a {what}")
    if not stat.S_ISREG(st.st_mode):
        raise error(f"{name}: is not a regular file (a {what} is read whole)")
    check(limit_name, st.st_size, f"{name}: size")
    try:
        with p.open("rb") as fh:
            raw = fh.read(int(limit(limit_name)) + 1)
    except OSError as e:
        raise error(f"{name}: cannot read: {_reason(e)}") from None
    check(limit_name, len(raw), f"{name}: size")  # a file that grew while it was read
    return raw


def _reason(e: Exception) -> str:
    if isinstance(e, OSError):
        return e.strerror or type(e).__name__
    return str(e) or type(e).__name__
