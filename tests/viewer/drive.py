"""Scripted input for the viewer tests: ``python drive.py SCENARIO OUT.json [view options]``.

Runs the viewer in this (child) process with hooks that inject imgui input events (mouse,
wheel, keys: what the glfw backend would queue for real ones) or faults, at given frames of the
design's appearance, and writes what happened to OUT.json. Frame numbers count frames that show
a design (``App.frames_shown``).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from imgui_bundle import imgui  # noqa: E402

import glfw  # noqa: E402  # isort: skip

from freeform.cli.main import build_parser  # noqa: E402
from freeform.cli.view import app_from_args  # noqa: E402
from freeform.viewer.app import App, Hooks  # noqa: E402


class Script:
    """Steps keyed by frame: ``inject`` steps run where input goes, ``before`` ones earlier."""

    def __init__(self) -> None:
        self.inject: dict[int, list] = {}
        self.before: dict[int, list] = {}
        self.mouse: tuple[float, float] | None = None

    def when(self, frame: int, cond, fn, limit: int = 400) -> None:
        """At ``frame``, or at the first later frame where ``cond(app)`` holds (a background
        build has landed, say), run ``fn`` before the frame; after ``limit`` frames, run it
        anyway (the record then shows what did not happen)."""

        def step(app, left=limit):
            if cond(app) or left <= 0:
                fn(app)
            else:
                self.at(app.frames_shown + 1, lambda a: step(a, left - 1), "before")

        self.at(frame, step, "before")

    def move(self, frame: int, where) -> None:
        """From ``frame`` on, the mouse is at ``where(app)`` (re-sent every frame: the glfw
        backend queues the real pointer's position in each of its new frames)."""

        def set_pos(app):
            self.mouse = where(app)

        set_pos.moves = True
        self.at(frame, set_pos)

    def at(self, frame: int, fn, where: str = "inject") -> None:
        getattr(self, where).setdefault(frame, []).append(fn)

    def hooks(self) -> Hooks:
        def run(table, mouse=False):
            def hook(app: App) -> None:
                # every event of a frame is taken in that frame, as the script sends them
                imgui.get_io().config_input_trickle_event_queue = False
                steps = table.pop(app.frames_shown, [])
                for fn in steps:
                    if getattr(fn, "moves", False):
                        fn(app)
                if mouse and self.mouse is not None:
                    # the real pointer goes there too, so that the backend's own position
                    # event (queued every frame) agrees with ours
                    glfw.set_cursor_pos(app.window, *self.mouse)
                    imgui.get_io().add_mouse_pos_event(*self.mouse)
                for fn in steps:
                    if not getattr(fn, "moves", False):
                        fn(app)

            return hook

        return Hooks(before_frame=run(self.before), inject_input=run(self.inject, True))


def ui(script: Script, out: dict) -> None:
    """Drag the τ slider, press keys, zoom and pan on the background."""

    def before_shot(app):
        out["tau0"] = app.state.params.tau
        out["theta0"] = app.state.params.theta_deg
        out["rects"] = sorted(app.state.widget_rects)
        app.pending_shot = "before.png"

    def slider_point(app, frac):
        x0, y0, x1, y1 = app.state.widget_rects["p.tau"]
        return (x0 + frac * (x1 - x0), 0.5 * (y0 + y1))

    io = imgui.get_io

    script.at(2, before_shot, "before")
    script.move(3, lambda app: slider_point(app, 0.90))
    script.at(4, lambda app: io().add_mouse_button_event(0, True))
    script.move(5, lambda app: slider_point(app, 0.95))
    script.at(6, lambda app: io().add_mouse_button_event(0, False))

    def after_slider(app):
        out["tau1"] = app.state.params.tau
        app.pending_shot = "after.png"

    script.at(8, after_slider, "before")
    # keys: Right (θ + 0.5°), Space (pause)
    for k, key in ((10, imgui.Key.right_arrow), (12, imgui.Key.space)):
        script.at(k, lambda app, key=key: io().add_key_event(key, True))
        script.at(k + 1, lambda app, key=key: io().add_key_event(key, False))

    def keys_done(app):
        out["theta1"] = app.state.params.theta_deg
        out["paused"] = app.state.paused
        out["scale0"] = app.state.camera.scale
        out["fitted0"] = app.state.camera.fitted

    script.at(17, keys_done, "before")
    # wheel and drag over the picture, right of the panel
    script.move(18, lambda app: (500.0, 200.0))
    script.at(19, lambda app: io().add_mouse_wheel_event(0.0, 2.0))

    def zoomed(app):
        out["scale1"] = app.state.camera.scale
        out["fitted1"] = app.state.camera.fitted
        out["center1"] = list(app.state.camera.center)

    script.at(21, zoomed, "before")
    script.at(22, lambda app: io().add_mouse_button_event(0, True))
    script.move(23, lambda app: (540.0, 230.0))
    script.move(24, lambda app: (560.0, 250.0))
    script.at(25, lambda app: io().add_mouse_button_event(0, False))

    def panned(app):
        out["center2"] = list(app.state.camera.center)

    script.at(27, panned, "before")
    # F1 shows the help, H hides the panel
    script.at(28, lambda app: io().add_key_event(imgui.Key.f1, True))
    script.at(29, lambda app: io().add_key_event(imgui.Key.f1, False))
    script.at(30, lambda app: out.__setitem__("help", app.state.show_help), "before")
    script.at(31, lambda app: io().add_key_event(imgui.Key.h, True))
    script.at(32, lambda app: io().add_key_event(imgui.Key.h, False))
    script.at(34, lambda app: out.__setitem__("show_ui", app.state.show_ui), "before")
    # N: the next seed, built in the background while frames go on
    script.at(35, lambda app: out.__setitem__("label0", app.state.design_label), "before")
    script.at(35, lambda app: io().add_key_event(imgui.Key.n, True))
    script.at(36, lambda app: io().add_key_event(imgui.Key.n, False))

    def rebuilt(app):
        out["seed2"] = app.state.source.seed
        out["label2"] = app.state.design_label

    script.when(46, lambda app: "seed=4" in app.state.design_label, rebuilt)
    # resize the window; F goes full screen and back
    script.at(47, lambda app: glfw.set_window_size(app.window, 480, 320), "before")

    def resized(app):
        out["fb_resized"] = list(glfw.get_framebuffer_size(app.window))
        out["texture_resized"] = list(app.textures[0].size)
        out["fitted_resized"] = app.state.camera.fitted
        app.pending_shot = "resized.png"

    script.at(52, resized, "before")
    script.at(53, lambda app: io().add_key_event(imgui.Key.f, True))
    script.at(54, lambda app: io().add_key_event(imgui.Key.f, False))

    def full(app):
        out["fb_full"] = list(glfw.get_framebuffer_size(app.window))
        out["fullscreen"] = app.state.fullscreen

    script.at(58, full, "before")
    script.at(59, lambda app: io().add_key_event(imgui.Key.f, True))
    script.at(60, lambda app: io().add_key_event(imgui.Key.f, False))
    script.at(
        64,
        lambda app: out.__setitem__("fb_back", list(glfw.get_framebuffer_size(app.window))),
        "before",
    )

    # the output buttons' actions, then loading the saved design file
    def save(app):
        out["saved_tau"] = app.design.params.tau
        app.state.ask("save_png", ("big.png", (900, 700)))
        app.state.ask("save_svg", "d.svg")
        app.state.ask("save_design", "d.json")

    script.at(40, save, "before")
    script.at(65, lambda app: app.state.ask("load", "d.json"), "before")

    def loaded(app):
        out["loaded_label"] = app.state.design_label
        out["loaded_tau"] = app.state.params.tau
        out["message"] = app.state.message
        app.state.ask("quit")  # the script is done

    script.when(72, lambda app: app.state.design_label.endswith("d.json"), loaded)


def fault(script: Script, out: dict) -> None:
    """A draw that raises, a GL error, then three failing frames in a row (window recreated)."""
    import moderngl

    def raise_once(app):
        drawing = app.drawing
        original = drawing.draw

        def broken(*a, **k):
            drawing.draw = original
            raise moderngl.Error("injected draw failure")

        drawing.draw = broken
        app._drawn_key = None  # force a redraw this frame

    def gl_error(app):
        app.ctx.screen.read(components=4)  # GL_INVALID_OPERATION on the default framebuffer

    def three_failures(app):
        original = App.update_pattern
        left = {"n": 3}

        def failing(self, fb):
            if left["n"] > 0:
                left["n"] -= 1
                raise moderngl.Error("injected context loss")
            return original(self, fb)

        App.update_pattern = failing

    script.at(3, raise_once, "before")
    script.at(6, gl_error, "before")
    script.at(9, three_failures, "before")


def pan(script: Script, out: dict) -> None:
    """Jump the camera many periods away on a periodic design and zoom out: the wallpaper
    must follow (the drawing stamps the periods the view reaches)."""
    from dataclasses import replace

    def far(app):
        out["window0"] = list(app.drawing.window)
        out["prepared0"] = id(app.drawing.prepared)
        cam = app.state.camera
        w = app.structure.packing.lattice
        dx, dy = 7.3 * w[0] + 5.1 * w[1]
        app.state.camera = replace(
            cam,
            center=(cam.center[0] + dx, cam.center[1] + dy),
            scale=cam.scale * 0.6,
            fitted=False,
        )

    def shot(app):
        out["window1"] = list(app.drawing.window)
        out["prepared1"] = id(app.drawing.prepared)
        out["center1"] = list(app.state.camera.center)
        app.pending_shot = "far.png"

    script.at(3, far, "before")
    script.at(6, shot, "before")


def edit(script: Script, out: dict) -> None:
    """Edit mode (E) on a square lattice: add, move and delete points, drop a rosette, mark a
    square gadget (and one where none fits), undo, tune a rosette, be refused a bowtie, delete
    with the Delete key and undo it, save (Ctrl+S). The session is a chain of phases: each
    starts once the last one's edit is built and on screen (builds take their time on a busy
    machine), then injects its input at frames counted from there."""
    import numpy as np

    from freeform.engine.complex import edits

    io = imgui.get_io
    ed = lambda app: app.editor  # noqa: E731
    plan: dict = {}

    def shown(app):
        e = ed(app)
        return e.history is not None and e.shown is e.record and not app.builder.busy

    def px(app, xy, drawing=True):  # a point of the drawing (else of the picture) → pixel
        w = ed(app).to_picture([xy])[0] if drawing else xy
        ((u, v),) = app.state.camera.view(app.win.framebuffer_size()).world_to_pixel([w]).tolist()
        return (float(u), float(v))

    def inside(app, u, v):  # right of the panel, inside the window
        w, h = app.win.framebuffer_size()
        return 380 < u < w - 20 and 20 < v < h - 20

    def free(app, xy):
        return inside(app, *px(app, xy))

    def free_c(app, xy):  # a circle centre (picture coordinates)
        return inside(app, *px(app, xy, drawing=False))

    def down(button=0):
        return ("at", lambda app: io().add_mouse_button_event(button, True))

    def up(button=0):
        return ("at", lambda app: io().add_mouse_button_event(button, False))

    def click(where, button=0, at=1):
        return [(at, ("move", where)), (at + 1, down(button)), (at + 2, up(button))]

    def key(k, ctrl=False, at=1):
        steps = []
        if ctrl:
            steps.append((at, ("at", lambda app: io().add_key_event(imgui.Key.mod_ctrl, True))))
        steps.append((at, ("at", lambda app: io().add_key_event(k, True))))
        steps.append((at + 1, ("at", lambda app: io().add_key_event(k, False))))
        if ctrl:
            off = ("at", lambda app: io().add_key_event(imgui.Key.mod_ctrl, False))
            steps.append((at + 1, off))
        return steps

    phases: list = []

    def phase(cond, fn=None, steps=()):
        phases.append((cond, fn, list(steps)))

    def run(i):
        def go(app):
            _, fn, steps = phases[i]
            if fn is not None:
                fn(app)
            f = app.frames_shown
            for off, (kind, act) in steps:
                if kind == "move":
                    script.move(f + off, act)
                else:
                    script.at(f + off, act, "before" if kind == "before" else "inject")
            if i + 1 < len(phases):
                last = max((off for off, _ in steps), default=0)
                script.when(f + last + 2, phases[i + 1][0], run(i + 1))

        return go

    # 1. E, then an empty spot of the picture: a click adds a point
    phase(lambda app: app.model is not None, steps=key(imgui.Key.e))

    def start(app):
        rec = ed(app).record
        out["editing"] = app.state.editing
        out["n0"] = rec.n
        depth = app.model.complex.topology.depth
        pts = rec.points
        cents = pts[edits.triangulate(rec)].mean(axis=1)
        plan["add_px"] = px(app, next(c for c in cents if free(app, c)))
        deep = [int(v) for v in np.argsort(-depth, kind="stable") if free(app, pts[v])]
        plan["move"], plan["delete"] = deep[0], deep[1]  # two interior points
        out["plan"] = dict(plan)

    phase(shown, start, click(lambda app: plan["add_px"]))

    # 2. the new circle is where the click was; drag another point by (+24, +12) pixels
    def added(app):
        pk = app.model.packing
        c = px(app, pk.centers[-1], drawing=False)
        out["n1"] = ed(app).record.n
        out["add_px_off"] = float(np.hypot(*np.subtract(c, plan["add_px"])))
        out["spacing_px"] = float(2 * np.median(pk.radii) * app.state.camera.scale)
        plan["p"] = px(app, ed(app).record.points[plan["move"]])
        out["move_from"] = ed(app).record.points[plan["move"]].tolist()

    def dragging(app):  # before the release: the point is under the cursor
        p = ed(app).record.points[plan["move"]]
        out["drag_px"] = [a - b for a, b in zip(px(app, p), plan["p"], strict=True)]

    def to(dx, dy):
        return ("move", lambda app: (plan["p"][0] + dx, plan["p"][1] + dy))

    drag = [(1, to(0, 0)), (2, down()), (3, to(8, 4)), (4, to(16, 8)), (5, to(24, 12))]
    drag += [(6, ("before", dragging)), (6, up())]
    phase(lambda app: shown(app) and ed(app).record.n == out["n0"] + 1, added, drag)

    # 3. right-click deletes a point
    def moved(app):
        out["move_to"] = ed(app).record.points[plan["move"]].tolist()
        out["undo_after_move"] = len(ed(app).history.done) - 1

    right = click(lambda app: px(app, ed(app).record.points[plan["delete"]]), button=1)
    phase(lambda app: shown(app) and ed(app).drag is None, moved, right)

    # 4. the keep tool drops a rosette
    def deleted(app):
        out["n2"] = ed(app).record.n
        out["n_vertices_shown"] = app.model.complex.n_vertices
        app.state.edit_tool = "keep"
        kept = np.flatnonzero(app.model.structure.kept)
        pk = app.model.packing
        plan["keep"] = next(int(v) for v in kept if free_c(app, pk.centers[v]))
        plan["keep_px"] = px(app, pk.centers[plan["keep"]], False)
        out["kept_before"] = bool(app.model.structure.kept[plan["keep"]])

    phase(lambda app: shown(app) and ed(app).record.n == out["n1"] - 1, deleted)
    phases[-1][2].extend(click(lambda app: plan["keep_px"]))

    # 5. the square tool: refused where none fits, marked where one does
    def dropped(app):
        out["kept_after"] = bool(app.model.structure.kept[plan["keep"]])
        out["keep_mask"] = bool(ed(app).record.keep[plan["keep"]])
        app.state.edit_tool = "square"
        rec = ed(app).record
        cx = edits.to_complex(rec)
        ok_sq = []
        for v in np.argsort(-cx.topology.depth, kind="stable"):
            try:
                edits.to_complex(edits.toggle_square(rec, int(v)))
                ok_sq.append(int(v))
            except Exception:  # noqa: BLE001 - looking for a vertex that takes a gadget
                pass
        plan["square"] = next(v for v in ok_sq if free(app, rec.points[v]))
        plan["bad_square"] = next(
            int(v) for v in range(rec.n) if v not in ok_sq and free(app, rec.points[v])
        )
        out["bad_square"] = plan["bad_square"]

    def refused(app):
        out["refused_message"] = app.state.message
        out["refused_error"] = app.state.message_error
        out["squares_after_refusal"] = ed(app).record.square.tolist()

    squares = click(lambda app: px(app, ed(app).record.points[plan["bad_square"]]))
    squares += [(5, ("before", refused))]
    squares += click(lambda app: px(app, ed(app).record.points[plan["square"]]), at=6)
    keep_done = lambda app: shown(app) and ed(app).record.keep is not None  # noqa: E731
    phase(keep_done, dropped, squares)

    # 6. Ctrl+Z takes the square back
    def marked(app):
        out["squares"] = ed(app).record.square.tolist()
        out["square_target"] = plan["square"]
        out["gadgets_shown"] = app.model.complex.gadgets.square.tolist()

    phase(lambda app: shown(app) and len(ed(app).record.square), marked, key(imgui.Key.z, True))

    # 7. the tune tool picks a rosette; the panel's commit tunes it
    def undone(app):
        out["squares_undone"] = ed(app).record.square.tolist()
        out["gadgets_undone"] = app.model.complex.gadgets.square.tolist()
        out["redo_steps"] = len(ed(app).history.undone)
        app.state.edit_path = "edited.json"
        app.state.edit_tool = "tune"
        kept = np.flatnonzero(app.model.structure.kept)
        pk = app.model.packing
        plan["tune"] = next(int(v) for v in kept[::-1] if free_c(app, pk.centers[v]))
        plan["tune_px"] = px(app, pk.centers[plan["tune"]], False)

    undo_done = lambda app: shown(app) and not len(ed(app).record.square)  # noqa: E731
    phase(undo_done, undone, click(lambda app: plan["tune_px"]))
    entry = {"tau": 0.95, "alpha": 0.6, "color": "#aa3322"}

    def picked(app):
        out["tune_selected"] = app.state.edit_selected
        out["tune_target"] = plan["tune"]
        app.state.ask("edit_tune", (app.state.edit_selected, entry))  # the panel's commit

    phase(lambda app: app.state.edit_selected == plan["tune"], picked)

    # 8. a bowtie where none fits is refused; Delete removes the point under the cursor
    def tuned(app):
        out["tuned_entry"] = ed(app).record.tuning.entry(plan["tune"])
        out["shown_tuning"] = app.model.complex.tuning.entry(plan["tune"])
        app.pending_shot = "editing.png"  # the overlay over the tuned design (for a look)
        app.state.edit_tool = "bowtie"  # no edge of this lattice takes one (degree-8 ends)
        rec = ed(app).record
        cx = edits.to_complex(rec)
        e = cx.topology.edges
        mid = rec.points[e].mean(axis=1)
        i = next(i for i in range(len(e)) if free(app, mid[i]) and cx.topology.depth[e[i]].min())
        plan["bowtie_px"] = px(app, mid[i])
        out["bowtie_edge"] = sorted(int(v) for v in e[i])
        out["undo_before_bowtie"] = len(ed(app).history.done)

    def bowtie_refused(app):
        out["bowtie_message"] = app.state.message
        out["undo_after_bowtie"] = len(ed(app).history.done)
        app.state.edit_tool = "points"
        plan["del_key"] = ed(app).record.n - 1
        out["n_before_delete_key"] = ed(app).record.n

    steps = click(lambda app: plan["bowtie_px"]) + [(5, ("before", bowtie_refused))]
    steps += [(6, ("move", lambda app: px(app, ed(app).record.points[plan["del_key"]])))]
    steps += key(imgui.Key.delete, at=7)
    phase(lambda app: shown(app) and ed(app).record.tuning is not None, tuned, steps)

    # 9. Ctrl+Z brings the point back; Ctrl+S saves
    def delete_key(app):
        out["n_after_delete_key"] = ed(app).record.n

    n_was = lambda app: out["n_before_delete_key"]  # noqa: E731
    phase(
        lambda app: shown(app) and ed(app).record.n == n_was(app) - 1,
        delete_key,
        key(imgui.Key.z, True),
    )

    def undone_delete(app):
        out["n_after_undo"] = ed(app).record.n

    phase(
        lambda app: shown(app) and ed(app).record.n == n_was(app),
        undone_delete,
        key(imgui.Key.s, True),
    )

    def saved(app):
        out["save_message"] = app.state.message
        d = app.model.design
        out["shown_kept"] = np.flatnonzero(d.kept).tolist()
        out["shown_segments"] = np.asarray(d.segments).tolist()
        out["frame_errors"] = app.errors_total
        app.state.ask("quit")

    phase(lambda app: "wrote" in app.state.message, saved)
    script.when(2, phases[0][0], run(0))


def edit_flag(script: Script, out: dict) -> None:
    """``view --edit``: editing from the first design on; a torus is refused."""

    def look(app):
        out["editing"] = app.state.editing
        out["history"] = None if app.editor.history is None else len(app.editor.history.done)
        out["message"] = app.state.message
        app.state.ask("quit")

    script.at(3, look, "before")


def progress(script: Script, out: dict) -> None:
    """Press N (next seed: a new build) and record, every frame, the indicator's state as the
    render thread copied it from the builder (``AppState.build_*``). The builder's listener
    is slowed (each engine report held 0.12 s) so that every stage lasts several frames."""
    import time

    io = imgui.get_io
    out["frames"] = []

    def slow(app):
        real = app.builder._heard

        def held(*report):
            real(*report)
            time.sleep(0.12)

        app.builder._heard = held

    def record(app):
        st = app.state
        out["frames"].append([st.build_running, st.build_stage, st.build_fraction])
        if len(out["frames"]) < 2000 and not (
            len(out["frames"]) > 5 and not st.build_running and not app.builder.busy
        ):
            script.at(app.frames_shown + 1, record)
        else:
            app.quit = True

    script.at(2, slow, "before")
    script.at(3, lambda app: io().add_key_event(imgui.Key.n, True))
    script.at(4, lambda app: io().add_key_event(imgui.Key.n, False))
    script.at(4, record)


def to_sphere(script: Script, out: dict) -> None:
    """Choose the ``sphere`` generator in the running viewer (what the panel's complex menu
    does) and record the design it lands, then take a screenshot of the globe."""
    from dataclasses import replace

    from freeform.viewer import globe

    def choose(app):
        out["before"] = globe.is_globe(app.design)
        app.state.source = replace(app.state.source, complex="sphere", points=80)
        app.state.ask("rebuild")

    def landed(app):
        out["after"] = globe.is_globe(app.design)
        out["rosettes"] = int(app.design.kept.sum()) if app.design is not None else 0
        app.state.ask("screenshot", "sphere.png")
        script.at(app.frames_shown + 3, lambda a: setattr(a, "quit", True), "before")

    script.when(3, lambda app: app.design is not None, choose)
    script.when(6, lambda app: app.design is not None and globe.is_globe(app.design), landed)


SCENARIOS = {
    "to_sphere": to_sphere,
    "ui": ui,
    "fault": fault,
    "pan": pan,
    "edit": edit,
    "edit_flag": edit_flag,
    "progress": progress,
}


def main(argv: list[str]) -> int:
    scenario, out_path, *view_args = argv
    a = build_parser().parse_args(["view", *view_args])
    app = app_from_args(a)
    script = Script()
    record: dict = {}
    SCENARIOS[scenario](script, record)
    app.hooks = script.hooks()

    status = app.run()
    record.update(
        status=status,
        frames_shown=app.frames_shown,
        errors_total=app.errors_total,
        recoveries=app.recoveries,
        shots=app.shots_written,
        tau_final=app.state.params.tau,
    )
    Path(out_path).write_text(json.dumps(record))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
