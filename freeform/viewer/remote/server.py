"""The OSC server: a UDP socket read on its own thread, which only parses and queues.

Each datagram becomes one :class:`Message` per OSC message in it (a bundle is flattened; its
time tag is ignored: everything applies at the next frame), or one :class:`Message` with an
``error`` when it is not OSC. Nothing here touches the application: the frame's thread takes
the queue (:meth:`OscServer.take`) and decides. The queue is bounded; a flood beyond it is
counted in ``dropped`` and not kept. Replies go out through the same socket, so a sender hears
back from the port it sent to (what OSC controllers expect).
"""

from __future__ import annotations

import logging
import queue
import socket
import threading
import time
from dataclasses import dataclass

from pythonosc.osc_message_builder import OscMessageBuilder
from pythonosc.osc_packet import OscPacket

log = logging.getLogger("freeform.viewer")

#: messages kept between two frames at most (a fader sends about a hundred a second)
MAX_QUEUED = 1024
#: the largest datagram read (UDP's own limit)
MAX_DATAGRAM = 65535


@dataclass(frozen=True)
class Message:
    """One received message: who sent it, its address and arguments, or why it is unreadable."""

    sender: tuple  # the (host, port) the datagram came from
    address: str | None = None
    args: tuple = ()
    error: str = ""


class Inbox:
    """The bounded queue between a thread that receives messages and the frame that applies
    them: a message beyond MAX_QUEUED is counted in ``dropped`` and not kept."""

    def __init__(self) -> None:
        self.queue: queue.Queue[Message] = queue.Queue(MAX_QUEUED)
        self.dropped = 0

    def _put(self, m: Message) -> None:
        try:
            self.queue.put_nowait(m)
        except queue.Full:
            self.dropped += 1

    def take(self) -> list[Message]:
        """Every message queued since the last call, oldest first."""
        out = []
        while True:
            try:
                out.append(self.queue.get_nowait())
            except queue.Empty:
                return out


class OscServer(Inbox):
    """Listens on ``host:port`` (UDP) from the moment it is made; :meth:`start` starts the
    thread that reads. Making it raises ``OSError`` when the port cannot be had."""

    def __init__(self, host: str, port: int) -> None:
        family, _, _, _, where = socket.getaddrinfo(host, port, type=socket.SOCK_DGRAM)[0]
        self.sock = socket.socket(family, socket.SOCK_DGRAM)
        try:
            self.sock.bind(where)
        except OSError:
            self.sock.close()
            raise
        self.sock.settimeout(0.2)  # how long close() may wait for the thread
        self.address: tuple = self.sock.getsockname()[:2]
        super().__init__()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._serve, name="freeform-osc", daemon=True)

    def start(self) -> None:
        self._thread.start()

    def _serve(self) -> None:
        while not self._stop.is_set():
            try:
                data, sender = self.sock.recvfrom(MAX_DATAGRAM)
            except TimeoutError:
                continue
            except OSError:
                if self._stop.is_set():
                    return
                time.sleep(0.01)  # an ICMP error for an earlier reply, say: keep listening
                continue
            for m in parse(data, sender):
                self._put(m)

    def send(self, to: tuple, messages: list[tuple[str, list]]) -> None:
        """Send ``(address, [values])`` messages to ``to``, one datagram each; a failure is
        logged (the sender may be gone)."""
        try:
            for address, values in messages:
                b = OscMessageBuilder(address)
                for v in values:
                    b.add_arg(v)
                self.sock.sendto(b.build().dgram, to)
        except OSError as e:
            log.warning("osc: cannot reply to %s:%s: %s", to[0], to[1], e.strerror or e)

    def close(self) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout=2.0)
        self.sock.close()


def parse(data: bytes, sender: tuple) -> list[Message]:
    """The messages of one datagram (a bundle's in order), or one naming why it is unreadable.

    >>> parse(b"hello", ("127.0.0.1", 9))[0].error
    'not an OSC message or bundle (5 bytes)'
    """
    try:
        packet = OscPacket(data)
        return [
            Message(sender, t.message.address, tuple(t.message.params)) for t in packet.messages
        ]
    except Exception:  # noqa: BLE001 - any datagram at all must leave the thread running
        return [Message(sender, error=f"not an OSC message or bundle ({len(data)} bytes)")]
