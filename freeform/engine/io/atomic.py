"""Atomic file output: write to a temporary file beside the target, then rename over it.

A failed or interrupted write never leaves a half-written file at the target path, and never
leaves the temporary ``.part`` file behind (SIGTERM and SIGINT included:
:func:`cleanup_on_signals`). A process killed outright (SIGKILL, a power cut) cannot clean up:
its ``.part`` file stays until the same output is next written, when :func:`sweep_parts`
removes it. Every ``.part`` file is locked (``flock``) while it is being written, and the
operating system drops the lock when its process dies, so a part that can be locked belongs to
no live writer.

No output ever replaces one of the command's own inputs (:func:`check_not_input`: the same
path, however spelled, or the same file through a link), nor a file of the program itself.
Every operating-system error becomes one :class:`~freeform.engine.errors.OutputError` naming
the target (never the temporary file) and the reason.
"""

from __future__ import annotations

import contextlib
import os
import re
import signal
import tempfile
import threading
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import BinaryIO

from freeform.engine.errors import OutputError, cut

try:
    import fcntl
except ImportError:  # not on Windows: parts are then swept by name alone, never locked
    fcntl = None  # type: ignore[assignment]

#: the program's own files (the package): never an output, whatever the command
PACKAGE_DIR = Path(__file__).resolve().parents[2]


def _reason(e: Exception) -> str:
    if isinstance(e, OSError):
        return e.strerror or type(e).__name__
    return str(e) or type(e).__name__  # a NUL in the name


def check_output(
    path: str | os.PathLike, flag: str = "-o", inputs: Iterable[tuple[str, object]] = ()
) -> Path:
    """Refuse an output path before any work: a directory, a missing folder, a folder where no
    file can be created (read-only, immutable, /sys, /proc), one of ``inputs`` (pairs of the
    input's flag and path: :func:`check_not_input`) or a file of the program itself. Stale
    ``.part`` files of the same target are swept. Returns the path.

    Creating (and removing) the temporary file is the only test that cannot be fooled by
    permissions, read-only mounts or special file systems.
    """
    target = Path(path)
    try:
        is_dir, exists, is_file = target.is_dir(), target.exists(), target.is_file()
        parent = target.parent if str(target.parent) else Path(".")
        parent_ok = parent.is_dir()
    except (OSError, ValueError) as e:  # a name too long, a loop of links, a NUL
        raise OutputError(f"{flag} {cut(str(target))}: {_reason(e)}") from None
    shown = str(target)
    if is_dir:
        raise OutputError(f"{flag} {shown}: is a directory; give a file name")
    if exists and not is_file:  # a device, a FIFO: no atomic rename there
        raise OutputError(f"{flag} {shown}: is not a regular file")
    if not parent_ok:
        raise OutputError(f"{flag} {shown}: the folder {cut(str(parent))} does not exist")
    check_not_input(target, inputs, flag)
    if exists and _inside(target, PACKAGE_DIR):
        raise OutputError(f"{flag} {shown}: is one of the program's own files")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part", dir=parent)
    except OSError as e:
        raise OutputError(f"{flag} {shown}: cannot write there: {_reason(e)}") from None
    os.close(fd)
    with contextlib.suppress(OSError):
        os.unlink(tmp)
    sweep_parts(target)
    return target


def same_file(a: str | os.PathLike, b: str | os.PathLike) -> bool:
    """Whether two paths name one file: the same path once resolved (``./r.svg``, a symbolic
    link), or, both existing, the same device and inode (a hard link)."""
    try:
        if Path(a).resolve() == Path(b).resolve():
            return True
        sa, sb = os.stat(a), os.stat(b)
    except (OSError, RuntimeError, ValueError):  # missing, a loop of links, a NUL
        return False
    return (sa.st_dev, sa.st_ino) == (sb.st_dev, sb.st_ino)


def check_not_input(
    path: str | os.PathLike, inputs: Iterable[tuple[str, object]], flag: str = "-o"
) -> None:
    """Refuse an output that is one of the command's inputs, given as (flag, path) pairs
    (``("--region", "r.svg")``; a path of None or "" is skipped), before any work.

    >>> check_not_input("./a.json", [("--complex", "a.json")])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    freeform.engine.errors.OutputError: -o ./a.json: is the --complex input; an output never ...
    """
    for in_flag, in_path in inputs:
        if in_path and same_file(path, str(in_path)):
            raise OutputError(
                f"{flag} {path}: is the {in_flag} input; an output never replaces an "
                "input (give another name)"
            )


