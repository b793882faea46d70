"""The remote control's messages applied to an application without a window: the state changes
as the panel and the keys change it, refusals change nothing and log one line, /state answers
the sender, and the UDP server queues what it receives (a real socket on localhost)."""

from __future__ import annotations

import logging
import socket
import time
import types
from dataclasses import replace
from types import SimpleNamespace

import pytest
from pythonosc.osc_bundle_builder import IMMEDIATELY, OscBundleBuilder
from pythonosc.osc_message import OscMessage
from pythonosc.osc_message_builder import OscMessageBuilder

from freeform.cli.view import _remote
from freeform.engine.errors import ParameterError
from freeform.engine.params import Params
from freeform.sources import Source
from freeform.viewer.app import App
from freeform.viewer.exhibition.playlist import from_seeds
from freeform.viewer.exhibition.schedule import Exhibition
from freeform.viewer.remote.control import LOG_PER_S, Remote
from freeform.viewer.remote.server import Message, OscServer
from freeform.viewer.state import AppState

SENDER = ("127.0.0.1", 5555)


class FakeServer:
    """What the remote asks of its server: queued messages, and the replies it sends."""

    def __init__(self, messages=()):
        self.queued = [Message(SENDER, a, tuple(v)) for a, v in messages]
        self.sent: list = []
        self.dropped = 0
        self.address = ("127.0.0.1", 0)

    def take(self):
        out, self.queued = self.queued, []
        return out

    def send(self, to, messages):
        self.sent.append((to, messages))


def fake_app(exhibition=None, **state):
    app = SimpleNamespace(state=AppState(**state), exhibition=exhibition)
    app.state.exhibition = exhibition is not None
    app.animated = types.MethodType(App.animated, app)  # the application's own rule
    return app


def apply(app, *messages):
    remote = Remote(FakeServer(messages))
    remote.apply(app)
    return remote


def test_tau_and_theta_are_set_and_held_while_the_rest_moves():
    app = fake_app(animate=True)
    assert app.animated() == ("tau", "theta_deg")
    apply(app, ("/tau", [0.7]), ("/theta", [65.5]))
    assert app.state.params.tau == 0.7 and app.state.params.theta_deg == 65.5
    assert app.animated() == ()  # both held: their sweeps stopped, as a grabbed slider does
    app = fake_app(animate=True)
    apply(app, ("/tau", [0.7]))
    assert app.animated() == ("theta_deg",)
    apply(app, ("/animate", [1]))
    assert app.animated() == ("tau", "theta_deg")


def test_speed_style_palette_pause():
    app = fake_app()
    app.state.look = replace(app.state.look, background="#123456")
    apply(app, ("/speed", [3.0]), ("/style", ["filled"]), ("/palette", ["zellige"]))
    st = app.state
    assert st.speed == 3.0 and st.look.style == "filled" and st.look.palette == "zellige"
    assert st.look.background is None  # the palette's own background, as in the panel
    apply(app, ("/pause", []))
    assert st.paused
    apply(app, ("/pause", [1]), ("/pause", [1]))
    assert st.paused
    apply(app, ("/pause", [0]))
    assert not st.paused


def test_refused_messages_change_nothing_and_log_one_line_each(caplog):
    app = fake_app(params=Params(tau=0.8))
    before = (app.state.params, app.state.look, app.state.speed, app.state.paused)
    bad = [("/tau", ["x"]), ("/nosuch", []), ("/style", ["woven"]), ("/pause", [7])]
    with caplog.at_level(logging.WARNING, "freeform.viewer"):
        remote = apply(app, *bad, ("/design/load", ["no/such/file.json"]))
    assert (app.state.params, app.state.look, app.state.speed, app.state.paused) == before
    assert not app.state.actions and remote.applied == 0
    lines = [r.getMessage() for r in caplog.records]
    assert len(lines) == 5 and all(ln.startswith("osc: from 127.0.0.1:5555: ") for ln in lines)
    assert "no such file" in lines[-1]


def test_a_clamped_value_is_applied_and_logged(caplog):
    app = fake_app()
    with caplog.at_level(logging.WARNING, "freeform.viewer"):
        apply(app, ("/tau", [7.0]))
    assert app.state.params.tau == pytest.approx(0.9499)
    said = [r.getMessage() for r in caplog.records]
    assert any("/tau 7 is out of range; clamped to 0.9499" in m for m in said)


def test_a_flood_of_bad_messages_logs_a_bounded_number_of_lines(caplog):
    app = fake_app()
    with caplog.at_level(logging.WARNING, "freeform.viewer"):
        remote = apply(app, *[("/nosuch", [])] * 500)
    assert len(caplog.records) == LOG_PER_S
    remote._log_window = (time.monotonic() - 2.0, *remote._log_window[1:])  # a second later
    with caplog.at_level(logging.WARNING, "freeform.viewer"):
        remote.note("again")
    assert "490 more lines held back" in caplog.records[-2].getMessage()


