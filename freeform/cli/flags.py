"""Command-line flags generated from the field metadata of a frozen record (``Params``,
``Look``): the same definition that generates the viewer's panel (viewer/panel.py).

Each field gives one flag, whose name (``--`` + the field name, ``_deg`` dropped, ``_`` → ``-``;
or the metadata's ``flag``), kind of value (from the field's type), range and help text with
the default all come from the field. Values are parsed here, range-checked by the record's
own validation, and every error is one line naming the flag. A field added to the record is a
new flag with no other change.
"""

from __future__ import annotations

import argparse
import math
from dataclasses import MISSING, fields
from typing import Any

from freeform.engine.errors import ParameterError, show
from freeform.engine.params import flag_name


def kind_of(f) -> str:
    """'bool', 'int', 'float', 'pair' (WxH), 'choice' or 'str', from the type annotation."""
    t = f.type if isinstance(f.type, str) else getattr(f.type, "__name__", str(f.type))
    if t == "bool":
        return "bool"
    if f.metadata.get("choices"):
        return "choice"
    if t in ("int", "float"):
        return t
    if t.replace(" ", "") in ("tuple[int,int]",):
        return "pair"
    return "str"


def _default(f) -> Any:
    return f.default if f.default is not MISSING else f.default_factory()  # type: ignore[misc]


def _fmt(v: Any) -> str:
    if isinstance(v, tuple) and len(v) == 2:
        return f"{v[0]}x{v[1]}"
    if v is None:
        return "none"
    return f"{v:g}" if isinstance(v, float) else str(v)


def flags_of(cls, names: dict[str, str] | None = None) -> dict[str, str]:
    """field name → its flag, for the fields of ``cls`` that have one."""
    names = names or {}
    out = {}
    for f in fields(cls):
        flag = names.get(f.name, flag_name(f.name, f.metadata))
        if flag:
            out[f.name] = flag
    return out


def help_text(f) -> str:
    m, d = f.metadata, _default(f)
    text = m.get("help") or f.name.replace("_", " ")
    if m.get("lo") is not None and m.get("hi") is not None:
        between = "strictly between" if m.get("open_range", False) else "between"
        text += f", {between} {m['lo']:g} and {m['hi']:g}{m.get('unit', '')}"
    if m.get("word"):
        word, _, what = m["word"]
        text += f"; or {word}: {what}"
    if kind_of(f) == "bool":  # the flag switches from the default
        return (
            f"{text}: this flag turns it {'off' if d else 'on'} (default: {'on' if d else 'off'})"
        ).replace("%", "%%")
    if "default" in text:  # the help says it already (--background: the palette's)
        return text.replace("%", "%%")
    return f"{text} (default: {_fmt(d)})".replace("%", "%%")


def add_flags(group, cls, names: dict[str, str] | None = None) -> None:
    """One flag per field of ``cls`` (``names`` renames some: flags kept from before)."""
    for fname, flag in flags_of(cls, names).items():
        f = {f.name: f for f in fields(cls)}[fname]
        kind, h = kind_of(f), help_text(f)
        if kind == "bool":
            # a flag switches from the default: --tile (default off), --no-fill (default on)
            const = not _default(f)
            group.add_argument(
                flag, dest=fname, action="store_const", const=const, default=None, help=h
            )
        elif kind == "choice" and f.metadata.get("parse") is None:
            group.add_argument(
                flag,
                dest=fname,
                choices=[str(c) for c in f.metadata["choices"]],
                default=None,
                help=h,
            )
        else:
            metavar = {"int": "N", "float": "X", "pair": "WxH"}.get(kind, "TEXT")
            if f.metadata.get("unit") == "°":
                metavar = "DEG"
            group.add_argument(flag, dest=fname, default=None, metavar=metavar, help=h)


def values(cls, a: argparse.Namespace, names: dict[str, str] | None = None) -> dict[str, Any]:
    """The values the command line gives for fields of ``cls`` (typed; not yet range-checked:
    the record's validation does that, naming the flag)."""
    out: dict[str, Any] = {}
    by_name = {f.name: f for f in fields(cls)}
    for fname, flag in flags_of(cls, names).items():
        raw = getattr(a, fname, None)
        if raw is None:
            continue
        f = by_name[fname]
        word = f.metadata.get("word")
        if word and isinstance(raw, str) and raw.strip().lower() == word[0]:
            out[word[1]] = True
            continue
        out[fname] = parse_value(kind_of(f), raw, flag, f)
        if word:
            out[word[1]] = False
    return out


def parse_value(kind: str, raw: Any, flag: str, f=None) -> Any:
    if not isinstance(raw, str):
        return raw  # store_const values
    text = raw.strip()
    try:
        if kind == "float":
            v = float(text)
            if not math.isfinite(v):
                raise ValueError
            return v
        if kind == "int":
            if len(text) > 20:
                raise ValueError
            return int(text)
        if kind == "pair":
            w, h = text.lower().split("x")
            if len(w) > 9 or len(h) > 9:
                raise ValueError
            return int(w), int(h)
    except ValueError:
        what = {
            "float": "a number",
            "int": "an integer",
            "pair": "WxH such as 3x2",
        }[kind]
        also = ""
        if f is not None and f.metadata.get("word"):
            also = f" or {f.metadata['word'][0]}"
        raise ParameterError(f"{flag}: expected {what}{also} (got {show(raw)})") from None
    if kind == "choice" and f is not None and f.metadata.get("parse") is not None:
        try:  # a choice with its own reading (--show: any order or subset of the stages)
            return f.metadata["parse"](text)
        except ValueError as e:
            raise ParameterError(f"{flag}: {e}") from None
    if kind == "choice" and f is not None:
        for c in f.metadata["choices"]:
            if str(c) == text:
                return c
    return raw
