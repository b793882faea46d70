"""The live viewer's application: the frame loop, the design on screen, and recovery.

One :class:`App` owns the :class:`~freeform.viewer.window.Window` (glfw, the GL context, imgui),
everything drawn on it, the builder thread, the :class:`~freeform.engine.model.Model` of the
design on screen, and the one :class:`~freeform.viewer.state.AppState`. Its life:

1. the window opens (``window.py``), then the **init hook** ``init_gl`` makes the pattern
   textures;
2. frames (``frame``), each: poll events → apply the remote control's queued messages
   (``remote/``, ``--osc``) → take finished builds and background work (and, in an exhibition,
   run the schedule) → UI pass (input: ``input.py``; the pattern images as the
   background; the panel: ``panel.py``) → update and draw the pattern into its texture →
   present (clear, imgui's draw data) → swap → run the actions the UI asked for
   (``actions.py``) → answer the remote's requests for the state;
3. the **exit hook** ``exit_gl`` releases every GL object and the backends; the window closes.

The pattern is drawn into a texture and shown as the background of the UI pass, under every
panel (see ``drawing.py``). It is redrawn only when something on it changed: τ/θ (the fast path:
``Model.live``, coordinates only, and ``drawing.update``), the look, the camera, or the window
size. What a change of τ/θ calls for beyond coordinates (a bowtie barrel's X/PIC flip, auto τ
for a new start) is handed to the builder thread (``Model.wanted``) and taken back when done
(``Model.adopt``); the old structure and field keep drawing meanwhile.

Robustness (an exhibition runs for weeks): a frame that raises is logged and *recovered*: the GL
resources are released and made again; if that does not help, the window and its context are
recreated; a GL error reported after a frame counts as a failure too. Builds never run on this
thread, so a slow or failing build cannot freeze the picture. Memory is flat: every GL object of
a design is released when the design goes, per-structure values live in the structure (and go
with it), and the only other caches are bounded (one model in the builder, two textures).
"""

from __future__ import annotations

import logging
import time
from dataclasses import replace

import numpy as np
from imgui_bundle import imgui  # before glfw: it points pyglfw at the bundled libglfw

import glfw  # isort: skip

from freeform.engine.animation import sample
from freeform.engine.design.planar import Design, Structure
from freeform.engine.errors import FreeformError
from freeform.engine.memory import peak_mb, rss_mb
from freeform.engine.model import Model
from freeform.render.scene.records import premultiplied
from freeform.render.style.palettes import palette
from freeform.viewer import actions, globe, input, panel
from freeform.viewer import camera as cam
from freeform.viewer.builder import Builder, BuildRequest, BuildResult, RefreshResult
from freeform.viewer.drawing import PatternTexture, Picture, samples_for
from freeform.viewer.edit.editor import Editor
from freeform.viewer.exhibition import cover, screen
from freeform.viewer.exhibition.playlist import Item
from freeform.viewer.options import FrameError, Hooks, Options
from freeform.viewer.state import AppState
from freeform.viewer.window import Recovery, Window

log = logging.getLogger("freeform.viewer")


