"""The OSC address space, decoded without a socket or a window: values checked and clamped,
malformed messages refused with a reason that names the address."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from freeform.render.style.look import STYLES
from freeform.render.style.palettes import PALETTES
from freeform.viewer.remote.addresses import ADDRESSES, SPEED_RANGE, Command, Refused, decode
from freeform.viewer.remote.control import OPS


def test_every_address_has_an_operation_and_the_documented_ones_are_there():
    assert {a.op for a in ADDRESSES} == set(OPS)
    paths = {a.path for a in ADDRESSES}
    wanted = {"/tau", "/theta", "/speed", "/style", "/palette", "/design/next", "/design/prev"}
    wanted |= {"/design/load", "/pause", "/screenshot", "/state"}
    assert wanted <= paths and len(paths) == len(ADDRESSES)


def test_numbers_inside_their_range_pass_as_they_are():
    assert decode("/tau", [0.75]) == Command("tau", 0.75)
    assert decode("/theta", [60]) == Command("theta_deg", 60.0)  # an OSC int is a number too
    assert decode("/speed", [2.5]) == Command("speed", 2.5)


@pytest.mark.parametrize(
    ("address", "value", "clamped"),
    [
        ("/tau", 1.5, 0.9499),
        ("/tau", -3.0, 0.5001),
        ("/tau", 0.0, 0.5001),  # below 0.5 the fillers turn too sharp for PIC
        ("/theta", 95.0, 89.99),
        ("/theta", 0.0, 36.01),
        ("/speed", -1.0, SPEED_RANGE[0]),
        ("/speed", 1e9, SPEED_RANGE[1]),
    ],
)
def test_numbers_out_of_range_are_clamped_and_the_note_says_so(address, value, clamped):
    c = decode(address, [value])
    assert c.value == pytest.approx(clamped, abs=1e-12)
    assert address in c.note and "clamped" in c.note


@pytest.mark.parametrize(
    ("address", "args", "reason"),
    [
        ("/nosuch", [1.0], "unknown address '/nosuch'"),
        ("/TAU", [0.8], "unknown address"),
        (None, [], "unknown address"),
        ("/tau", [], "takes one number"),
        ("/tau", [0.7, 0.8], "takes one number"),
        ("/tau", ["0.8"], "takes one number"),
        ("/tau", [True], "takes one number"),  # an OSC T is not a number
        ("/tau", [b"\x00\x01"], "takes one number"),  # a blob
        ("/tau", [math.nan], "finite"),
        ("/theta", [math.inf], "finite"),
        ("/style", ["woven"], "is not one of"),
        ("/style", [3], "takes one string"),
        ("/palette", ["nosuch"], "is not one of"),
        ("/design/next", [1], "takes no arguments"),
        ("/state", ["x"], "takes no arguments"),
        ("/pause", [2], "0/1"),
        ("/pause", [0, 1], "0/1"),
        ("/design/load", [""], "not a usable path"),
        ("/design/load", ["a\0b"], "not a usable path"),
        ("/screenshot", ["x" * 5000], "not a usable path"),
    ],
)
def test_malformed_messages_are_refused_with_a_reason(address, args, reason):
    with pytest.raises(Refused, match=reason):
        decode(address, args)


def test_names_and_switches():
    assert all(decode("/style", [s]).value == s for s in STYLES)
    assert all(decode("/palette", [p]).value == p for p in PALETTES)
    assert decode("/pause", []).value is None  # a toggle
    assert decode("/pause", [1]).value is True and decode("/pause", [0.0]).value is False
    assert decode("/animate", [False]).value is False
    assert decode("/design/load", ["designs/a.json"]).value == "designs/a.json"


def test_docs_remote_lists_every_address():
    text = (Path(__file__).resolve().parents[3] / "docs" / "remote.md").read_text()
    missing = [a.path for a in ADDRESSES if f"| `{a.path}` |" not in text]
    assert not missing, f"docs/remote.md does not document {missing}"
    assert all(f"`{s}`" in text for s in STYLES) and all(f"`{p}`" in text for p in PALETTES)
