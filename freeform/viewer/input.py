"""Input: the mouse on the picture (pan, zoom, fit) and the keyboard shortcuts.

The shortcuts are data twice over: ``keys.SHORTCUTS`` says which keys trigger which operation
(and is what the help overlay lists), and :data:`KEY_OPS` here says what each operation does,
one small function per operation. Nothing here runs expensive work: an operation changes the
state or asks for an action (``state.ask``), which the application runs after the UI pass.
Every function takes the application (``app.App``; not imported here, so that the viewer's
modules import in one direction: app → input).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from typing import Any

from imgui_bundle import imgui

from freeform.engine.params import inner_range
from freeform.viewer import camera as cam
from freeform.viewer import globe
from freeform.viewer.keys import SHORTCUTS, TAU_STEP, THETA_STEP_DEG

#: zoom per wheel notch, and per +/- key
WHEEL_ZOOM = 1.15
KEY_ZOOM = 1.25


def handle_input(app, fb: tuple[int, int]) -> None:
    """Mouse (pan, zoom, fit) on the background, and the keyboard shortcuts."""
    io = imgui.get_io()
    st = app.state
    sx, sy = io.display_framebuffer_scale.x, io.display_framebuffer_scale.y
    mouse = (io.mouse_pos.x * sx, io.mouse_pos.y * sy)
    if st.editing:  # edit mode: the editor has the buttons (viewer/edit/editor.py)
        over = not io.want_capture_mouse and app.structure is not None
        if over and io.mouse_wheel and math.isfinite(mouse[0]):
            st.camera = cam.zoom_about(st.camera, fb, mouse, WHEEL_ZOOM**io.mouse_wheel)
        if math.isfinite(mouse[0]):
            app.editor.mouse(app, fb, mouse, over)
    elif not io.want_capture_mouse and app.structure is not None:
        if io.mouse_wheel and math.isfinite(mouse[0]):
            st.camera = cam.zoom_about(st.camera, fb, mouse, WHEEL_ZOOM**io.mouse_wheel)
        if imgui.is_mouse_double_clicked(imgui.MouseButton_.left):
            app.fit_camera()
        elif imgui.is_mouse_clicked(imgui.MouseButton_.left):
            app.dragging = True
    if app.dragging:
        if imgui.is_mouse_down(imgui.MouseButton_.left):
            d = io.mouse_delta
            if (d.x or d.y) and math.isfinite(d.x):
                st.camera = cam.pan(st.camera, (d.x * sx, d.y * sy), fb)
        else:
            app.dragging = False
    globe.spin(app)  # an exhibition's globe turns slowly
    if io.want_capture_keyboard:
        return
    ctrl = io.key_ctrl or io.key_super
    for sc in SHORTCUTS:
        if sc.ctrl != ctrl or (sc.shift is not None and sc.shift != io.key_shift):
            continue
        if any(imgui.is_key_pressed(getattr(imgui.Key, k), sc.repeat) for k in sc.keys):
            key_op(app, sc.op, io.key_shift)


def key_op(app, op: str, shift: bool = False) -> None:
    """Perform a keyboard shortcut's operation (see ``keys.SHORTCUTS``)."""
    KEY_OPS[op](app, shift)


def nudge(app, name: str, delta: float) -> None:
    """Move τ or θ by ``delta``; a moving one has its whole sweep shifted instead."""
    st = app.state
    lo, hi = inner_range(name)
    if name in app.animated():
        m = getattr(st.animation, name)
        d = min(max(delta, lo - m.lo), hi - m.hi)
        st.animation = replace(st.animation, **{name: replace(m, lo=m.lo + d, hi=m.hi + d)})
    else:
        v = min(max(getattr(st.params, name) + delta, lo), hi)
        st.params = st.params.with_(**{name: v})


def _nudger(name: str, step: float) -> Callable[[Any, bool], None]:
    return lambda app, shift: nudge(app, name, step * (10.0 if shift else 1.0))


def _asker(action: str) -> Callable[[Any, bool], None]:
    return lambda app, shift: app.state.ask(action)


def _pause(app, shift: bool) -> None:
    app.state.paused = not app.state.paused


def _toggle_ui(app, shift: bool) -> None:
    app.state.show_ui = not app.state.show_ui
    app.apply_cursor()


def _animate(app, shift: bool) -> None:
    if not app.state.exhibition:  # an exhibition always moves
        app.state.animate = not app.state.animate


def _zoomer(factor: float) -> Callable[[Any, bool], None]:
    def zoom(app, shift: bool) -> None:
        fb = app.win.framebuffer_size()
        app.state.camera = cam.zoom_about(app.state.camera, fb, (fb[0] / 2, fb[1] / 2), factor)

    return zoom


def _help(app, shift: bool) -> None:
    app.state.show_help = not app.state.show_help


def _edit_only(action: str) -> Callable[[Any, bool], None]:
    """An edit-mode key: asks for ``action`` while editing, does nothing otherwise."""

    def op(app, shift: bool) -> None:
        if app.state.editing:
            app.state.ask(action, app.state.edit_path if action == "edit_save" else None)

    return op


def _quit(app, shift: bool) -> None:
    if app.state.show_help:
        app.state.show_help = False  # Esc closes the help first
    else:
        app.state.ask("quit")


#: operation (``Shortcut.op``) → what it does, given the application and whether Shift is down
KEY_OPS: dict[str, Callable[[Any, bool], None]] = {
    "pause": _pause,
    "fullscreen": _asker("fullscreen"),
    "ui": _toggle_ui,
    "screenshot": _asker("screenshot"),
    "next": _asker("next_seed"),
    "new_seed": _asker("new_seed"),
    "animate": _animate,
    "tau+": _nudger("tau", TAU_STEP),
    "tau-": _nudger("tau", -TAU_STEP),
    "theta+": _nudger("theta_deg", THETA_STEP_DEG),
    "theta-": _nudger("theta_deg", -THETA_STEP_DEG),
    "fit": _asker("fit"),
    "zoom+": _zoomer(KEY_ZOOM),
    "zoom-": _zoomer(1.0 / KEY_ZOOM),
    "help": _help,
    "quit": _quit,
    "edit": _asker("edit"),
    "edit_delete": _edit_only("edit_delete"),
    "edit_undo": _edit_only("edit_undo"),
    "edit_redo": _edit_only("edit_redo"),
    "edit_redo_z": _edit_only("edit_redo"),  # Ctrl+Shift+Z
    "edit_save": _edit_only("edit_save"),
}
