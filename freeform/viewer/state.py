"""The viewer's one explicit application state object.

Everything the control panel edits or shows lives in :class:`AppState`; panel functions take
the state and change its fields, and ask for work (save a file, rebuild, quit) by appending an
:class:`Action` to ``state.actions``, which the application runs after the UI pass. GL objects,
the window and the worker thread are *not* in the state (they belong to the application), so the
state can be made and checked in a test without a display.
"""

from __future__ import annotations

import collections
from dataclasses import dataclass, field

import numpy as np

from freeform.engine.animation import Animation
from freeform.engine.params import Params
from freeform.render.style.look import Look
from freeform.sources import Source
from freeform.viewer.camera import Camera


@dataclass(frozen=True)
class Action:
    """A request from the UI or the keyboard: ``name`` and its argument."""

    name: str
    arg: object = None


#: the actions the application understands (``actions.HANDLERS``)
ACTIONS = (
    "rebuild",  # build state.source with state.params (a new complex, layers or solver)
    "load",  # arg: path of a design/complex file
    "new_seed",  # a random seed for the generator
    "next_seed",  # seed + 1 (or the next exhibition design)
    "prev_seed",  # seed - 1 (or the exhibition design shown before)
    "save_png",  # arg: (path, (W, H))
    "save_svg",  # arg: path
    "save_design",  # arg: path
    "screenshot",  # arg: path or None (a time-stamped name)
    "fit",
    "fullscreen",
    "quit",
    "edit",  # edit mode on / off (viewer/edit/editor.py)
    "edit_undo",
    "edit_redo",
    "edit_save",  # arg: path of the complex file
    "edit_tune",  # arg: (vertex, {"tau": .., "alpha": .., "color": ..})
    "edit_delete",  # the point under the cursor, else the selected one
)


@dataclass
class FrameStats:
    """Rolling frame timings (seconds) for the panel and the benchmark."""

    frame: collections.deque = field(default_factory=lambda: collections.deque(maxlen=240))
    update: collections.deque = field(default_factory=lambda: collections.deque(maxlen=240))
    draw: collections.deque = field(default_factory=lambda: collections.deque(maxlen=240))
    frames: int = 0

    def median_ms(self, which: str) -> float:
        q = getattr(self, which)
        return float(np.median(q) * 1e3) if q else 0.0

    def fps(self) -> float:
        m = self.median_ms("frame")
        return 1e3 / m if m > 0 else 0.0


@dataclass
class AppState:
    """What the viewer shows and how; see the module docstring."""

    source: Source = field(default_factory=Source)
    params: Params = field(default_factory=Params)  # the chosen values (τ/θ when not moving)
    look: Look = field(default_factory=Look)
    animation: Animation = field(default_factory=Animation)
    animate: bool = False
    paused: bool = False
    clock_s: float = 0.0  # animation clock: advances while animating and not paused
    speed: float = 1.0  # the rate of the τ and θ sweeps (remote control's /speed)
    motion_s: float = 0.0  # the sweeps' clock: advances with clock_s, at ``speed`` times its rate
    live: Params = field(default_factory=Params)  # the parameters on screen this frame
    camera: Camera = field(default_factory=Camera)

    show_ui: bool = True
    show_help: bool = False
    fullscreen: bool = False
    exhibition: bool = False
    ui_scale: float = 1.0  # HiDPI: the panel's size factor in imgui points (see App.ui_scale)

    # output fields of the panel
    png_size: tuple[int, int] = (3200, 3200)
    out_path: str = "freeform"  # file name stem for saves
    load_path: str = ""

    # status shown in the panel
    message: str = ""
    message_error: bool = False
    rosettes: int = 0
    broken: int = 0
    design_label: str = ""
    stats: FrameStats = field(default_factory=FrameStats)

    build_running: bool = False  # the builder's progress, copied here once a frame
    build_stage: str = ""
    build_fraction: float = 0.0
    build_elapsed: float = 0.0
    build_label: str = ""
    playlist_lines: tuple[str, ...] = ()  # exhibition status for the panel

    # edit mode (viewer/edit/editor.py; the records themselves live in app.editor)
    editing: bool = False
    edit_tool: str = "points"
    edit_selected: int = -1  # the picked point or rosette, or -1
    edit_tuning: dict = field(default_factory=dict)  # the picked rosette's tuning
    edit_path: str = "edited.json"
    edit_counts: tuple[int, int, int] = (0, 0, 0)  # points, undo steps, redo steps

    actions: list[Action] = field(default_factory=list)
    widget_rects: dict[str, tuple[float, float, float, float]] = field(default_factory=dict)

    def ask(self, name: str, arg: object = None) -> None:
        """Queue an action for the application."""
        self.actions.append(Action(name, arg))

    def say(self, text: str, error: bool = False) -> None:
        """Show a one-line status message."""
        self.message, self.message_error = text, error
