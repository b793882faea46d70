"""Resident memory of this process, now and at its peak (the viewer's memory log, the bench).

The peak is the kernel's high-water mark of this process's own address space (``VmHWM`` in
``/proc/self/status``). ``getrusage(RUSAGE_SELF).ru_maxrss`` is not: Linux carries it across
``exec``, so a process started by a big one (a pytest worker of 2.6 GB, a bench that has just
built a million circles) reports its parent's memory as its own peak, which is how an
exhibition of 330 MiB once reported a peak of 2,627 MiB.
"""

from __future__ import annotations


def _status_mib(key: str) -> float | None:
    try:
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith(key + ":"):
                    return int(line.split()[1]) / 1024.0  # kB
    except (OSError, ValueError, IndexError):
        pass
    return None


def rss_mb() -> float:
    """Resident memory of this process in MiB (Linux /proc; else the peak from getrusage)."""
    now = _status_mib("VmRSS")
    return peak_mb() if now is None else now


def peak_mb() -> float:
    """The peak resident memory of this process in MiB (since its exec)."""
    peak = _status_mib("VmHWM")
    if peak is not None:
        return peak
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # KiB on Linux


def trim() -> None:
    """Hand the C heap's free pages back to the kernel (glibc ``malloc_trim``; elsewhere
    nothing). numpy arrays under glibc's dynamic mmap threshold (up to 32 MiB once a big one
    has been freed) live on the heap, and what they leave when freed stays resident: a
    100,000-point design held ~1 GiB so before its drawing was uploaded. Called between the
    big stages of a render (cheap: milliseconds)."""
    global _libc
    if _libc is None:
        try:
            import ctypes

            _libc = ctypes.CDLL("libc.so.6").malloc_trim
        except (OSError, AttributeError):
            _libc = False
    if _libc:
        _libc(0)


_libc = None

__all__ = ["peak_mb", "rss_mb", "trim"]
