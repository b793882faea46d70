"""Atomic file output: write to a temporary file beside the target, then rename over it.

A failed or interrupted write never leaves a half-written file at the target path, and never
leaves the temporary ``.part`` file behind (SIGTERM and SIGINT included:
:func:`cleanup_on_signals`).
Every operating-system error becomes one :class:`~freeform.engine.errors.OutputError` naming
the target (never the temporary file) and the reason.
"""

from __future__ import annotations

import contextlib
import os
import signal
import tempfile
import threading
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import BinaryIO

from freeform.engine.errors import OutputError, cut


def _reason(e: OSError) -> str:
    return e.strerror or type(e).__name__


def check_output(path: str | os.PathLike, flag: str = "-o") -> Path:
    """Refuse an output path before any work: a directory, a missing folder, a folder where no
    file can be created (read-only, immutable, /sys, /proc). Returns the path.

    Creating (and removing) the temporary file is the only test that cannot be fooled by
    permissions, read-only mounts or special file systems.
    """
    target = Path(path)
    try:
        is_dir, exists, is_file = target.is_dir(), target.exists(), target.is_file()
        parent = target.parent if str(target.parent) else Path(".")
        parent_ok = parent.is_dir()
    except OSError as e:  # a name too long, a loop of links
        raise OutputError(f"{flag} {cut(str(target))}: {_reason(e)}") from None
    if is_dir:
        raise OutputError(f"{flag} {target}: is a directory; give a file name")
    if exists and not is_file:  # a device, a FIFO: no atomic rename there
        raise OutputError(f"{flag} {target}: is not a regular file")
    if not parent_ok:
        raise OutputError(f"{flag} {target}: the folder {parent} does not exist")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part", dir=parent)
    except OSError as e:
        raise OutputError(f"{flag} {target}: cannot write there: {_reason(e)}") from None
    os.close(fd)
    with contextlib.suppress(OSError):
        os.unlink(tmp)
    return target


@contextlib.contextmanager
def atomic_open(path: str | os.PathLike) -> Iterator[BinaryIO]:
    """Open a binary file for writing that appears at ``path`` only if the block succeeds."""
    target = Path(path)
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        raise OutputError(f"{target}: the folder {parent} does not exist")
    if target.is_dir():
        raise OutputError(f"{target}: is a directory; give a file name")
    if target.exists() and not target.is_file():
        raise OutputError(f"{target}: is not a regular file")
    # SIGTERM and SIGINT wait while the file is made and registered: a signal in between
    # would otherwise leave a .part file that no handler knows of
    blocked = signal.pthread_sigmask(signal.SIG_BLOCK, _SIGNALS)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part", dir=parent)
        _PARTS.add(tmp)
    except OSError as e:
        raise OutputError(f"{target}: cannot write: {_reason(e)}") from None
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
    try:
        try:
            os.fchmod(fd, 0o666 & ~_umask())  # mkstemp makes 0600; outputs get the usual mode
            with os.fdopen(fd, "wb") as fh:
                yield fh
                fh.flush()
                os.fsync(fh.fileno())
            os.replace(tmp, target)
        except OSError as e:  # a full disk, `ulimit -f`, a target that became a directory
            raise OutputError(f"{target}: cannot write: {_reason(e)}") from None
    finally:
        _PARTS.discard(tmp)
        with contextlib.suppress(OSError):
            os.unlink(tmp)


def atomic_write(path: str | os.PathLike, data: bytes | str | Callable[[BinaryIO], None]) -> None:
    """Write bytes, text (UTF-8) or whatever a writer callback emits, atomically."""
    with atomic_open(path) as fh:
        if callable(data):
            data(fh)
        elif isinstance(data, str):
            fh.write(data.encode("utf-8"))
        else:
            fh.write(data)


#: temporary files being written now (removed by the signal handler if the process is killed)
_PARTS: set[str] = set()
_SIGNALS = {signal.SIGTERM, signal.SIGINT}


@contextlib.contextmanager
def cleanup_on_signals() -> Iterator[None]:
    """While the block runs, SIGTERM (and SIGINT) remove the ``.part`` files being written and
    end the process with the usual status (128 + signal). Outside the main thread, a no-op."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, frame):
        for tmp in list(_PARTS):
            with contextlib.suppress(OSError):
                os.unlink(tmp)
        if signum == signal.SIGINT:
            raise KeyboardInterrupt  # as Python's own handler (main: status 130)
        raise SystemExit(128 + signum)

    old = {s: signal.signal(s, handler) for s in _SIGNALS}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
