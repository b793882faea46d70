"""The exhibition's schedule: which design is on the wall, what is built next, when to switch.

Pure bookkeeping over a clock (seconds, the viewer's animation clock) and build results; the
viewer owns the window and the builder. The rules:

- while a design is shown, the next playlist item is built in the background (one at a time);
- a design that fails to build is logged and skipped, and the item after it is requested at
  once; after ``max_failures`` failures in a row (a whole folder of broken files, say) the
  schedule waits ``retry_s`` before trying again, and the wall keeps the last good design;
- the shown design is replaced ``interval_s`` after it appeared, as soon as the next one is
  built (never earlier; if the build is slow the current design simply stays longer), and the
  new one fades in over ``fade_s`` seconds;
- :meth:`skip` (the N key) switches as soon as the next design is ready;
- :meth:`show_next` puts items before the rest of the playlist and switches to the first as
  soon as it is built (a file sent by remote control); :meth:`back` shows the design shown
  before the current one again, and then the current one (the history keeps the last
  ``HISTORY`` designs).
"""

from __future__ import annotations

import collections
import itertools
import logging
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field

from freeform.viewer.builder import BuildResult
from freeform.viewer.exhibition.playlist import Item
from freeform.viewer.exhibition.screen import Chosen

log = logging.getLogger("freeform.viewer")

#: designs remembered for :meth:`Exhibition.back`
HISTORY = 64


@dataclass
class Exhibition:
    playlist: Iterator[Item]
    interval_s: float = 60.0
    fade_s: float = 2.0
    max_failures: int = 20
    retry_s: float = 30.0
    #: what the screen chooses of a generated design (``exhibition.screen``)
    screen: Chosen = field(default_factory=Chosen)

    current: Item | None = None
    shown_at: float = 0.0
    waiting: Item | None = None  # requested, not back yet
    ready: BuildResult | None = None  # built, waiting for its turn
    failures: int = 0
    retry_at: float = 0.0
    shown: int = 0  # designs put on the wall so far
    skipped: int = 0  # items that failed to build
    exhausted: bool = False
    history: collections.deque = field(default_factory=lambda: collections.deque(maxlen=HISTORY))
    _skip: bool = field(default=False, repr=False)

    def next_request(
        self, now: float, made_for: Callable[[Item], Item] | None = None
    ) -> Item | None:
        """The item to build now, if one should be (it is then marked as waiting), made for
        the screen by ``made_for`` (``exhibition.screen``: the window's shape and density)."""
        if self.waiting is not None or self.ready is not None or self.exhausted:
            return None
        if now < self.retry_at:
            return None
        item = next(self.playlist, None)
        if item is None:
            self.exhausted = True
            log.error("exhibition: the playlist is empty; keeping the current design")
            return None
        if made_for is not None:
            item = made_for(item)
        self.waiting = item
        return item

    def on_result(self, result: BuildResult, now: float) -> None:
        """Take the result of the waiting item's build."""
        item = result.request.tag
        if item is not self.waiting:
            return  # not ours (or superseded)
        self.waiting = None
        if result.ok:
            self.ready = result
            return
        self.failures += 1
        self.skipped += 1
        log.warning("exhibition: skipped %s: %s", item.describe(), result.error)
        if self.failures >= self.max_failures:
            log.error(
                "exhibition: %d designs in a row failed to build; retrying in %g s",
                self.failures,
                self.retry_s,
            )
            self.failures = 0
            self.retry_at = now + self.retry_s

    def due(self, now: float) -> BuildResult | None:
        """The built design to put on the wall now, if it is time (it becomes current)."""
        if self.ready is None:
            return None
        if self.current is not None and not self._skip and now < self.shown_at + self.interval_s:
            return None
        result, self.ready, self._skip = self.ready, None, False
        self.current, self.shown_at = result.request.tag, now
        self.history.append(self.current)
        self.failures = 0
        self.shown += 1
        log.info("exhibition: showing #%d %s", self.shown, self.current.describe())
        return result

    def overdue(self, now: float) -> bool:
        """Whether the current design's time is up while the next one is still building."""
        return bool(self.waiting and self.current and now >= self.shown_at + self.interval_s)

    def skip(self) -> None:
        """Switch to the next design as soon as it is built."""
        self._skip = True

    def show_next(self, items: Iterable[Item]) -> None:
        """Show ``items`` next, then the rest of the playlist; switch as soon as the first is
        built. The item being built or ready is dropped and comes after them."""
        pending = [r.request.tag for r in (self.ready,) if r is not None]
        pending += [self.waiting] if self.waiting is not None else []
        self.ready = self.waiting = None  # a late result of the dropped build is not ours
        self.playlist = itertools.chain(items, pending, self.playlist)
        self.exhausted = False
        self.retry_at = 0.0
        self._skip = True

    def back(self) -> bool:
        """Show the design shown before the current one, then the current one again; False
        (nothing done) when there is none before it."""
        if len(self.history) < 2:
            return False
        current, before = self.history.pop(), self.history.pop()
        self.show_next([before, current])
        return True

    def fade(self, now: float) -> float:
        """How far the current design has faded in: 0 … 1."""
        if self.fade_s <= 0 or self.shown <= 1:
            return 1.0
        return min(max((now - self.shown_at) / self.fade_s, 0.0), 1.0)
