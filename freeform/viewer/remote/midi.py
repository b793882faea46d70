"""MIDI knobs as remote control (``--midi``): control changes become the OSC messages they stand
for, queued like the OSC server's and applied at the start of a frame.

A controller's knob sends a control change (CC) with a value 0 … 127. Three CC numbers (by
default 1, 2 and 3: set with ``--midi-cc``) drive τ, θ and the sweeps' speed; any channel.
:func:`knob_message` is the pure mapping: τ and θ linearly over the range ``/tau`` and
``/theta`` clamp to; the speed on a doubling scale with the knob's centre (64) at 1, full left
(0) still and full right 8. The port is read by mido on its own thread (the python-rtmidi
backend); its callback only queues. Messages that are not one of the three CCs are ignored.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Callable, Iterator

from freeform.viewer.remote.addresses import BY_PATH
from freeform.viewer.remote.server import Inbox, Message

#: the CC numbers of the τ, θ and speed knobs unless ``--midi-cc`` says otherwise
DEFAULT_CCS = (1, 2, 3)


def knob_message(role: str, value: int) -> tuple[str, list]:
    """The OSC message a knob's value 0 … 127 stands for (``role``: tau, theta or speed).

    >>> knob_message("tau", 0), knob_message("theta", 127)
    (('/tau', [0.5001]), ('/theta', [89.99]))
    >>> knob_message("speed", 64), knob_message("speed", 0), knob_message("speed", 127)
    (('/speed', [1.0]), ('/speed', [0.0]), ('/speed', [8.0]))
    """
    u = min(max(int(value), 0), 127) / 127.0
    if role == "speed":
        return "/speed", [0.0 if value <= 0 else round(2.0 ** ((value - 64) / 21.0), 6)]
    a = BY_PATH[f"/{role}"]
    assert a.lo is not None and a.hi is not None
    return a.path, [round(a.lo + u * (a.hi - a.lo), 9)]


class MidiInput(Inbox):
    """One MIDI input port, its control changes queued as :class:`Message` s (``take``).

    ``open_port(name, callback)`` opens the port (mido's ``open_input``; a test passes its own)
    and raises ``OSError`` when it cannot."""

    def __init__(
        self,
        name: str | None,
        ccs: tuple[int, int, int] = DEFAULT_CCS,
        open_port: Callable | None = None,
    ) -> None:
        super().__init__()
        self.roles = dict(zip(ccs, ("tau", "theta", "speed"), strict=True))
        opener = open_port or _mido_open
        with _quiet_stderr():  # the ALSA library prints its own lines when it fails
            self.port = opener(name or None, self.receive)
        self.name = str(getattr(self.port, "name", name or "default"))
        self.sender = ("midi", self.name)

    def receive(self, m) -> None:
        """mido's callback (its thread): a knob's control change is queued; the rest ignored."""
        if getattr(m, "type", None) != "control_change" or m.control not in self.roles:
            return
        address, args = knob_message(self.roles[m.control], m.value)
        self._put(Message(self.sender, address, tuple(args)))

    def close(self) -> None:
        with contextlib.suppress(Exception):
            self.port.close()


def _mido_open(name: str | None, callback: Callable):
    import mido  # optional: the [midi] extra

    return mido.open_input(name, callback=callback)


@contextlib.contextmanager
def _quiet_stderr() -> Iterator[None]:
    """File descriptor 2 to a discarded file while the block runs (C libraries' own lines)."""
    saved = os.dup(2)
    try:
        with tempfile.TemporaryFile() as sink:
            os.dup2(sink.fileno(), 2)
            try:
                yield
            finally:
                os.dup2(saved, 2)
    finally:
        os.close(saved)
