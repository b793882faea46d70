"""``freeform view``: the live viewer and the exhibition mode on the command line.

    freeform view [design options] [appearance options] [--animate] [--fullscreen]
                  [--exhibition [--interval S] [--playlist FOLDER | --seeds A:B]]
                  [--osc [HOST:]PORT] [--midi [PORT]] [--frames N] [--screenshot FILE]

``--frames N`` renders N frames showing the design (after it is built) and exits; with
``--screenshot FILE`` the last frame's window contents are written to FILE (also on a normal
quit). ``--dt S`` makes the animation clock advance S seconds per frame instead of real time, so
a scripted run is the same on every machine. ``--osc PORT`` listens for OSC remote control on
that UDP port, ``--midi`` reads a controller's knobs (docs/remote.md). Exit status: 0, or 2
with a one-line message for a bad option, a design that cannot be built, a port that cannot be
had, or no display.
"""

from __future__ import annotations

import argparse
import logging
import logging.handlers
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from freeform.cli.args import (
    add_look_options,
    animation_from_args,
    look_for,
    look_from_args,
    params_from_args,
    source_from_args,
)
from freeform.cli.values import parse_size
from freeform.engine.errors import ParameterError, cut, show
from freeform.engine.io.atomic import check_output
from freeform.engine.limits import check, limit

if TYPE_CHECKING:
    from freeform.viewer.app import App


def _check_seeds(text: str) -> None:
    """--seeds A:B against the seed range and the playlist limit, before the list is made."""
    parts = text.split(":", 1) if ":" in text else text.split(",")
    try:
        nums = [int(p) for p in parts if p.strip() and len(p.strip()) <= 20]
    except ValueError:
        return  # playlist.parse_seeds names the problem
    if any(not 0 <= n <= limit("seed") for n in nums):
        raise ParameterError(f"--seeds: seeds are between 0 and {int(limit('seed'))}")
    if ":" in text and len(nums) == 2:
        check("playlist", nums[1] - nums[0] + 1, f"--seeds {text}")


def add_command(
    subparsers: argparse._SubParsersAction, design_options: argparse.ArgumentParser
) -> None:
    """Add the ``view`` subcommand."""
    v = subparsers.add_parser(
        "view",
        parents=[design_options],
        help="the live viewer (window, panel, animation, exhibition mode)",
        description="Show a design in a window with a control panel; animate τ and θ; run a "
        "full-screen exhibition. Press F1 in the window for the keys.",
    )
    add_look_options(v)
    _window_flags(v.add_argument_group("window"))
    _animation_flags(v)
    _exhibition_flags(v.add_argument_group("exhibition"))
    r = v.add_argument_group("remote control (docs/remote.md)")
    r.add_argument(
        "--osc",
        metavar="[HOST:]PORT",
        help="listen for OSC messages on this UDP port (all interfaces, or HOST's)",
    )
    r.add_argument(
        "--midi",
        nargs="?",
        const="",
        metavar="PORT",
        help="MIDI knobs drive τ, θ and speed (the default input, or PORT; the [midi] extra)",
    )
    r.add_argument(
        "--midi-cc",
        default="1,2,3",
        metavar="T,H,S",
        help="the control change numbers of the τ, θ and speed knobs (1,2,3)",
    )
    s = v.add_argument_group("scripted runs")
    s.add_argument(
        "--frames",
        type=int,
        metavar="N",
        help="quit after N frames showing designs (in an exhibition, counted over all of them)",
    )
    s.add_argument("--screenshot", metavar="FILE.png", help="write the last frame to FILE")
    s.add_argument("--dt", type=float, metavar="S", help="clock step per frame (default: real)")
    s.add_argument("--memory-log", type=float, default=600.0, metavar="S", help=argparse.SUPPRESS)
    v.set_defaults(func=cmd_view)


