"""MIDI knobs as remote control, without a MIDI system: the mapping of a knob's 0 … 127 onto
τ, θ and speed, a port's control changes queued as messages (a stand-in port), and one error
line when no MIDI input can be opened."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from freeform.cli.view import _midi_ccs, _remote
from freeform.engine.errors import ParameterError
from freeform.viewer.remote.addresses import BY_PATH, decode
from freeform.viewer.remote.midi import MidiInput, knob_message


@pytest.mark.parametrize("role", ["tau", "theta"])
def test_a_knob_spans_the_range_its_address_clamps_to_and_never_needs_clamping(role):
    a = BY_PATH[f"/{role}"]
    values = [knob_message(role, v)[1][0] for v in range(128)]
    assert values[0] == pytest.approx(a.lo) and values[-1] == pytest.approx(a.hi)
    assert all(b > c for b, c in zip(values[1:], values[:-1], strict=True))  # increasing
    assert all(decode(a.path, [v]).note == "" for v in values)


def test_the_speed_knob_doubles_every_21_steps_with_its_centre_at_1():
    speed = [knob_message("speed", v)[1][0] for v in range(128)]
    assert speed[0] == 0.0 and speed[64] == 1.0 and speed[85] == pytest.approx(2.0)
    assert speed[43] == pytest.approx(0.5) and speed[127] == pytest.approx(8.0)
    assert all(decode("/speed", [v]).note == "" for v in speed)


class FakePort:
    name = "knobs"
    closed = False

    def close(self):
        self.closed = True


def test_control_changes_of_the_three_knobs_are_queued_and_the_rest_ignored():
    port = FakePort()
    calls = {}

    def open_port(name, callback):
        calls["name"], calls["callback"] = name, callback
        return port

    m = MidiInput(None, (21, 22, 23), open_port=open_port)
    send = calls["callback"]
    send(SimpleNamespace(type="control_change", control=21, value=127, channel=3))
    send(SimpleNamespace(type="note_on", note=60, velocity=100, channel=0))
    send(SimpleNamespace(type="control_change", control=7, value=10, channel=0))
    send(SimpleNamespace(type="control_change", control=23, value=64, channel=0))
    got = [(x.sender, x.address, x.args) for x in m.take()]
    assert got == [(("midi", "knobs"), "/tau", (0.9499,)), (("midi", "knobs"), "/speed", (1.0,))]
    assert calls["name"] is None  # the default input
    m.close()
    assert port.closed


def test_bad_knob_numbers_and_an_input_that_cannot_be_opened_are_one_line_each():
    for text in ("1,2", "1,2,200", "1,1,2", "a,b,c"):
        with pytest.raises(ParameterError, match=r"^--midi-cc: "):
            _midi_ccs(text)
    # this machine has no MIDI system (no ALSA sequencer), or no mido: either is one line
    with pytest.raises(ParameterError, match=r"^--midi") as e:
        _remote(None, "no such port", "1,2,3")
    assert "\n" not in str(e.value)
