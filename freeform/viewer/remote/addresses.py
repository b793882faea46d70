"""The OSC address space of the viewer, as data, and the decoding of one message.

:data:`ADDRESSES` is the table docs/remote.md documents: each :class:`Address` names its path,
the arguments it takes, the operation it performs (``control.OPS``) and, for a number, its
range. :func:`decode` turns one received message (an address and its arguments, as python-osc
parsed them) into a :class:`Command`, or raises :class:`Refused` with the reason. It is pure
(no socket, no window): a number out of range is clamped into it and the command says so in
``note``; a wrong type or count of arguments, a non-finite number, an unknown name or address
is refused. τ and θ are clamped where the arrow keys stop (``input.nudge``): one round step
inside their open ranges (``engine.params.inner_range``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from freeform.engine.errors import cut, show
from freeform.engine.params import inner_range
from freeform.render.style.look import STYLES
from freeform.render.style.palettes import PALETTES

#: the animation speed's range: a factor on the rate at which the τ and θ sweeps run
SPEED_RANGE = (0.0, 10.0)
#: the longest string argument taken (a path, a name), in characters
MAX_TEXT = 4096


class Refused(ValueError):
    """A message that does nothing: the reason, in one line, names the address."""


@dataclass(frozen=True)
class Address:
    """One address of the space.

    ``args``: ``"f"`` one number, ``"s"`` one string, ``""`` nothing, ``"i?"`` nothing (a
    toggle) or one switch 0/1."""

    path: str
    args: str
    op: str  # the operation (control.OPS)
    does: str  # one line, as docs/remote.md says it
    lo: float | None = None  # a number's range (clamped into it)
    hi: float | None = None
    choices: tuple[str, ...] = ()  # a string's allowed values (empty: any, such as a path)


@dataclass(frozen=True)
class Command:
    """A decoded message: the operation, its value (None for none), and a note on clamping."""

    op: str
    value: object = None
    note: str = ""


def _open_range(name: str) -> tuple[float, float]:
    """A parameter's range as the arrow keys keep it (``engine.params.inner_range``)."""
    return inner_range(name)


_TAU, _THETA = _open_range("tau"), _open_range("theta_deg")

ADDRESSES: tuple[Address, ...] = (
    Address("/tau", "f", "tau", "τ, the cyclic polygons' scale (holds it still)", *_TAU),
    Address(
        "/theta", "f", "theta_deg", "θ in degrees, the contact angle (holds it still)", *_THETA
    ),
    Address("/speed", "f", "speed", "the rate of the τ and θ sweeps (1: as set)", *SPEED_RANGE),
    Address("/style", "s", "style", "the drawing style", choices=STYLES),
    Address("/palette", "s", "palette", "the colour scheme", choices=tuple(sorted(PALETTES))),
    Address("/animate", "i?", "animate", "sweep τ and θ (1), hold them (0), or toggle"),
    Address("/pause", "i?", "pause", "pause (1), resume (0), or toggle the motion"),
    Address("/design/next", "", "next", "the next design (seed + 1, or the playlist's next)"),
    Address("/design/prev", "", "prev", "the previous design (seed − 1, or the one shown before)"),
    Address("/design/load", "s", "load", "show a design or complex file"),
    Address("/screenshot", "s", "screenshot", "write the window's next frame to a .png file"),
    Address("/state", "", "state", "reply to the sender with the state (/state/...)"),
)

BY_PATH: dict[str, Address] = {a.path: a for a in ADDRESSES}


def decode(address: object, args: tuple | list) -> Command:
    """The command of one message; raises :class:`Refused` naming what is wrong.

    >>> decode("/tau", [2.0])
    Command(op='tau', value=0.9499, note='/tau 2 is out of range; clamped to 0.9499')
    >>> decode("/pause", [])
    Command(op='pause', value=None, note='')
    >>> decode("/theta", ["x"])
    Traceback (most recent call last):
    ...
    freeform.viewer.remote.addresses.Refused: /theta takes one number (got 'x')
    """
    a = BY_PATH.get(address) if isinstance(address, str) else None
    if a is None:
        raise Refused(f"unknown address {show(address, 80)}")
    args = tuple(args)
    if a.args == "":
        if args:
            raise Refused(f"{a.path} takes no arguments (got {_shown(args)})")
        return Command(a.op)
    if a.args == "i?":
        return Command(a.op, _switch(a, args))
    if len(args) != 1:
        raise Refused(f"{a.path} takes one {_kind(a)} (got {_shown(args)})")
    if a.args == "f":
        return _number(a, args[0])
    return Command(a.op, _text(a, args[0]))


def _kind(a: Address) -> str:
    return "number" if a.args == "f" else "string"


def _shown(args: tuple) -> str:
    return "nothing" if not args else ", ".join(show(v, 40) for v in args[:4])


def _number(a: Address, v: object) -> Command:
    """A number (an OSC int or float; not a boolean), finite, clamped into [lo, hi]."""
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise Refused(f"{a.path} takes one number (got {show(v, 40)})")
    x = float(v)
    if not math.isfinite(x):
        raise Refused(f"{a.path} takes a finite number (got {show(v, 40)})")
    assert a.lo is not None and a.hi is not None
    c = min(max(x, a.lo), a.hi)
    if c != x:
        return Command(a.op, c, f"{a.path} {x:g} is out of range; clamped to {c:g}")
    return Command(a.op, x)


def _switch(a: Address, args: tuple) -> bool | None:
    """Nothing (None: toggle), or one 0/1 (an int, float or OSC boolean)."""
    if not args:
        return None
    v = args[0]
    if len(args) == 1 and isinstance(v, int | float) and v in (0, 1):
        return bool(v)
    raise Refused(f"{a.path} takes nothing (toggle) or one 0/1 (got {_shown(args)})")


def _text(a: Address, v: object) -> str:
    """A string: one of the choices, or (no choices) a non-empty path without NUL."""
    if not isinstance(v, str):
        raise Refused(f"{a.path} takes one string (got {show(v, 40)})")
    if a.choices:
        if v not in a.choices:
            raise Refused(f"{a.path}: {show(v, 40)} is not one of {', '.join(a.choices)}")
        return v
    if not v.strip() or "\0" in v or len(v) > MAX_TEXT:
        raise Refused(f"{a.path}: not a usable path: {cut(v, 80)!r}")
    return v