def _window_flags(w) -> None:
    w.add_argument("--size", default="1280x720", metavar="WxH", help="window size (1280x720)")
    w.add_argument("--fullscreen", action="store_true", help="start full screen")
    w.add_argument(
        "--monitor",
        type=int,
        default=0,
        help="monitor for full screen, or to centre the window on (0: primary)",
    )
    w.add_argument("--no-vsync", action="store_true", help="do not wait for the display")
    w.add_argument("--no-ui", action="store_true", help="start with the panel hidden (H shows it)")
    w.add_argument(
        "--edit", action="store_true", help="start in edit mode (E: points, gadgets, tuning)"
    )
    w.add_argument(
        "--samples",
        type=int,
        default=None,
        help="multisampling of the picture (default: 0, the strokes' exact coverage; 4 for the "
        "deviation style; 4: filled faces multisampled, as `render` draws PNGs)",
    )


def _animation_flags(v: argparse.ArgumentParser) -> None:
    """The sweeps of τ and θ, their defaults shown from the records themselves
    (engine/animation.py), not repeated here."""
    from freeform.engine.animation import EXHIBITION_ANIMATION, WAVEFORMS, Animation

    live, gallery = Animation(), EXHIBITION_ANIMATION

    def rng(m) -> str:
        return f"{m.lo:g}:{m.hi:g}"

    a = v.add_argument_group(
        f"animation (θ in degrees; an exhibition moves slower: τ {rng(gallery.tau)} in "
        f"{gallery.tau.period_s:g} s, θ {rng(gallery.theta_deg)} in "
        f"{gallery.theta_deg.period_s:g} s)"
    )
    a.add_argument("--animate", action="store_true", help="animate τ and θ from the start")
    a.add_argument("--tau-range", metavar="A:B", help=f"τ sweep ({rng(live.tau)})")
    a.add_argument(
        "--theta-range", metavar="A:B", help=f"θ sweep in degrees ({rng(live.theta_deg)})"
    )
    a.add_argument(
        "--tau-period",
        type=float,
        metavar="S",
        help=f"seconds per τ sweep ({live.tau.period_s:g})",
    )
    a.add_argument(
        "--theta-period",
        type=float,
        metavar="S",
        help=f"seconds per θ sweep ({live.theta_deg.period_s:g})",
    )
    a.add_argument(
        "--waveform", choices=WAVEFORMS, help=f"shape of both sweeps ({live.tau.waveform})"
    )
    a.add_argument("--still", choices=("tau", "theta"), help="keep this one still")


def _exhibition_flags(e) -> None:
    e.add_argument(
        "--exhibition", action="store_true", help="full screen, no panel or cursor, a playlist"
    )
    e.add_argument(
        "--interval",
        type=float,
        default=60.0,
        metavar="S",
        help="seconds each design is shown (60)",
    )
    e.add_argument(
        "--fade", type=float, default=None, metavar="S", help="cross-fade (2 s, at most interval/3)"
    )
    e.add_argument("--playlist", metavar="FOLDER", help="show the .json design files of FOLDER")
    e.add_argument(
        "--seeds",
        metavar="A:B|A:|LIST",
        help="generated designs (the design options' generator) with these seeds "
        "(default: from --seed on, forever)",
    )
    e.add_argument("--windowed", action="store_true", help="exhibition in a window (testing)")
    e.add_argument("--log", metavar="FILE", help="also log to FILE (rotated at 1 MiB)")


def _setup_logging(path: str | None) -> None:
    log = logging.getLogger("freeform.viewer")
    log.setLevel(logging.INFO)
    if not any(getattr(h, "_freeform", False) for h in log.handlers):
        h = logging.StreamHandler(sys.stderr)
        h.setFormatter(logging.Formatter("freeform: %(message)s"))
        h._freeform = True  # type: ignore[attr-defined]
        log.addHandler(h)
    if path:
        try:
            fh = logging.handlers.RotatingFileHandler(path, maxBytes=2**20, backupCount=3)
        except OSError as e:
            raise ParameterError(f"--log {path}: cannot write: {e.strerror}") from None
        fh.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(message)s"))
        log.addHandler(fh)
    log.propagate = False


