"""Keyboard shortcuts as data: the help overlay lists this table and the viewer dispatches on it.

Each :class:`Shortcut` names the imgui keys that trigger it, the text of the help overlay, and the
operation (``op``) the application performs (``input.KEY_OPS``). Shortcuts are ignored while a
text field or slider of the panel has the keyboard.
"""

from __future__ import annotations

from dataclasses import dataclass

#: nudges of the arrow keys (Shift: ten times as much)
TAU_STEP = 0.005
THETA_STEP_DEG = 0.5


@dataclass(frozen=True)
class Shortcut:
    keys: tuple[str, ...]  # imgui.Key attribute names
    label: str  # as shown in the help overlay
    does: str
    op: str
    repeat: bool = False  # whether holding the key repeats it
    ctrl: bool = False  # only with Ctrl (Cmd) held; the others only without it
    shift: bool | None = None  # True / False: only with / without Shift; None: either


SHORTCUTS: tuple[Shortcut, ...] = (
    Shortcut(("space",), "Space", "pause / resume the motion", "pause"),
    Shortcut(("f", "f11"), "F", "full screen on / off", "fullscreen"),
    Shortcut(
        ("h", "tab"), "H, Tab", "hide / show the panel (and the cursor in an exhibition)", "ui"
    ),
    Shortcut(("s",), "S", "screenshot of the window (freeform-screenshot-….png)", "screenshot"),
    Shortcut(("n",), "N", "next design (next seed, or the next of the playlist)", "next"),
    Shortcut(("r",), "R", "new random seed", "new_seed"),
    Shortcut(("a",), "A", "animation on / off", "animate"),
    Shortcut(("up_arrow",), "Up / Down", "nudge τ up / down (Shift: ×10)", "tau+", True),
    Shortcut(("down_arrow",), "", "", "tau-", True),
    Shortcut(("right_arrow",), "Right / Left", "nudge θ up / down (Shift: ×10)", "theta+", True),
    Shortcut(("left_arrow",), "", "", "theta-", True),
    Shortcut(("_0", "home"), "0, Home", "fit the design to the window", "fit"),
    Shortcut(("equal", "keypad_add"), "+ / -", "zoom in / out about the centre", "zoom+", True),
    Shortcut(("minus", "keypad_subtract"), "", "", "zoom-", True),
    Shortcut(("e",), "E", "edit mode on / off (points, keep, gadgets, tuning)", "edit"),
    Shortcut(
        ("delete", "backspace"),
        "Delete",
        "edit mode: remove the point under the cursor",
        "edit_delete",
    ),
    Shortcut(("z",), "Ctrl+Z", "edit mode: undo", "edit_undo", True, ctrl=True, shift=False),
    Shortcut(("y",), "Ctrl+Y, Ctrl+Shift+Z", "edit mode: redo", "edit_redo", True, ctrl=True),
    Shortcut(("z",), "", "", "edit_redo_z", True, ctrl=True, shift=True),
    Shortcut(("s",), "Ctrl+S", "edit mode: save the complex file", "edit_save", ctrl=True),
    Shortcut(("f1", "slash"), "F1, ?", "this help", "help"),
    Shortcut(("escape", "q"), "Esc, Q", "close this help; quit", "quit"),
)

#: mouse gestures, for the help overlay
MOUSE_HELP = (
    ("drag", "pan"),
    ("wheel", "zoom about the cursor"),
    ("double-click", "fit to the window"),
    ("drop a file", "load a design or complex file"),
    ("edit: click / drag / right-click", "add / move / remove a point (tool: points)"),
    ("edit: click a rosette", "keep or drop it, mark a gadget, or pick it to tune"),
    ("edit: middle drag", "pan"),
)
