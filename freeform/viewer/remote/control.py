"""The remote control the application owns: queued OSC messages applied on the frame's thread.

The server's thread only queues. At the start of every frame, after the clock has advanced and
before the builder's results are taken, :meth:`Remote.apply` takes the queue and applies each
message through :data:`OPS`, one small function per operation, changing ``app.state`` the way
the panel and the keys do (holding τ stops its sweep, as grabbing its slider does) or asking for
an action that runs after the frame (a new seed, a file to load, a screenshot). So the state
still changes only on the frame's thread, between two frames' UI passes. A message that is
refused (unknown address, wrong arguments, a file that is not there, a screenshot path that
would overwrite an input) does nothing but log one line; a number out of range is clamped and
logged. After the frame, :meth:`Remote.reply` answers every ``/state`` with what is on screen.
Every function takes the application (``app.App``; not imported here: app → remote only).
"""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

from freeform.engine.errors import FreeformError, cut
from freeform.engine.io.atomic import check_output
from freeform.viewer.exhibition.playlist import Item
from freeform.viewer.remote.addresses import Refused, decode
from freeform.viewer.remote.midi import MidiInput
from freeform.viewer.remote.server import Message, OscServer

log = logging.getLogger("freeform.viewer")

#: lines a second the remote may log about refused or clamped messages (a misconfigured desk
#: may send dozens a second for days); the rest are counted and summed up in one line
LOG_PER_S = 10


class Remote:
    """The OSC server (and MIDI knobs, ``midi.py``) and what the frames do with their messages."""

    def __init__(self, server: OscServer | None, midi: MidiInput | None = None) -> None:
        self.server = server
        self.midi = midi
        self.sources = [s for s in (server, midi) if s is not None]
        self.asked_state: list[tuple] = []  # senders of /state, answered after the frame
        self.applied = 0  # messages applied (a counter for tests and the log)
        self._log_window = (0.0, 0, 0)  # (window start, lines logged in it, lines held back)
        self._dropped = 0

    def start(self) -> None:
        if self.server is not None:
            self.server.start()
            host, port = self.server.address
            log.info("osc: listening on %s:%d (UDP); the addresses: docs/remote.md", host, port)
        if self.midi is not None:
            ccs = ", ".join(f"CC {c}: {r}" for c, r in self.midi.roles.items())
            log.info("midi: reading %s (%s)", self.midi.name, ccs)

    def close(self) -> None:
        for s in self.sources:
            s.close()

    def apply(self, app) -> None:
        """Apply every message queued since the last frame, in order (OSC's, then MIDI's)."""
        for source in self.sources:
            for m in source.take():
                self.apply_message(app, m)
        dropped = sum(s.dropped for s in self.sources)
        if dropped != self._dropped:
            self.note(f"{dropped - self._dropped} messages dropped (queue full)")
            self._dropped = dropped

    def apply_message(self, app, m: Message) -> None:
        who = f"{m.sender[0]}:{m.sender[1]}"
        if m.error:
            self.note(f"from {who}: {m.error}")
            return
        try:
            command = decode(m.address, m.args)
            if command.note:
                self.note(command.note)
            OPS[command.op](self, app, command.value, m.sender)
            self.applied += 1
        except (Refused, FreeformError, OSError, ValueError) as e:
            self.note(f"from {who}: {e}")
        except Exception as e:  # noqa: BLE001 - a message must never stop or reset the frames
            self.note(f"from {who}: {m.address}: internal error (a bug): {type(e).__name__}: {e}")

    def note(self, text: str) -> None:
        """One log line, at most ``LOG_PER_S`` a second (the rest are counted)."""
        now = time.monotonic()
        start, logged, held = self._log_window
        if now - start >= 1.0:
            if held:
                log.warning("osc: %d more lines held back in the last second", held)
            start, logged, held = now, 0, 0
        if logged < LOG_PER_S:
            log.warning("osc: %s", text)
            logged += 1
        else:
            held += 1
        self._log_window = (start, logged, held)

    def reply(self, app) -> None:
        """Answer each ``/state`` asked for this frame with what the frame showed."""
        if not self.asked_state or self.server is None:
            return
        messages = state_messages(app)
        for sender in self.asked_state:
            self.server.send(sender, messages)
        self.asked_state = []


def state_messages(app) -> list[tuple[str, list]]:
    """The ``/state/...`` replies: the values on screen (θ in degrees), as docs/remote.md says."""
    st = app.state
    return [
        ("/state/tau", [float(st.live.tau)]),
        ("/state/theta", [float(st.live.theta_deg)]),
        ("/state/speed", [float(st.speed)]),
        ("/state/style", [st.look.style]),
        ("/state/palette", [st.look.palette]),
        ("/state/animate", [int(bool(app.animated()))]),
        ("/state/paused", [int(st.paused)]),
        ("/state/rosettes", [int(st.rosettes)]),
        ("/state/fps", [float(st.stats.fps())]),
        ("/state/design", [st.design_label or "-"]),
    ]