def cmd_view(a: argparse.Namespace) -> int:
    return app_from_args(a).run()


def app_from_args(a: argparse.Namespace) -> App:
    """The viewer application the parsed ``view`` options describe (not yet running)."""
    if a.screenshot:
        check_output(a.screenshot, "--screenshot")
    if a.log and Path(a.log).is_dir():
        raise ParameterError(f"--log {a.log}: is a directory; give a file name")
    _setup_logging(a.log)
    size = parse_size(a.size)
    _check_view_flags(a)
    look = look_from_args(a)
    source = source_from_args(a)
    anim = animation_from_args(a, a.exhibition)
    state = _state(a, source, look, anim)
    opt = _options(a, size)
    from freeform.viewer.app import App

    if a.exhibition:
        _exhibition(a, state, opt)
        first = None
    else:
        first = _first_design(a, state)
    if a.osc is not None or a.midi is not None:  # last: a bad option leaves no port open
        opt.remote = _remote(a.osc, a.midi, a.midi_cc)
    return App(state, opt, first)


def _osc_address(text: str) -> tuple[str, int]:
    """``PORT`` (every interface) or ``HOST:PORT``; the port between 1 and 65535."""
    host, _, port = text.rpartition(":")
    host = host.strip("[]") or "0.0.0.0"
    if not port.strip().isdigit() or not 1 <= int(port) <= 65535:
        raise ParameterError(
            f"--osc: expected PORT or HOST:PORT, a port from 1 to 65535 (got {show(text, 60)})"
        )
    return host, int(port)


def _remote(osc: str | None, midi: str | None = None, midi_cc: str = "1,2,3"):
    """The remote control, its UDP port bound and its MIDI port open now (a port in use is an
    error before any window opens)."""
    from freeform.viewer.remote.control import Remote

    ccs = _midi_ccs(midi_cc) if midi is not None else None
    server = _osc_server(osc) if osc is not None else None
    try:
        return Remote(server, _midi_input(midi, ccs) if midi is not None else None)
    except ParameterError:
        if server is not None:
            server.close()
        raise


def _midi_ccs(text: str) -> tuple[int, int, int]:
    parts = text.split(",")
    if len(parts) != 3 or not all(p.strip().isdigit() and int(p) <= 127 for p in parts):
        raise ParameterError(
            f"--midi-cc: expected three CC numbers 0-127, T,H,S (got {show(text, 40)})"
        )
    ccs = tuple(int(p) for p in parts)
    if len(set(ccs)) != 3:
        raise ParameterError(
            f"--midi-cc: the three knobs need three different numbers (got {show(text, 40)})"
        )
    return ccs  # type: ignore[return-value]


def _midi_input(name: str, ccs):
    from freeform.viewer.remote.midi import MidiInput

    try:
        return MidiInput(name or None, ccs)
    except ImportError:
        raise ParameterError(
            "--midi needs mido and python-rtmidi: pip install mido python-rtmidi (in a checkout of "
            "freeform: pip install '.[midi]')"
        ) from None
    except OSError as e:  # no such port, no MIDI system (ALSA's sequencer, CoreMIDI)
        reason = (str(e).strip().splitlines() or [type(e).__name__])[0]
        raise ParameterError(
            f"--midi {cut(name or '(the default input)', 60)}: cannot open it: {cut(reason, 120)}"
        ) from None


def _osc_server(text: str):
    from freeform.viewer.remote.server import OscServer

    host, port = _osc_address(text)
    try:
        return OscServer(host, port)
    except OSError as e:  # in use, not allowed, an unknown host
        reason = e.strerror or str(e)
        raise ParameterError(
            f"--osc {cut(text, 60)}: cannot listen on UDP port {port} of {host}: {reason}"
        ) from None


