"""Actions: what the panel and the keyboard ask the application to do after the UI pass.

The panel appends an ``Action(name, arg)`` to ``state.actions`` (``state.ACTIONS`` lists the
names); :func:`run_actions` runs them after the frame, through :data:`HANDLERS`, one function
per action. Builds go to the builder thread (the design on screen stays meanwhile); saves write
files atomically and wait for the model's background work (a file gets the optimised field and
the right X/PIC choices). A failing action is one line in the panel and the log, never a crash.
Every function takes the application (``app.App``; not imported here: app → actions only).
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import replace
from datetime import datetime
from pathlib import Path
from typing import Any

from freeform.engine.design.planar import Design
from freeform.engine.errors import FreeformError
from freeform.sources.generators import Source, options_of
from freeform.viewer.builder import BuildRequest

log = logging.getLogger("freeform.viewer")


def run_actions(app) -> None:
    """Run (and empty) the queue of actions the UI asked for."""
    st = app.state
    actions, st.actions = st.actions, []
    for a in actions:
        try:
            run_action(app, a.name, a.arg)
        except (FreeformError, OSError, ValueError) as e:
            log.warning("%s failed: %s", a.name, e)
            st.say(f"{a.name}: {e}", error=True)


def run_action(app, name: str, arg: object = None) -> None:
    handler = HANDLERS.get(name)
    if handler is None:
        raise ValueError(f"unknown action {name!r}")
    handler(app, arg)


def settled_design(app) -> Design:
    """The design on screen with its background work done (what a saved file holds)."""
    if app.model is None:
        raise FreeformError("no design yet")
    if app.model.wanted() is not None:
        app.model.settle()  # a save may wait; a frame never does
        app.redraw()
    return app.model.design


def _rebuild(app, arg: object) -> None:
    st = app.state
    if app.exhibition is not None:
        st.say("in an exhibition, layers and solver apply from the next design")
        return
    app.request(BuildRequest(st.source, st.params))


def _load(app, arg: object) -> None:
    st = app.state
    if app.exhibition is not None:
        st.say("an exhibition shows its playlist; load files in the viewer", error=True)
        return
    path = str(arg)
    if not Path(path).is_file():
        raise FileNotFoundError(f"{path}: no such file")
    st.load_path = path
    app.request(BuildRequest(Source(complex=path), st.params, file_params=True))


def _seed(step: int) -> Callable[[Any, object], None]:
    """The seed one up (``step`` 1: the next design), one down (-1: the previous one) or a
    random one (0); in an exhibition, the playlist's next or previous design."""

    def seed(app, arg: object) -> None:
        st = app.state
        if app.exhibition is not None:
            if step >= 0:
                app.exhibition.skip()
            elif not app.exhibition.back():
                st.say("no design was shown before this one", error=True)
            return
        src = st.source
        if src.is_file or "seed" not in options_of(src.complex):
            st.say(f"{src.describe()} has no seed", error=True)
            return
        if step < 0 and src.seed <= 0:
            st.say("the seed is 0 already", error=True)
            return
        new = src.seed + step if step else int(app.rng.integers(1, 2**31 - 1))
        st.source = replace(src, seed=new)
        app.request(BuildRequest(st.source, st.params))

    return seed


def _save_png(app, arg: object) -> None:
    path, size = arg  # type: ignore[misc]
    design = settled_design(app)
    from freeform.export.png import write_png

    t = time.perf_counter()
    write_png(design, app.state.look, path, size, ctx=app.ctx)
    app.ctx.screen.use()
    app.state.say(f"wrote {path} ({size[0]}×{size[1]}, {time.perf_counter() - t:.1f} s)")


def _save_svg(app, arg: object) -> None:
    design = settled_design(app)
    from freeform.engine.io.atomic import atomic_write
    from freeform.export.svg import design_svg

    atomic_write(str(arg), design_svg(design, app.state.look))
    app.state.say(f"wrote {arg}")


def _save_design(app, arg: object) -> None:
    design = settled_design(app)
    from freeform.engine.io.atomic import atomic_write
    from freeform.engine.io.encode import dumps

    atomic_write(str(arg), dumps(design))
    app.state.say(f"wrote {arg}")


def _screenshot(app, arg: object) -> None:
    stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
    app.pending_shot = str(arg) if arg else f"freeform-screenshot-{stamp}.png"


def _quit(app, arg: object) -> None:
    app.quit = True


def _edit_delete(app, arg: object) -> None:
    import imgui_bundle.imgui as imgui

    io = imgui.get_io()
    sx, sy = io.display_framebuffer_scale.x, io.display_framebuffer_scale.y
    px = (io.mouse_pos.x * sx, io.mouse_pos.y * sy)
    fb = app.win.framebuffer_size()
    ok = px[0] == px[0] and abs(px[0]) < 1e30  # no mouse: the selected point
    app.editor.delete_selected(app, px if ok else None, fb)


def _edit_save(app, arg: object) -> None:
    app.editor.save(app, str(arg or app.state.edit_path))


def _edit_tune(app, arg: object) -> None:
    v, entry = arg  # type: ignore[misc]
    app.editor.tune(app, int(v), dict(entry))


#: action name (``state.ACTIONS``) → what it does
HANDLERS: dict[str, Callable[[Any, object], None]] = {
    "rebuild": _rebuild,
    "load": _load,
    "new_seed": _seed(step=0),
    "next_seed": _seed(step=1),
    "prev_seed": _seed(step=-1),
    "save_png": _save_png,
    "save_svg": _save_svg,
    "save_design": _save_design,
    "screenshot": _screenshot,
    "fit": lambda app, arg: app.fit_camera(),
    "fullscreen": lambda app, arg: app.toggle_fullscreen(),
    "quit": _quit,
    "edit": lambda app, arg: app.editor.toggle(app),
    "edit_undo": lambda app, arg: app.editor.undo(app),
    "edit_redo": lambda app, arg: app.editor.redo(app),
    "edit_save": _edit_save,
    "edit_tune": _edit_tune,
    "edit_delete": _edit_delete,
}
