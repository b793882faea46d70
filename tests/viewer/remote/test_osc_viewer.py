"""A running viewer (Xvfb) driven over OSC on localhost: τ and θ change, a value out of range is
clamped, malformed messages leave it running and unchanged, /state answers, /screenshot writes
the window."""

from __future__ import annotations

import json
import math
import socket
import subprocess
import sys
import time

import numpy as np
import pytest
from pythonosc.osc_message import OscMessage
from pythonosc.osc_message_builder import OscMessageBuilder
from viewer_support import SMALL, env_for, read, unavailable

from freeform.engine.complex.generators import delaunay
from freeform.engine.io.encode import complex_to_dict


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Client:
    """An OSC controller on localhost: sends messages, reads the viewer's /state replies."""

    def __init__(self, port: int, proc: subprocess.Popen) -> None:
        self.to = ("127.0.0.1", port)
        self.proc = proc  # the viewer: waiting stops when it has ended
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))

    def send(self, address: str, *args) -> None:
        b = OscMessageBuilder(address)
        for a in args:
            b.add_arg(a)
        self.sock.sendto(b.build().dgram, self.to)

    def state(self, timeout: float = 1.0) -> dict | None:
        """Ask for the state; the replies as {name: value}, or None if none came in time."""
        self.send("/state")
        got: dict = {}
        deadline = time.monotonic() + timeout
        while "design" not in got:  # the last of the replies
            self.sock.settimeout(max(deadline - time.monotonic(), 1e-3))
            try:
                m = OscMessage(self.sock.recvfrom(65535)[0])
            except TimeoutError:
                return None
            got[m.address.removeprefix("/state/")] = m.params[0]
        return got

    def state_when(self, cond, timeout: float = 60.0) -> dict:
        """The first state for which ``cond`` holds (the viewer starts, a frame applies)."""
        deadline = time.monotonic() + timeout
        s = None
        while time.monotonic() < deadline and self.proc.poll() is None:
            s = self.state()
            if s is not None and cond(s):
                return s
            time.sleep(0.05)
        ended = f"the viewer ended ({self.proc.returncode})" if self.proc.poll() is not None else ""
        raise AssertionError(f"no state as wanted within {timeout} s {ended}; the last: {s}")


def start_viewer(display, tmp_path, *args: str):
    """A viewer listening for OSC on a free port; yields (process, client), then stops it."""
    port = free_udp_port()
    cmd = [sys.executable, "-m", "freeform", "view", "--no-vsync", *args]
    cmd += ["--size", "320x240", "--osc", f"127.0.0.1:{port}"]
    err = open(tmp_path / "stderr.txt", "w")  # closed below
    proc = subprocess.Popen(cmd, env=env_for(display), cwd=tmp_path, stderr=err, text=True)
    client = Client(port, proc)
    try:
        yield proc, client
    finally:
        client.sock.close()
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        err.close()


@pytest.fixture
def viewer(display, tmp_path):
    """A viewer of an animated small design, listening for OSC."""
    yield from start_viewer(display, tmp_path, *SMALL, "--no-ui", "--animate")


@pytest.fixture
def exhibition(display, tmp_path):
    """An exhibition in a window, listening for OSC (designs change only when asked)."""
    yield from start_viewer(
        display,
        tmp_path,
        "--complex",
        "delaunay",
        "--points",
        "70",
        "--exhibition",
        "--windowed",
        "--interval",
        "600",
    )


def shot(client: Client, path) -> np.ndarray:
    client.send("/screenshot", str(path))
    deadline = time.monotonic() + 20.0
    while not path.is_file() and time.monotonic() < deadline:
        time.sleep(0.05)
    assert path.is_file(), "no screenshot"
    return read(path).astype(int)


def test_a_viewer_is_driven_over_osc(viewer, tmp_path):
    proc, c = viewer
    try:
        c.state_when(lambda s: s["rosettes"] > 0)
    except AssertionError:
        if (
            proc.poll() is not None
            and "cannot open a window" in (tmp_path / "stderr.txt").read_text()
        ):
            unavailable("the viewer could not open a window")
        raise
    c.send("/tau", 0.7)
    c.send("/theta", 65.0)
    s = c.state_when(lambda s: math.isclose(s["tau"], 0.7, abs_tol=1e-6))
    assert s["theta"] == pytest.approx(65.0, abs=1e-5)
    assert s["animate"] == 0  # both held: their sweeps stopped
    a = shot(c, tmp_path / "a.png")
    assert a.shape == (240, 320, 3)

    c.send("/tau", 5.0)  # out of range: clamped
    s = c.state_when(lambda s: s["tau"] > 0.9)
    assert s["tau"] == pytest.approx(0.9499, abs=1e-6) and s["theta"] == pytest.approx(65.0)

    c.sock.sendto(b"\x00\xffnot osc at all", c.to)
    for address, args in [("/tau", ["x"]), ("/nosuch", [1]), ("/theta", []), ("/style", ["x"])]:
        c.send(address, *args)
    c.send("/tau", float("nan"))
    c.send("/pause", 3)
    time.sleep(0.2)
    s2 = c.state_when(lambda s: True)
    assert proc.poll() is None, "the viewer stopped"
    assert (s2["tau"], s2["theta"], s2["style"], s2["paused"]) == (
        s["tau"],
        s["theta"],
        s["style"],
        s["paused"],
    )
    b = shot(c, tmp_path / "b.png")
    moved = (np.abs(a - b).max(axis=2) > 16).mean()
    assert moved > 0.02, f"τ 0.7 → 0.9499 moved only {moved:.2%} of the pixels"

    proc.terminate()
    proc.wait(10)
    log = (tmp_path / "stderr.txt").read_text()
    assert "osc: listening on 127.0.0.1:" in log
    assert "/tau 5 is out of range; clamped to 0.9499" in log
    assert "unknown address '/nosuch'" in log and "not an OSC message" in log
    assert "Traceback" not in log


def test_an_exhibition_goes_forward_back_and_to_a_sent_file_over_osc(exhibition, tmp_path):
    proc, c = exhibition
    design = tmp_path / "sent.json"
    design.write_text(json.dumps({"complex": complex_to_dict(delaunay(40, seed=9))}))

    def showing(text):
        return c.state_when(lambda s: text in s["design"], timeout=60.0)

    showing("seed=1,")
    c.send("/design/next")
    showing("seed=2,")
    c.send("/design/prev")
    showing("seed=1,")
    c.send("/design/load", str(design))
    s = showing("sent.json")
    assert s["rosettes"] > 0 and s["animate"] == 1  # an exhibition keeps moving
    assert proc.poll() is None