def _inside(path: Path, folder: Path) -> bool:
    try:
        return path.resolve().is_relative_to(folder)
    except (OSError, RuntimeError, ValueError):
        return False


# ----------------------------------------------------------------------------- the parts


def _part_pattern(target: Path) -> re.Pattern:
    """Names of the parts of ``target``: ``.NAME.XXXXXXXX.part`` (tempfile's eight characters),
    or with the target's suffix after it (``.part.mp4``, for encoders that go by it)."""
    return re.compile(rf"\.{re.escape(target.name)}\.[a-z0-9_]{{8}}\.part(\.[A-Za-z0-9]{{1,8}})?\Z")


def sweep_parts(target: str | os.PathLike) -> list[str]:
    """Remove the ``.part`` files of ``target`` that no live process is writing (one left by a
    killed process: its lock went with it). Returns the names removed."""
    target = Path(target)
    parent = target.parent if str(target.parent) else Path(".")
    pattern = _part_pattern(target)
    removed = []
    try:
        entries = [e.name for e in os.scandir(parent) if pattern.match(e.name)]
    except OSError:
        return removed
    for name in entries:
        if str(parent / name) in _PARTS:
            continue  # this process's own
        if _unlink_if_unlocked(parent / name):
            removed.append(name)
    return removed


def _unlink_if_unlocked(part: Path) -> bool:
    try:
        fd = os.open(part, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK)
    except OSError:
        return False
    try:
        if fcntl is not None:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                return False  # a live writer holds it
        os.unlink(part)
        return True
    except OSError:
        return False
    finally:
        os.close(fd)


def _new_part(target: Path, parent: Path, suffix: str = "") -> tuple[int, str]:
    """A new locked part file beside ``target`` (its descriptor and name), registered for the
    signal handler; SIGTERM and SIGINT wait while it is made and registered, since a signal in
    between would leave a part that no handler knows of."""
    blocked = signal.pthread_sigmask(signal.SIG_BLOCK, _SIGNALS)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part" + suffix, dir=parent)
        _PARTS.add(tmp)
        if fcntl is not None:
            fcntl.flock(fd, fcntl.LOCK_EX)
    except OSError as e:
        raise OutputError(f"{cut(str(target))}: cannot write: {_reason(e)}") from None
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
    return fd, tmp


def _writable_target(target: Path) -> Path:
    """The target's folder, once the target is known to be a place for a file."""
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        raise OutputError(f"{cut(str(target))}: the folder {cut(str(parent))} does not exist")
    if target.is_dir():
        raise OutputError(f"{cut(str(target))}: is a directory; give a file name")
    if target.exists() and not target.is_file():
        raise OutputError(f"{cut(str(target))}: is not a regular file")
    sweep_parts(target)
    return parent


@contextlib.contextmanager
def atomic_open(path: str | os.PathLike) -> Iterator[BinaryIO]:
    """Open a binary file for writing that appears at ``path`` only if the block succeeds."""
    target = Path(path)
    parent = _writable_target(target)
    fd, tmp = _new_part(target, parent)
    try:
        try:
            os.fchmod(fd, 0o666 & ~_umask())  # mkstemp makes 0600; outputs get the usual mode
            with os.fdopen(fd, "wb") as fh:
                yield fh
                fh.flush()
                os.fsync(fh.fileno())
                os.replace(tmp, target)  # before the lock goes with the descriptor
        except OSError as e:  # a full disk, `ulimit -f`, a target that became a directory
            raise OutputError(f"{cut(str(target))}: cannot write: {_reason(e)}") from None
    finally:
        _PARTS.discard(tmp)
        with contextlib.suppress(OSError):
            os.unlink(tmp)


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """A temporary file name beside ``path``, for a writer that opens files by name (an encoder
    in another process): it ends in the target's suffix (``.part.mp4``), stays locked by this
    process while the block runs, and is renamed over ``path`` when the block succeeds."""
    target = Path(path)
    parent = _writable_target(target)
    fd, tmp = _new_part(target, parent, target.suffix)
    try:
        yield Path(tmp)
        try:
            os.chmod(tmp, 0o666 & ~_umask())
            os.replace(tmp, target)
        except OSError as e:
            raise OutputError(f"{cut(str(target))}: cannot write: {_reason(e)}") from None
    finally:
        os.close(fd)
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
