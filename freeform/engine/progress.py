"""Progress of the long stages, for whoever listens (the engine itself never prints).

A stage calls ``report(stage, done, total)`` as it goes (done = 0 when it starts); a caller
that wants to show progress runs the work inside ``listening(fn)``, and ``fn(stage, done,
total, unit)`` receives every report made in that context (a :class:`contextvars.ContextVar`:
per thread and per task, so a viewer's builder thread and the CLI each listen to their own
work). With nobody listening a report costs one lookup.

Stages that report, in the order a design is made: "complex" (points, triangulation,
complex: :func:`freeform.engine.complex.generators.delaunay`), "radii" (Newton steps; no total: the
count is not known ahead), "layout" (walk, settle), "patch" (cyclic polygons, fillers, twins),
"motifs" (what is drawn, linear rows, segments and chunks) and "strands" (chains,
crossings, faces); "wallpaper" (tiles) when a periodic image is drawn.
:mod:`freeform.cli.progress` prints them on stderr, the viewer's panel shows them, both as
:func:`format_line` writes them.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from contextvars import ContextVar

Listener = Callable[[str, int, "int | None", str], None]

_listener: ContextVar[Listener | None] = ContextVar("freeform_progress", default=None)


def report(stage: str, done: int, total: int | None = None, unit: str = "") -> None:
    """Tell the listener (if any) that ``stage`` has done ``done`` of ``total`` ``unit``."""
    fn = _listener.get()
    if fn is not None:
        fn(stage, int(done), None if total is None else int(total), unit)


@contextlib.contextmanager
def listening(fn: Listener | None) -> Iterator[None]:
    """Send the reports made inside the block to ``fn`` (None: to nobody)."""
    token = _listener.set(fn)
    try:
        yield
    finally:
        _listener.reset(token)


def format_line(stage: str, done: int, total: int | None, unit: str, elapsed: float) -> str:
    """``stage: done/total unit, rate/s, ETA s`` (no total: no ETA; nothing done: no rate)."""
    count = f"{done}/{total}" if total is not None else f"{done}"
    text = f"{stage}: {count}{' ' + unit if unit else ''}"
    if done > 0 and elapsed > 0:
        rate = done / elapsed
        text += f", {rate:.3g}/s"
        if total is not None and total > done:
            text += f", ETA {(total - done) / rate:.0f} s"
    text += f" ({elapsed:.0f} s)"
    return text