class App:
    """See the module docstring."""

    def __init__(
        self,
        state: AppState,
        options: Options | None = None,
        initial: BuildRequest | None = None,
        hooks: Hooks | None = None,
    ) -> None:
        self.state = state
        self.opt = options or Options()
        self.hooks = hooks or Hooks()
        self.initial = initial
        self.exhibition = self.opt.exhibition
        self.remote = self.opt.remote  # OSC remote control (viewer/remote/), or None
        state.exhibition = self.exhibition is not None
        self.builder = Builder()
        self.rng = np.random.default_rng(self.opt.rng_seed)

        self.win = Window(self.opt, on_drop=lambda path: state.ask("load", path))
        self.picture = Picture()  # the drawing of the design and the textures it goes into

        self.editor = Editor()  # edit mode (E): input → edits → builds (viewer/edit/editor.py)
        self.model: Model | None = None  # the design on screen and all it is built from
        self._sent = None  # the last background work handed to the builder
        self.fit_bounds: tuple[float, float, float, float] | None = None
        self.fit_least = 0.0  # the least fitted scale (camera.legible_scale)
        self.cover: cover.Coverage | None = None  # an exhibition's: the screen filled with it

        self.latest = 0  # number of the newest interactive build request
        self.frames_shown = 0
        self.frames_total = 0
        self.designs_shown = 0
        self.recovery = Recovery()
        self.exit_code = 0
        self.quit = False
        self.pending_shot: str | None = None
        self.shots_written: list[str] = []
        self.dragging = False  # a pan with the mouse is under way
        self._last_t = time.perf_counter()
        self._started = time.perf_counter()
        self._last_mem_log = time.perf_counter()
        self._was_animating = state.animate
        self._fit_ui = (state.show_ui, state.look.margin)
        self.last_timing: tuple[float | None, float | None, float] = (None, None, 0.0)

    # ----------------------------------------------------------------------------- life

    @property
    def window(self):  # The glfw window
        return self.win.handle

    @property
    def ctx(self):  # The window's moderngl context
        return self.win.ctx

    def run(self) -> int:
        """Open the window, run frames until asked to quit, close; returns the exit status."""
        try:
            self.open_window()
            self.init_gl()
            if self.remote is not None:
                self.remote.start()
            if self.initial is not None:
                self.request(self.initial)
            while True:
                if self.quit or glfw.window_should_close(self.window):
                    if self.opt.screenshot and not self.shots_written and self.structure:
                        self.pending_shot = self.opt.screenshot
                        self.frame_safe()  # one last frame, captured
                    break
                self.frame_safe()
                if self.opt.frames is not None and self.frames_shown >= self.opt.frames:
                    break
                self._check_start_timeout()
        finally:
            if self.frames_total:
                self.log_memory("exit")
            self.exit_gl()
            self.win.close()
            self.builder.close()
            if self.remote is not None:
                self.remote.close()
            glfw.terminate()
        return self.exit_code

    def _check_start_timeout(self) -> None:
        if self.opt.frames is None or self.frames_shown:
            return
        if time.perf_counter() - self._started > self.opt.start_timeout_s:
            log.error("no design could be shown within %g s; giving up", self.opt.start_timeout_s)
            self.exit_code, self.quit = 2, True

    def open_window(self) -> None:
        self.win.open(self.state.fullscreen)
        self.state.fullscreen = self.win.fullscreen
        self.apply_cursor()

    def init_gl(self) -> None:
        """The init hook: the window's context and imgui (``Window.init_gl``), the textures."""
        first = self.win.imgui_ctx is None
        scale = self.win.init_gl()
        if first:
            self.state.ui_scale = scale
        self.ensure_textures(self.win.framebuffer_size())

    @property
    def drawing(self):  # The drawing of the design on screen (None until the first frame shows it)
        return self.picture.drawing

    @property
    def textures(self) -> list[PatternTexture]:  # The pattern textures: [current, previous]
        return self.picture.textures

    @property
    def _drawn_key(self):
        return self.picture.key

    @_drawn_key.setter
    def _drawn_key(self, key) -> None:  # None: draw again (tests force a redraw this way)
        self.picture.key = key

    def release_gl_resources(self) -> None:
        """Release the design's drawing and the pattern textures (they are made again)."""
        self.picture.release(log)

    def redraw(self) -> None:
        """Evaluate, upload and draw again at the next frame (the model changed)."""
        self.picture.params = None

    def exit_gl(self) -> None:
        """The exit hook: release every GL object, stop imgui's backends."""
        if self.ctx is None:
            return
        self.release_gl_resources()
        self.win.shutdown_gl()

    def reopen_window(self) -> None:
        """Recover from a broken context: new window, new context, everything made again."""
        log.warning("recreating the window and its OpenGL context")
        self.exit_gl()
        self.win.reopen()
        self.apply_cursor()
        self.init_gl()

    def apply_cursor(self) -> None:
        """The cursor hides in an exhibition while the panel is hidden."""
        self.win.show_cursor(not (self.state.exhibition and not self.state.show_ui))

    def toggle_fullscreen(self) -> None:
        self.state.fullscreen = self.win.toggle_fullscreen()

    # ----------------------------------------------------------------------------- builds

    def request(self, req: BuildRequest) -> None:
        """Build in the background; the current design stays on screen meanwhile."""
        self.latest = self.builder.request(req)

    @property
    def structure(self) -> Structure | None:
        return None if self.model is None else self.model.structure

    @property
    def design(self) -> Design | None:
        """What is on screen (at ``state.live``)."""
        return None if self.model is None else self.model.design

    def take_results(self) -> None:
        for r in self.builder.poll():
            if isinstance(r, RefreshResult):
                self.take_refresh(r)
                continue
            if self.exhibition is not None and isinstance(r.request.tag, Item):
                self.exhibition.on_result(r, self.state.clock_s)
                continue
            if r.number != self.latest and not self.editor.shows(r):
                continue  # superseded (an edit's build shows while newer edits wait: a drag)
            if not r.ok:
                log.warning("build failed: %s", r.error)
                self.state.say(r.error or "build failed", error=True)
                if self.structure is None and self.opt.frames is not None:
                    self.exit_code, self.quit = 2, True  # a scripted run with nothing to show
                continue
            self.install(r)
            if not self.editor.installed(self, r):
                self.state.say(f"built {r.request.source.describe()} in {r.seconds:.2f} s")

    def take_refresh(self, r: RefreshResult) -> None:
        """Background work for the model on screen is done: the model takes it (or drops it,
        if it was for a structure no longer shown) and the next frame draws the result."""
        if not r.ok:
            log.warning("%s", r.error)
            self.state.say(r.error or "background update failed", error=True)
            return
        if self.model is not None and self.model.adopt(r.done, evaluate=False):
            self.redraw()  # this frame evaluates and uploads again (a new structure, or field)

    def ask_background_work(self) -> None:
        """Hand what the model's frame path could not do (an X/PIC flip, auto τ for a new
        start) to the builder; the old structure and field keep drawing meanwhile."""
        job = self.model.wanted()
        if job is not None and job is not self._sent:
            self.builder.refresh(job, self.state.look)  # the look: to warm the new drawing
        self._sent = job

    def install(self, r: BuildResult, fade: bool = False) -> None:
        """Show a built design: new structure, new drawing; the camera refits if it was fitted
        or the complex changed."""
        st = self.state
        self.designs_shown += 1
        new_complex = r.request.source != st.source or self.structure is None
        if r.request.file_params:
            st.params = r.params
        else:
            st.params = replace(st.params, layers=r.params.layers, solver=r.params.solver)
        st.source = r.request.source
        self.picture.drop_drawing()
        self.model, self._sent = r.model, None
        if r.params.tau_auto:
            self.builder.start_solver()  # so that the first re-optimisation does not wait
        self.fit_bounds = globe.fit_bounds(r.design, st.look)  # a globe's, or the plane's
        self.fit_least = cam.legible_scale(r.design, st.look)  # bands that read as bands
        self.cover = None
        if self.exhibition is not None:  # edge to edge, bands as wide as exhibition.screen says
            self.cover = cover.coverage(r.design, self.fit_bounds)
            self.fit_least = max(self.fit_least, screen.least_scale(r.design, st.look))
        if new_complex or st.camera.fitted:
            self.fit_camera()
        st.rosettes = int(r.structure.kept.sum())
        st.broken = int(r.design.broken_fillers)
        st.design_label = r.request.source.describe()
        if fade:
            self.picture.fade_in()  # the old picture becomes the one faded out
        else:
            self.picture.fading = False

    def fit_camera(self) -> None:
        if self.fit_bounds is None or self.window is None:
            return
        fb = self.win.framebuffer_size()
        left = 0.0
        if self.state.show_ui and self.win.imgui_ctx is not None:
            fb_scale = imgui.get_io().display_framebuffer_scale.x
            left = panel.PANEL_WIDTH * self.state.ui_scale * fb_scale
        margin = min(self.state.look.margin, 0.49)
        bounds = self.fit_bounds
        if self.cover is not None:  # the screen shows the largest rectangle of pattern it can
            zoomed = cam.fit(bounds, fb, margin, left).scale < self.fit_least
            inside = self.cover.rectangle((fb[0] - left) / max(fb[1], 1), zoomed)
            if inside is not None:
                bounds, margin = inside, 0.0
        self.state.camera = cam.fit(bounds, fb, margin, left, self.fit_least)
        self._fit_ui = (self.state.show_ui, self.state.look.margin)

    def schedule(self) -> None:
        """The exhibition's turn: request the next design, put a built one on the wall."""
        ex, st = self.exhibition, self.state
        now = st.clock_s
        item = ex.next_request(
            now, screen.made_for(self.win.framebuffer_size(), st.look, ex.screen)
        )
        if item is not None:
            self.builder.request(
                BuildRequest(item.source, st.params, file_params=item.file_params, tag=item)
            )
        if self.opt.dt is not None and ex.overdue(now):  # a scripted clock waits for the build:
            # then a run's designs depend on its frames alone, not on how busy the machine is
            self.builder.wait(timeout=60.0)
            self.take_results()
        due = ex.due(now)
        if due is not None:
            self.install(due, fade=True)
        left = max(ex.shown_at + ex.interval_s - now, 0.0) if ex.current else 0.0
        st.playlist_lines = (
            f"showing {ex.current.describe() if ex.current else '-'}",
            f"#{ex.shown} shown, {ex.skipped} skipped; next in {left:.0f} s"
            + (" (building)" if ex.waiting else " (ready)" if ex.ready else ""),
        )

    # ----------------------------------------------------------------------------- frames

    def frame_safe(self) -> None:
        """One frame; a failure is logged and recovered (``window.Recovery``)."""
        try:
            self.frame()
            self.recovery.ok()
        except KeyboardInterrupt:
            raise
        except Exception as e:  # noqa: BLE001 - the frame must go on
            give_up = self.recovery.failed(
                e, self.ctx, self.release_gl_resources, self.reopen_window, self.exhibition is None
            )
            if give_up:
                self.exit_code, self.quit = 1, True

    @property
    def errors_total(self) -> int:
        return self.recovery.total

    @property
    def recoveries(self) -> int:
        return self.recovery.reopened

    def animated(self) -> tuple[str, ...]:
        """The parameters moving now (animation on, or an exhibition, and the motion enabled)."""
        st = self.state
        if not (st.animate or st.exhibition):
            return ()
        return tuple(n for n in ("tau", "theta_deg") if getattr(st.animation, n).enabled)

    def live_params(self):
        """The parameters on screen now: the chosen ones, with the moving ones sampled."""
        st = self.state
        if not self.animated():
            return st.params
        return sample(st.animation, st.source.seed, st.motion_s, st.params)

    def frame(self) -> None:
        """One frame: the clock, the builder's results and the exhibition's turn, the UI pass,
        the pattern brought up to date, the picture presented, then the actions the UI asked
        for."""
        t0 = time.perf_counter()
        glfw.poll_events()
        fb = self.win.framebuffer_size()
        if fb[0] <= 0 or fb[1] <= 0:  # minimised: nothing to draw
            glfw.wait_events_timeout(0.1)
            return
        self.advance_clock(t0)
        self.before_ui(fb)
        self.ui_pass(fb)
        capture = self.capture_path()
        update_s, draw_s = self.update_pattern(fb)
        self.present(fb, capture)
        t2 = time.perf_counter()
        self.last_timing = (update_s, draw_s, t2 - t0)
        self.count_frame(t2 - t0, update_s, draw_s)
        self.after_frame(t0)

    def advance_clock(self, t0: float) -> None:
        """The animation clock: a fixed step (scripted runs) or the real time since the last
        frame, counted only while something moves and from the first design on (then the same
        frames come on every machine)."""
        st = self.state
        dt = self.opt.dt if self.opt.dt is not None else min(t0 - self._last_t, 0.25)
        self._last_t = t0
        animating = bool(self.animated())
        if self._was_animating and not animating:
            st.params = st.live  # stopping the motion keeps what is on screen
        self._was_animating = animating
        if animating and not st.paused and self.structure is not None:
            st.clock_s += dt
            st.motion_s += dt * st.speed  # the sweeps' own clock (equal at speed 1)

    def before_ui(self, fb: tuple[int, int]) -> None:
        """The remote control's messages, new designs from the builder, the exhibition's turn,
        textures of the window's size, the camera fitted again if the panel or the margin
        changed, the builder's progress."""
        st = self.state
        if self.remote is not None:
            self.remote.apply(self)  # what the OSC thread queued, applied on this thread
        self.take_results()
        if self.exhibition is not None:
            self.schedule()
        self.ensure_textures(fb)
        if st.camera.fitted and (st.show_ui, st.look.margin) != self._fit_ui:
            self.fit_camera()  # the panel came or went, or the margin changed: fit again
        if self.hooks.before_frame is not None:
            self.hooks.before_frame(self)
        p = self.builder.progress
        st.build_running, st.build_stage, st.build_fraction = p.running, p.stage, p.fraction
        st.build_elapsed, st.build_label = p.elapsed, p.label

    def ui_pass(self, fb: tuple[int, int]) -> None:
        """Input, the pattern as the background, the panel and overlays. imgui.render() only
        builds draw lists (no GL), so a GL failure later never leaves imgui mid-frame."""
        st = self.state
        imgui.backends.opengl3_new_frame()
        imgui.backends.glfw_new_frame()
        if self.hooks.inject_input is not None:
            self.hooks.inject_input(self)
        imgui.new_frame()
        try:
            input.handle_input(self, fb)
            st.live = self.live_params()
            self.background_images()
            self.editor.overlay(self, fb)  # edit mode: the points over the picture
            if st.show_ui:
                panel.control_panel(st, self.animated())
            if st.show_ui or self.exhibition is None:
                panel.progress_overlay(st)
            panel.help_overlay(st)
        finally:
            imgui.render()

    def capture_path(self) -> str | None:
        """Where this frame is written: a screenshot asked for, or a scripted run's last frame."""
        last = self.opt.frames is not None and self.frames_shown + 1 >= self.opt.frames
        if self.pending_shot is not None:
            capture, self.pending_shot = self.pending_shot, None
            return capture
        if self.opt.screenshot and last and self.structure is not None:
            return self.opt.screenshot
        return None

    def present(self, fb: tuple[int, int], capture: str | None) -> None:
        """The background, the UI's draw lists, a GL error check, the screenshot, the swap."""
        self.ctx.screen.use()
        self.ctx.clear(*self.background_rgba(), viewport=(0, 0, fb[0], fb[1]))
        imgui.backends.opengl3_render_draw_data(imgui.get_draw_data())
        err = self.ctx.error
        if err != "GL_NO_ERROR":
            raise FrameError(f"OpenGL error after the frame: {err}")
        if capture is not None:
            self.write_screenshot(capture, fb)
        glfw.swap_buffers(self.window)

    def count_frame(self, frame_s: float, update_s: float | None, draw_s: float | None) -> None:
        """The frame counters and the rolling timings the panel and the benchmark read."""
        st = self.state
        if self.structure is not None and self.textures and self.textures[0].valid:
            self.frames_shown += 1
        self.frames_total += 1
        st.stats.frames = self.frames_total
        st.stats.frame.append(frame_s)
        if update_s is not None:
            st.stats.update.append(update_s)
        if draw_s is not None:
            st.stats.draw.append(draw_s)

    def after_frame(self, t0: float) -> None:
        """The actions the UI asked for, the after-frame hook, the memory log, and a pause
        without vsync (a virtual display, --no-vsync), where the loop would spin a core."""
        actions.run_actions(self)
        if self.remote is not None:
            self.remote.reply(self)  # /state: what this frame showed
        if self.hooks.after_frame is not None:
            self.hooks.after_frame(self)
        if time.perf_counter() - self._last_mem_log >= self.opt.memory_log_s:
            self.log_memory("running")
        if self.opt.frames is None and self.opt.max_fps > 0:
            rest = 1.0 / self.opt.max_fps - (time.perf_counter() - t0)
            if rest > 0:
                time.sleep(rest)

    def log_memory(self, when: str) -> None:
        self._last_mem_log = time.perf_counter()
        shown = self.designs_shown
        designs = f"{shown} design{'' if shown == 1 else 's'} shown"
        fmt = "memory (%s): %d frames, %s, rss %.1f MiB, peak %.1f MiB"
        log.info(fmt, when, self.frames_total, designs, rss_mb(), peak_mb())

    def background_rgba(self) -> tuple[float, float, float, float]:
        look = self.state.look
        color = look.background or palette(look.palette).background
        return premultiplied(color)

    def ensure_textures(self, fb: tuple[int, int]) -> None:
        """Two pattern textures of the framebuffer's size and the look's multisampling (made
        again after a resize or a change of style; a fitted camera fits the new size)."""
        samples = globe.samples_for(self.state.look, self.opt.samples, self, samples_for)
        if self.picture.ensure_textures(self.ctx, fb, samples) and self.state.camera.fitted:
            self.fit_camera()

    def background_images(self) -> None:
        """The pattern under every window: the current picture, faded in over the old one."""
        if self.structure is None:
            return
        alpha = self.exhibition.fade(self.state.clock_s) if self.exhibition else 1.0
        self.picture.show(alpha)

    def update_pattern(self, fb: tuple[int, int]) -> tuple[float | None, float | None]:
        """Bring the current texture up to date; returns (update s, draw s) where work was done."""
        if self.model is None:
            return None, None
        st = self.state
        return self.picture.update(
            self.ctx,
            self.model,
            st.look,
            st.live,
            st.camera,
            fb,
            finish=self.opt.finish_draw,
            after_live=self.ask_background_work,
        )

    def write_screenshot(self, path: str, fb: tuple[int, int]) -> None:
        from freeform.render.png import write_png

        try:
            write_png(path, self.win.read(fb)[..., :3])
        except (OSError, FreeformError) as e:  # a folder gone or full since it was asked for
            log.error("screenshot %s: %s", path, e)
            self.state.say(f"screenshot {path}: {e}", error=True)
            return
        self.shots_written.append(path)
        self.state.say(f"wrote {path}")
        log.info("wrote %s", path)