def _check_view_flags(a: argparse.Namespace) -> None:
    """The window's, the clock's and the exhibition's numbers, and which flags go together."""
    if a.frames is not None and a.frames < 1:
        raise ParameterError(f"--frames must be at least 1 (got {show(a.frames, 40)})")
    if a.dt is not None and not (0.0 <= a.dt <= 60.0):
        raise ParameterError(f"--dt must be between 0 and 60 seconds (got {a.dt:g})")
    if not 0 < a.interval <= 1e7:
        raise ParameterError(f"--interval must be positive, at most 1e7 s (got {a.interval:g})")
    if a.fade is not None and not 0 <= a.fade <= a.interval:
        raise ParameterError(f"--fade must be between 0 and the interval (got {a.fade:g})")
    if not 0 <= a.monitor <= 64:
        raise ParameterError(f"--monitor must be between 0 and 64 (got {show(a.monitor, 40)})")
    if a.samples is not None and not 0 <= a.samples <= 16:
        raise ParameterError(f"--samples must be between 0 and 16 (got {show(a.samples, 40)})")
    if a.seeds:
        _check_seeds(a.seeds)
    if (a.playlist or a.seeds) and not a.exhibition:
        raise ParameterError("--playlist and --seeds need --exhibition")
    if a.playlist and a.seeds:
        raise ParameterError("give --playlist or --seeds, not both")


def _state(a: argparse.Namespace, source, look, anim):
    """The application state the flags start with (panel, edit mode, full screen)."""
    from freeform.viewer.state import AppState

    state = AppState(source=source, look=look, animation=anim, animate=a.animate)
    state.show_ui = not (a.no_ui or a.exhibition)
    if getattr(a, "edit", False):
        if a.exhibition:
            raise ParameterError("--edit and --exhibition do not go together")
        state.editing = True  # the editor starts on the first design (viewer/edit/editor.py)
    state.fullscreen = a.fullscreen or (a.exhibition and not a.windowed)
    return state


def _options(a: argparse.Namespace, size: tuple[int, int]):
    """How the window runs: size, monitor, vsync, a scripted run's frames and clock."""
    from freeform.viewer.options import Options

    return Options(
        size=size,
        monitor=a.monitor,
        vsync=not a.no_vsync,
        frames=a.frames,
        screenshot=a.screenshot,
        dt=a.dt,
        memory_log_s=a.memory_log,
        samples=a.samples,
    )


def _exhibition(a: argparse.Namespace, state, opt) -> None:
    """An exhibition's playlist (a folder's files, or the generator's seeds) and its timing."""
    from freeform.viewer.exhibition import playlist
    from freeform.viewer.exhibition.schedule import Exhibition
    from freeform.viewer.exhibition.screen import Chosen

    source = state.source
    if a.playlist:
        items = playlist.from_folder(a.playlist, source)
    else:
        seeds = playlist.parse_seeds(a.seeds) if a.seeds else None
        if source.is_file:
            raise ParameterError("--exhibition with a file: use --playlist FOLDER")
        items = playlist.from_seeds(source, seeds)
    fade = a.fade if a.fade is not None else min(2.0, a.interval / 3)
    state.params = params_from_args(a, {})
    state.animate = True
    # generated designs take the screen's shape and density unless the flags gave them
    given = Chosen(aspect=a.aspect is None, density=a.points is None and a.grid is None)
    opt.exhibition = Exhibition(items, a.interval, max(fade, 0.0), screen=given)
    opt.title = "freeform exhibition"


def _first_design(a: argparse.Namespace, state):
    """The build request of the design to show first; its complex is read here (quick), so
    that a bad file or option fails before a window opens."""
    from freeform.sources.load import load_any  # a sphere complex too: a globe
    from freeform.viewer.builder import BuildRequest

    cx, stored = load_any(state.source)
    state.params = params_from_args(a, stored)
    state.look = look_for(state.look, a, state.params.geometry)
    return BuildRequest(state.source, state.params, complex=cx)