# --------------------------------------------------------------------------------- operations


def _hold(name: str) -> Callable[..., None]:
    """Set τ or θ and hold it: its sweep stops, as when its slider is grabbed in the panel."""

    def hold(remote: Remote, app, value: float, sender: tuple) -> None:
        st = app.state
        if name in app.animated():
            m = getattr(st.animation, name)
            st.animation = replace(st.animation, **{name: replace(m, enabled=False)})
        st.params = st.params.with_(**{name: value})

    return hold


def _speed(remote: Remote, app, value: float, sender: tuple) -> None:
    app.state.speed = value


def _style(remote: Remote, app, value: str, sender: tuple) -> None:
    app.state.look = replace(app.state.look, style=value)


def _palette(remote: Remote, app, value: str, sender: tuple) -> None:
    app.state.look = replace(app.state.look, palette=value, background=None)  # as the panel


def _animate(remote: Remote, app, value: bool | None, sender: tuple) -> None:
    """Sweep τ and θ again (both motions on), or hold both where they are."""
    st = app.state
    on = not app.animated() if value is None else value
    if not on:  # hold what is on screen, not the values the sweeps started from
        st.params = st.params.with_(tau=st.live.tau, theta_deg=st.live.theta_deg)
    anim = st.animation
    if on or st.exhibition:  # an exhibition always animates: holding it stops both motions
        anim = replace(
            anim, tau=replace(anim.tau, enabled=on), theta_deg=replace(anim.theta_deg, enabled=on)
        )
    st.animation = anim
    if not st.exhibition:
        st.animate = on


def _pause(remote: Remote, app, value: bool | None, sender: tuple) -> None:
    app.state.paused = not app.state.paused if value is None else value


def _next(remote: Remote, app, value: None, sender: tuple) -> None:
    app.state.ask("next_seed")


def _prev(remote: Remote, app, value: None, sender: tuple) -> None:
    app.state.ask("prev_seed")


def _load(remote: Remote, app, path: str, sender: tuple) -> None:
    """A file to show: at once in the viewer; next (and at once) in an exhibition."""
    if not Path(path).is_file():
        raise Refused(f"/design/load {cut(path)}: no such file")
    ex = app.exhibition
    if ex is None:
        app.state.ask("load", path)
        return
    source = replace(app.state.source, complex=path)
    ex.show_next([Item(source, True, ex.shown)])


def _screenshot(remote: Remote, app, path: str, sender: tuple) -> None:
    """The next frame to a PNG file, written atomically (``render.png.write_png``); refused
    before anything is written for a path that is not ``.png``, cannot be written, or is one of
    the files the viewer reads."""
    if Path(path).suffix.lower() != ".png":
        raise Refused(f"/screenshot {cut(path)}: give a .png file name")
    check_output(path, "/screenshot")
    for p in _inputs(app):
        if _same_file(path, p):
            raise Refused(f"/screenshot {cut(path)}: is one of the viewer's inputs")
    app.state.ask("screenshot", path)


def _inputs(app) -> list[str]:
    """The files the viewer reads for the design on screen (and the last one loaded)."""
    st = app.state
    src = st.source
    files = [src.region, src.points_file, src.density, st.load_path]
    if src.is_file:
        files.append(src.complex)
    ex = app.exhibition
    if ex is not None and ex.current is not None and ex.current.source.is_file:
        files.append(ex.current.source.complex)
    return [f for f in files if f]


def _same_file(a: str, b: str) -> bool:
    try:
        if os.path.exists(a) and os.path.exists(b):
            return os.path.samefile(a, b)
        return Path(a).resolve() == Path(b).resolve()
    except OSError:
        return False


def _state(remote: Remote, app, value: None, sender: tuple) -> None:
    if sender not in remote.asked_state:
        remote.asked_state.append(sender)


#: operation (``Address.op``) → what it does, given the remote, the application, the decoded
#: value and the sender
OPS: dict[str, Callable[[Remote, Any, Any, tuple], None]] = {
    "tau": _hold("tau"),
    "theta_deg": _hold("theta_deg"),
    "speed": _speed,
    "style": _style,
    "palette": _palette,
    "animate": _animate,
    "pause": _pause,
    "next": _next,
    "prev": _prev,
    "load": _load,
    "screenshot": _screenshot,
    "state": _state,
}
