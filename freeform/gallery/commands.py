"""The exact command line that makes each figure, from its options.

The options have the library's names (``theta_deg``, ``gadget_probs``, ``color_by``); the
command line names them by their flags (``--theta``, ``--gadget-probs``, ``--color-by``). That
table is the command line's own (``cli.args.flag_names``); the command passes it in, so this
package does not reach up into the command line. Values are written as the flags take them:
a grid or a count of periods as ``WxH``, other tuples comma separated, floats as ``%g``.
"""

from __future__ import annotations

import shlex
from typing import Any

from freeform.gallery.figures import QUICK_SIZE, QUICK_SWEEP, SIZE, SWEEP, Figure


def value_text(v: Any) -> str:
    """A value as its flag takes it.

    >>> value_text((12, 12)), value_text((0.5, 0.5, 0.0)), value_text(0.80), value_text("lines")
    ('12x12', '0.5,0.5,0', '0.8', 'lines')
    """
    if isinstance(v, bool):
        raise TypeError("a figure's options hold no booleans (their flags differ)")
    if isinstance(v, tuple) and len(v) == 2 and all(isinstance(x, int) for x in v):
        return f"{v[0]}x{v[1]}"
    if isinstance(v, tuple):
        return ",".join(value_text(x) for x in v)
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


def option_args(options: dict[str, Any], flags: dict[str, str]) -> list[str]:
    """``--flag value`` for every option, in the options' order (``complex`` first); a tuple of
    words is a repeated flag (``centres``: ``--centre A --centre B``).

    >>> option_args({"centres": ("0,0:16", "1,1:9"), "complex": "points"}, {
    ...     "centres": "--centre", "complex": "--complex"})
    ['--complex', 'points', '--centre', '0,0:16', '--centre', '1,1:9']
    """
    out: list[str] = []
    for name, v in sorted(options.items(), key=lambda kv: kv[0] != "complex"):
        if isinstance(v, tuple) and all(isinstance(x, str) for x in v):
            for x in v:
                out += [flags[name], x]
        else:
            out += [flags[name], value_text(v)]
    return out


def size_of(quick: bool) -> tuple[int, int]:
    s = QUICK_SIZE if quick else SIZE
    return s, s


def sweep_of(quick: bool) -> tuple[float, float, float]:
    return QUICK_SWEEP if quick else SWEEP


def arguments(fig: Figure, suffix: str, quick: bool, flags: dict[str, str]) -> list[str]:
    """The arguments of ``freeform`` that write ``ID.SUFFIX`` (run in the gallery's folder)."""
    opts = fig.options_for(quick)
    out = f"{fig.id}.{suffix}"
    if fig.kind in ("render", "tuned"):
        w, h = size_of(quick)
        return ["render", *option_args(opts, flags), "--size", f"{w}x{h}", "-o", out]
    if fig.kind == "sweep":
        a, b, step = sweep_of(quick)
        sweep = f"{a:g}:{b:g}:{step:g}"
        return ["quality", *option_args(opts, flags), "--tau-sweep", sweep, "-o", out]
    # the §7 alternatives have no command of their own: the gallery draws them
    return ["gallery", "-o", ".", "--only", fig.id, *(["--quick"] if quick else [])]


def command_lines(fig: Figure, quick: bool, flags: dict[str, str]) -> list[str]:
    """The shell lines that make the figure's files (one, or one per file)."""
    lines = []
    for suffix in ("png", "svg"):
        line = "freeform " + shlex.join(arguments(fig, suffix, quick, flags))
        if line not in lines:
            lines.append(line)
    return lines