def test_designs_and_screenshots_become_actions(tmp_path):
    design = tmp_path / "d.json"
    design.write_text("{}")
    app = fake_app()
    shot = str(tmp_path / "shot.png")
    apply(app, ("/design/next", []), ("/design/prev", []), ("/design/load", [str(design)]))
    apply(app, ("/screenshot", [shot]))
    asked = [(a.name, a.arg) for a in app.state.actions]
    assert asked == [
        ("next_seed", None),
        ("prev_seed", None),
        ("load", str(design)),
        ("screenshot", shot),
    ]


@pytest.mark.parametrize(
    ("name", "reason"),
    [
        ("shot.jpg", "give a .png file name"),
        ("missing/shot.png", "does not exist"),
        ("density.png", "is one of the viewer's inputs"),
        ("dir.png", "is a directory"),
    ],
)
def test_a_screenshot_path_is_checked_before_anything_is_written(tmp_path, caplog, name, reason):
    (tmp_path / "density.png").write_bytes(b"an input image")
    (tmp_path / "dir.png").mkdir()
    app = fake_app(source=Source(complex="region", density=str(tmp_path / "density.png")))
    with caplog.at_level(logging.WARNING, "freeform.viewer"):
        apply(app, ("/screenshot", [str(tmp_path / name)]))
    assert not app.state.actions
    assert reason in caplog.records[-1].getMessage()
    assert (tmp_path / "density.png").read_bytes() == b"an input image"


def test_an_exhibition_goes_back_and_shows_a_sent_file_next(tmp_path):
    ex = Exhibition(from_seeds(Source(seed=1), None))
    app = fake_app(exhibition=ex)
    design = tmp_path / "d.json"
    design.write_text("{}")
    apply(app, ("/design/load", [str(design)]))
    item = ex.next_request(0.0)
    assert item.source.complex == str(design) and item.file_params


def test_state_is_sent_back_to_the_sender_after_the_frame():
    app = fake_app(params=Params(tau=0.75, theta_deg=70.0))
    app.state.live = app.state.params
    remote = apply(app, ("/state", []), ("/state", []))
    assert remote.server.sent == []  # not during the frame: after it
    remote.reply(app)
    ((to, messages),) = remote.server.sent  # one answer per sender
    values = dict((a, v[0]) for a, v in messages)
    assert to == SENDER and values["/state/tau"] == 0.75 and values["/state/theta"] == 70.0
    assert values["/state/style"] == "interlaced" and values["/state/paused"] == 0


def test_the_server_queues_messages_bundles_and_garbage_and_replies_through_its_port():
    server = OscServer("127.0.0.1", 0)
    server.start()
    client = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    client.settimeout(2.0)
    try:
        to = server.address
        m = OscMessageBuilder("/tau")
        m.add_arg(0.5)
        client.sendto(m.build().dgram, to)
        b = OscBundleBuilder(IMMEDIATELY)
        for path in ("/pause", "/state"):
            b.add_content(OscMessageBuilder(path).build())
        client.sendto(b.build().dgram, to)
        client.sendto(b"\xff" * 7, to)
        got: list = []
        deadline = time.monotonic() + 2.0
        while len(got) < 4 and time.monotonic() < deadline:
            got += server.take()
            time.sleep(0.01)
        assert [(m.address, m.args) for m in got[:3]] == [
            ("/tau", (0.5,)),
            ("/pause", ()),
            ("/state", ()),
        ]
        assert len(got) == 4 and "not an OSC" in got[3].error
        server.send(got[0].sender, [("/state/tau", [0.5])])
        reply = OscMessage(client.recvfrom(65535)[0])
        assert reply.address == "/state/tau" and reply.params == [0.5]
    finally:
        client.close()
        server.close()


def test_speed_scales_the_sweeps_clock_and_not_the_exhibitions():
    app = fake_app(animate=True)
    app.opt, app._last_t, app._was_animating, app.structure = (
        SimpleNamespace(dt=0.5),
        0.0,
        True,
        object(),
    )
    apply(app, ("/speed", [3.0]))
    for _ in range(4):
        App.advance_clock(app, 0.0)
    assert app.state.clock_s == 2.0 and app.state.motion_s == 6.0


@pytest.mark.parametrize("text", ["99999", "0", "abc", "host:", "nosuch.invalid:9000"])
def test_a_bad_port_is_refused_with_one_line_naming_it(text):
    with pytest.raises(ParameterError, match=r"^--osc[: ].*(port from 1 to 65535|cannot listen)"):
        _remote(text)


def test_a_port_in_use_is_one_error_line_and_status_2_before_any_window():
    import os
    import subprocess
    import sys

    from helpers import REPO

    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as taken:
        taken.bind(("127.0.0.1", 0))
        text = f"127.0.0.1:{taken.getsockname()[1]}"
        env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}  # no window could open
        cmd = [sys.executable, "-m", "freeform", "view", "--points", "20", "--osc", text]
        p = subprocess.run(cmd, capture_output=True, text=True, cwd=REPO, env=env, timeout=60)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert lines == [
        f"freeform: error: --osc {text}: cannot listen on UDP port {text.split(':')[1]} of "
        "127.0.0.1: Address already in use"
    ], p.stderr
