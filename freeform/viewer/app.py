"""The live viewer: a glfw window, a moderngl context, an imgui panel, and the frame loop.

One :class:`App` owns the window, the GL context and everything made on it, the worker thread
that builds designs, and the one :class:`~freeform.viewer.state.AppState`. Its life:

1. ``open_window`` (glfw, OpenGL 3.3 core, vsync, HiDPI-aware), then the **init hook**
   ``init_gl``: wrap the context (``render.context.window_context``, the one place contexts are
   made), start imgui's glfw and OpenGL3 backends;
2. frames (``frame``), each: poll events → take finished builds (and, in an exhibition, run the
   schedule) → UI pass (input, the pattern images as the background, the panel) → update and
   draw the pattern into its texture → present (clear, imgui's draw data) → swap → run the
   actions the UI asked for;
3. the **exit hook** ``exit_gl`` releases every GL object and the backends; the window closes.

The pattern is drawn into a texture and shown as the background of the UI pass, under every
panel (see ``drawing.py``). It is redrawn only when something on it changed: τ/θ (the fast path:
``engine.design.evaluate`` and ``drawing.update``, never a rebuild), the look, the camera, or the
window size.

Robustness (an exhibition runs for weeks): a frame that raises is logged and *recovered*: the GL
resources are released and made again; if that does not help, the window and its context are
recreated; a GL error reported after a frame counts as a failure too. Builds never run on this
thread, so a slow or failing build cannot freeze the picture. Memory is flat: every GL object of
a design is released when the design goes, and the only caches are bounded (one packing in the
builder, two textures).
"""

from __future__ import annotations

import ctypes
import logging
import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, fields, replace
from datetime import datetime
from pathlib import Path

import numpy as np
from imgui_bundle import imgui  # before glfw: it points pyglfw at the bundled libglfw

import glfw  # isort: skip

from freeform.draw import drawing_bounds
from freeform.engine.design import Design, Structure
from freeform.engine.model import Model
from freeform.engine.errors import FreeformError
from freeform.engine.params import Params
from freeform.render.context import window_context
from freeform.render.errors import RenderError
from freeform.render.palettes import PALETTES
from freeform.render.scene import premultiplied
from freeform.sources import GENERATORS, Source
from freeform.viewer import camera as cam
from freeform.viewer import panel
from freeform.viewer.animation import sample
from freeform.viewer.builder import Builder, BuildRequest, BuildResult, RefreshResult
from freeform.viewer.drawing import (
    DRAWING,
    PatternTexture,
    forget_structure_caches,
    samples_for,
)
from freeform.viewer.exhibition import Exhibition
from freeform.viewer.keys import SHORTCUTS, TAU_STEP, THETA_STEP_DEG
from freeform.viewer.playlist import Item
from freeform.viewer.state import AppState

log = logging.getLogger("freeform.viewer")

#: consecutive failed frames before the window and its context are made again
REOPEN_AFTER = 3
#: consecutive failed frames after which an interactive (not exhibition) run gives up
GIVE_UP_AFTER = 30


class FrameError(RenderError):
    """OpenGL reported an error after a frame (the message names it)."""


@dataclass
class Options:
    """How the window runs (the command line's view options)."""

    size: tuple[int, int] = (1280, 720)
    fullscreen: bool = False
    monitor: int = 0
    vsync: bool = True
    frames: int | None = None  # quit after this many frames showing a design
    screenshot: str | None = None  # write the last frame here
    dt: float | None = None  # fixed clock step per frame (scripted runs); None: real time
    title: str = "freeform"
    exhibition: Exhibition | None = None
    memory_log_s: float = 600.0  # log the memory in use this often (seconds of real time)
    start_timeout_s: float = 600.0  # scripted runs: give up if no design is shown by then
    rng_seed: int | None = None  # for the "new random seed" key (None: from the OS)
    finish_draw: bool = False  # wait for the GPU after drawing (honest draw times: bench)
    samples: int | None = None  # MSAA of the pattern (None: as the headless renderer does)
    max_fps: float = 60.0  # cap where vsync does not hold the loop back (not in scripted runs)


@dataclass
class Hooks:
    """Calls around every frame, for tests and tools (input injection, fault injection)."""

    before_frame: Callable[[App], None] | None = None
    #: between the backends' new frame and imgui's: where injected input events must go (the
    #: glfw backend queues the real cursor position in its new frame; later events win)
    inject_input: Callable[[App], None] | None = None
    after_frame: Callable[[App], None] | None = None


def rss_mb() -> float:
    """Resident memory of this process in MiB (Linux /proc; else the peak from getrusage)."""
    try:
        with open("/proc/self/statm") as fh:
            return int(fh.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20
    except (OSError, ValueError, IndexError):
        import resource

        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def _ui_font() -> Path | None:
    """A TrueType font with Greek letters: Droid Sans, shipped with imgui-bundle."""
    import imgui_bundle

    path = Path(imgui_bundle.__file__).parent / "assets" / "fonts" / "DroidSans.ttf"
    return path if path.is_file() else None


def _peak_mb() -> float:
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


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
        state.exhibition = self.exhibition is not None
        self.builder = Builder()
        self.rng = np.random.default_rng(self.opt.rng_seed)

        self.window = None
        self.ctx = None
        self.imgui_ctx = None
        self.textures: list[PatternTexture] = []  # [current, previous]
        self.fading = False

        self.model: Model | None = None  # the design on screen and all it is built from
        self._sent = None  # the last background work handed to the builder
        self.drawing = None
        self._drawing_look = None
        self._drawn_params = None
        self._drawn_key = None  # (camera, size) of the picture in the current texture
        self.fit_bounds: tuple[float, float, float, float] | None = None

        self.latest = 0  # number of the newest interactive build request
        self.frames_shown = 0
        self.frames_total = 0
        self.designs_shown = 0
        self.errors_in_row = 0
        self.errors_total = 0
        self.recoveries = 0
        self.exit_code = 0
        self.quit = False
        self.pending_shot: str | None = None
        self.shots_written: list[str] = []
        self._dragging = False
        self._last_t = time.perf_counter()
        self._started = time.perf_counter()
        self._last_mem_log = time.perf_counter()
        self._was_animating = state.animate
        self._windowed_rect: tuple[int, int, int, int] | None = None
        self._glfw_errors = 0
        self._glfw_last = ""
        self._fit_ui = (state.show_ui, state.look.margin)
        self._samples = -1
        self.last_timing: tuple[float | None, float | None, float] = (None, None, 0.0)

    # ----------------------------------------------------------------------------- life

    def run(self) -> int:
        """Open the window, run frames until asked to quit, close; returns the exit status."""
        try:
            self.open_window()
            self.init_gl()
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
            self.close_window()
            self.builder.close()
            glfw.terminate()
        return self.exit_code

    def _check_start_timeout(self) -> None:
        if self.opt.frames is None or self.frames_shown:
            return
        if time.perf_counter() - self._started > self.opt.start_timeout_s:
            log.error("no design could be shown within %g s; giving up", self.opt.start_timeout_s)
            self.exit_code, self.quit = 2, True

    def _glfw_error(self, code: int, text: bytes | str) -> None:
        msg = text.decode(errors="replace") if isinstance(text, bytes) else text
        self._glfw_last = msg.strip()
        if self.window is None:
            return  # before a window exists the error is part of open_window's message
        self._glfw_errors += 1
        if self._glfw_errors <= 20 or self._glfw_errors % 1000 == 0:
            log.warning("glfw error %#x: %s", code, msg)

    def open_window(self) -> None:
        """The window and its current OpenGL 3.3 core context (vsync on unless disabled)."""
        glfw.set_error_callback(self._glfw_error)
        if not glfw.init():
            raise RenderError(
                f"cannot open a window: {self._glfw_last or 'glfw could not start'} (DISPLAY="
                f"{os.environ.get('DISPLAY') or 'unset'}); on a machine without a screen run "
                "under xvfb-run -a -s '-screen 0 1280x720x24'"
            )
        glfw.default_window_hints()
        glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
        glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
        glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
        glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, True)
        glfw.window_hint(glfw.SCALE_TO_MONITOR, True)
        glfw.window_hint(glfw.DOUBLEBUFFER, True)
        monitor = self.monitor() if self.state.fullscreen else None
        w, h = self.opt.size
        if monitor is not None:
            mode = glfw.get_video_mode(monitor)
            w, h = mode.size.width, mode.size.height
            glfw.window_hint(glfw.REFRESH_RATE, mode.refresh_rate)
        window = glfw.create_window(w, h, self.opt.title, monitor, None)
        if not window:
            raise RenderError(
                "cannot open a window with an OpenGL 3.3 core context "
                f"({self._glfw_last or 'glfw gave no reason'}); on a machine without a screen "
                "run under xvfb-run"
            )
        self.window = window
        glfw.make_context_current(window)
        glfw.swap_interval(1 if self.opt.vsync else 0)
        glfw.set_drop_callback(window, self._on_drop)
        self._apply_cursor()

    def monitor(self):
        """The monitor chosen with ``--monitor`` (the primary one if that does not exist)."""
        monitors = glfw.get_monitors() or []
        if not monitors:
            log.warning("no monitor reported; staying in a window")
            return None
        k = self.opt.monitor
        if not 0 <= k < len(monitors):
            log.warning("no monitor %d (have %d); using the primary one", k, len(monitors))
            k = 0
        return monitors[k]

    def init_gl(self) -> None:
        """The init hook: wrap the window's context, start imgui's backends."""
        self.ctx = window_context()
        if self.imgui_ctx is None:
            self.imgui_ctx = imgui.create_context()
            io = imgui.get_io()
            io.set_ini_filename(None)  # nothing written next to the user's files
            io.config_error_recovery = True
            io.config_error_recovery_enable_assert = False
            imgui.style_colors_dark()
            scale = self.ui_scale()
            self.state.ui_scale = scale
            if abs(scale - 1.0) > 0.01:
                imgui.get_style().scale_all_sizes(scale)
                imgui.get_style().font_scale_dpi = scale
            font = _ui_font()
            if font is not None:  # the default font has no Greek (τ, θ) or ° ×
                io.fonts.add_font_from_file_ttf(str(font), 15.0)
        address = ctypes.cast(self.window, ctypes.c_void_p).value
        imgui.backends.glfw_init_for_opengl(address, True)
        imgui.backends.opengl3_init("#version 330 core")
        self.ensure_textures(tuple(glfw.get_framebuffer_size(self.window)))
        log.info(
            "window %dx%d, framebuffer %dx%d, %s",
            *glfw.get_window_size(self.window),
            *glfw.get_framebuffer_size(self.window),
            self.ctx.info["GL_RENDERER"],
        )

    def ui_scale(self) -> float:
        """How much larger the UI is drawn than at 96 dpi, in imgui's units (points).

        The monitor's content scale, less what the framebuffer scale already does: on macOS a
        2× screen has window points of 2 pixels (the UI needs no scaling in points); on X11 and
        Windows window units are pixels, so the UI itself must be twice as large.
        """
        content = max(glfw.get_window_content_scale(self.window))
        win_w = max(glfw.get_window_size(self.window)[0], 1)
        fb_scale = glfw.get_framebuffer_size(self.window)[0] / win_w
        return min(max(content / max(fb_scale, 1e-3), 0.5), 4.0)

    def release_gl_resources(self) -> None:
        """Release the design's drawing and the pattern textures (they are made again)."""
        for obj in (self.drawing, *self.textures):
            if obj is not None:
                try:
                    obj.release()
                except Exception as e:  # noqa: BLE001 - a broken context may refuse
                    log.debug("release failed: %s", e)
        self._forget_drawing()
        self.textures, self.fading = [], False

    def _forget_drawing(self) -> None:
        self.drawing, self._drawing_look, self._drawn_params, self._drawn_key = (None,) * 4

    def exit_gl(self) -> None:
        """The exit hook: release every GL object, stop imgui's backends."""
        if self.ctx is None:
            return
        self.release_gl_resources()
        try:
            imgui.backends.opengl3_shutdown()
            imgui.backends.glfw_shutdown()
        except Exception as e:  # noqa: BLE001
            log.debug("imgui backend shutdown: %s", e)
        self.ctx = None

    def close_window(self) -> None:
        if self.window is not None:
            glfw.destroy_window(self.window)
            self.window = None
        if self.imgui_ctx is not None:
            imgui.destroy_context(self.imgui_ctx)
            self.imgui_ctx = None

    def reopen_window(self) -> None:
        """Recover from a broken context: new window, new context, everything made again."""
        log.warning("recreating the window and its OpenGL context")
        self.recoveries += 1
        self.exit_gl()
        if self.window is not None:
            glfw.destroy_window(self.window)
            self.window = None
        self.open_window()
        self.init_gl()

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
            if r.number != self.latest:
                continue  # superseded by a newer request
            if not r.ok:
                log.warning("build failed: %s", r.error)
                self.state.say(r.error or "build failed", error=True)
                if self.structure is None and self.opt.frames is not None:
                    self.exit_code, self.quit = 2, True  # a scripted run with nothing to show
                continue
            self.install(r)
            self.state.say(f"built {r.request.source.describe()} in {r.seconds:.2f} s")

    def take_refresh(self, r: RefreshResult) -> None:
        """Background work for the model on screen is done: the model takes it (or drops it,
        if it was for a structure no longer shown) and the next frame draws the result."""
        if not r.ok:
            log.warning("%s", r.error)
            self.state.say(r.error or "background update failed", error=True)
            return
        if self.model is not None and self.model.adopt(r.done):
            self._drawn_params = None  # evaluate and upload again (a new structure, or field)

    def ask_background_work(self) -> None:
        """Hand what the model's frame path could not do (an X/PIC flip, auto τ for a new
        start) to the builder; the old structure and field keep drawing meanwhile."""
        job = self.model.wanted()
        if job is not None and job is not self._sent:
            self.builder.refresh(job)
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
        if self.drawing is not None:
            self.drawing.release()
        self._forget_drawing()
        self.model, self._sent = r.model, None
        forget_structure_caches()
        self.fit_bounds = drawing_bounds(r.design, st.look)
        if new_complex or st.camera.fitted:
            self.fit_camera()
        st.rosettes = int(r.structure.kept.sum())
        st.broken = int(r.design.broken_fillers)
        st.design_label = r.request.source.describe()
        if fade and len(self.textures) == 2 and self.textures[0].valid:
            self.textures.reverse()  # the old picture becomes the one faded out
            self.fading = True
        else:
            self.fading = False

    def fit_camera(self) -> None:
        if self.fit_bounds is None or self.window is None:
            return
        fb = glfw.get_framebuffer_size(self.window)
        left = 0.0
        if self.state.show_ui and self.imgui_ctx is not None:
            fb_scale = imgui.get_io().display_framebuffer_scale.x
            left = panel.PANEL_WIDTH * self.state.ui_scale * fb_scale
        self.state.camera = cam.fit(self.fit_bounds, fb, min(self.state.look.margin, 0.49), left)
        self._fit_ui = (self.state.show_ui, self.state.look.margin)

    def schedule(self) -> None:
        """The exhibition's turn: request the next design, put a built one on the wall."""
        ex, st = self.exhibition, self.state
        now = st.clock_s
        item = ex.next_request(now)
        if item is not None:
            self.builder.request(
                BuildRequest(item.source, st.params, file_params=item.file_params, tag=item)
            )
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
        """One frame; a failure is logged and recovered (see the module docstring)."""
        try:
            self.frame()
            self.errors_in_row = 0
        except KeyboardInterrupt:
            raise
        except Exception as e:  # noqa: BLE001 - the frame must go on
            self.errors_in_row += 1
            self.errors_total += 1
            if self.errors_total <= 10 or self.errors_total % 1000 == 0:
                log.error(
                    "frame failed (%s: %s); recovering",
                    type(e).__name__,
                    e,
                    exc_info=self.errors_total <= 2,
                )
            self.recover()

    def recover(self) -> None:
        if self.ctx is not None:
            try:
                _ = self.ctx.error  # clear a pending error flag
            except Exception:  # noqa: BLE001
                pass
        try:
            if self.errors_in_row < REOPEN_AFTER:
                self.release_gl_resources()
            elif self.errors_in_row % REOPEN_AFTER == 0:
                self.reopen_window()
            else:
                self.release_gl_resources()
        except Exception as e:  # noqa: BLE001
            log.error("recovery failed: %s", e)
            time.sleep(0.5)  # no busy loop while the display is gone
        if self.errors_in_row >= GIVE_UP_AFTER:
            if self.exhibition is None:
                log.error("%d frames in a row failed; giving up", self.errors_in_row)
                self.exit_code, self.quit = 1, True
            else:
                time.sleep(1.0)  # an exhibition keeps trying, once a second

    def _animated(self) -> tuple[str, ...]:
        st = self.state
        if not (st.animate or st.exhibition):
            return ()
        return tuple(n for n in ("tau", "theta_deg") if getattr(st.animation, n).enabled)

    def live_params(self):
        """The parameters on screen now: the chosen ones, with the moving ones sampled."""
        st = self.state
        if not self._animated():
            return st.params
        return sample(st.animation, st.source.seed, st.clock_s, st.params)

    def frame(self) -> None:
        st = self.state
        t0 = time.perf_counter()
        glfw.poll_events()
        fb = tuple(glfw.get_framebuffer_size(self.window))
        if fb[0] <= 0 or fb[1] <= 0:  # minimised: nothing to draw
            glfw.wait_events_timeout(0.1)
            return
        dt = self.opt.dt if self.opt.dt is not None else min(t0 - self._last_t, 0.25)
        self._last_t = t0
        animating = bool(self._animated())
        if self._was_animating and not animating:
            st.params = st.live  # stopping the motion keeps what is on screen
        self._was_animating = animating
        if animating and not st.paused and self.structure is not None:
            st.clock_s += dt  # from the first design on: the same frames on every machine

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

        # UI pass: input, the pattern as the background, the panel. imgui.render() only builds
        # draw lists (no GL), so a GL failure below never leaves imgui mid-frame.
        imgui.backends.opengl3_new_frame()
        imgui.backends.glfw_new_frame()
        if self.hooks.inject_input is not None:
            self.hooks.inject_input(self)
        imgui.new_frame()
        capture = None
        try:
            self.handle_input(fb)
            st.live = self.live_params()
            self.background_images()
            if st.show_ui:
                panel.control_panel(st, self._animated())
            if st.show_ui or self.exhibition is None:
                panel.progress_overlay(st)
            panel.help_overlay(st)
        finally:
            imgui.render()
        last = self.opt.frames is not None and self.frames_shown + 1 >= self.opt.frames
        if self.pending_shot is not None:
            capture, self.pending_shot = self.pending_shot, None
        elif self.opt.screenshot and last and self.structure is not None:
            capture = self.opt.screenshot

        update_s, draw_s = self.update_pattern(fb)

        # present
        self.ctx.screen.use()
        self.ctx.clear(*self.background_rgba(), viewport=(0, 0, fb[0], fb[1]))
        imgui.backends.opengl3_render_draw_data(imgui.get_draw_data())
        err = self.ctx.error
        if err != "GL_NO_ERROR":
            raise FrameError(f"OpenGL error after the frame: {err}")
        if capture is not None:
            self.write_screenshot(capture, fb)
        glfw.swap_buffers(self.window)
        t2 = time.perf_counter()
        self.last_timing = (update_s, draw_s, t2 - t0)

        if self.structure is not None and self.textures and self.textures[0].valid:
            self.frames_shown += 1
        self.frames_total += 1
        st.stats.frames = self.frames_total
        st.stats.frame.append(t2 - t0)
        if update_s is not None:
            st.stats.update.append(update_s)
        if draw_s is not None:
            st.stats.draw.append(draw_s)
        self.run_actions()
        if self.hooks.after_frame is not None:
            self.hooks.after_frame(self)
        if time.perf_counter() - self._last_mem_log >= self.opt.memory_log_s:
            self.log_memory("running")
        if self.opt.frames is None and self.opt.max_fps > 0:
            # without vsync (a virtual display, --no-vsync) the loop would spin a core
            rest = 1.0 / self.opt.max_fps - (time.perf_counter() - t0)
            if rest > 0:
                time.sleep(rest)

    def log_memory(self, when: str) -> None:
        self._last_mem_log = time.perf_counter()
        shown = self.designs_shown
        log.info(
            "memory (%s): %d frames, %d designs shown, rss %.1f MiB, peak %.1f MiB",
            when,
            self.frames_total,
            shown,
            rss_mb(),
            _peak_mb(),
        )

    def background_rgba(self) -> tuple[float, float, float, float]:
        look = self.state.look
        color = look.background or PALETTES[look.palette].background
        return premultiplied(color)

    def ensure_textures(self, fb: tuple[int, int]) -> None:
        """Two pattern textures of the framebuffer's size and the look's multisampling (made
        again after a resize or a change of style)."""
        samples = samples_for(self.state.look, self.opt.samples)
        if self.textures and self.textures[0].size == fb and self._samples == samples:
            return
        for t in self.textures:
            t.release()
        self._samples = samples
        self.textures = [
            PatternTexture(self.ctx, fb, samples),
            PatternTexture(self.ctx, fb, samples),
        ]
        self.fading = False
        self._drawn_key = None
        if self.state.camera.fitted:
            self.fit_camera()

    def background_images(self) -> None:
        """The pattern under every window: the current picture, faded in over the old one."""
        if not self.textures or self.structure is None:
            return
        io = imgui.get_io()
        dl = imgui.get_background_draw_list()
        size = (io.display_size.x, io.display_size.y)
        cur, old = self.textures
        alpha = self.exhibition.fade(self.state.clock_s) if self.exhibition else 1.0
        if self.fading and alpha < 1.0 and old.valid:
            dl.add_image(imgui.ImTextureRef(old.glo), (0, 0), size, (0, 1), (1, 0))
            a = max(0, min(255, round(alpha * 255)))
            dl.add_image(
                imgui.ImTextureRef(cur.glo),
                (0, 0),
                size,
                (0, 1),
                (1, 0),
                imgui.IM_COL32(255, 255, 255, a),
            )
        else:
            self.fading = False
            dl.add_image(imgui.ImTextureRef(cur.glo), (0, 0), size, (0, 1), (1, 0))

    def update_pattern(self, fb: tuple[int, int]) -> tuple[float | None, float | None]:
        """Bring the current texture up to date; returns (update s, draw s) where work was done."""
        if self.structure is None:
            return None, None
        st = self.state
        stale = self.drawing is not None and self.drawing.structure is not self.structure
        if self.drawing is None or self._drawing_look != st.look or stale:
            # a new look, or a new structure (a bowtie barrel's X/PIC flip, built in the
            # background and adopted by the model): the drawing's static buffers are remade
            if self.drawing is not None:
                self.drawing.release()
                self.drawing = None
            self.drawing = DRAWING(self.ctx, self.structure, st.look)
            self._drawing_look, self._drawn_params, self._drawn_key = st.look, None, None
        update_s = draw_s = None
        live = st.live
        if live != self._drawn_params:
            t = time.perf_counter()
            # coordinates only: whatever more these parameters call for goes to the builder
            design = self.model.live(live)
            self.ask_background_work()
            self.drawing.update(design)
            self._drawn_params, self._drawn_key = live, None
            update_s = time.perf_counter() - t
        key = (st.camera, fb)
        cur = self.textures[0]
        if key != self._drawn_key or not cur.valid:
            t = time.perf_counter()
            if self.design is not None and self.design.periodic:
                self._cover(st.camera.view(fb))
            self.drawing.draw(st.camera.view(fb), cur.target)
            cur.resolve()
            if self.opt.finish_draw:
                self.ctx.finish()
            cur.valid = True
            self._drawn_key = key
            draw_s = time.perf_counter() - t
        return update_s, draw_s

    def _cover(self, view) -> None:
        """A periodic design is endless: when a pan or zoom shows more than the stamped periods,
        stamp the visible rectangle again, grown by half its size so that small moves are free."""
        w, h = view.width, view.height
        corners = view.pixel_to_world(np.array([[0.0, 0.0], [w, h], [0.0, h], [w, 0.0]]))
        x0, y0 = corners.min(axis=0)
        x1, y1 = corners.max(axis=0)
        win = self.drawing.window
        if win is not None and win[0] <= x0 and win[1] <= y0 and x1 <= win[2] and y1 <= win[3]:
            return
        pad = 0.5 * max(x1 - x0, y1 - y0)
        self.drawing.set_window((x0 - pad, y0 - pad, x1 + pad, y1 + pad))

    def read_window(self, fb: tuple[int, int]) -> np.ndarray:
        """The window's back buffer as ``(H, W, 4) uint8``, row 0 the top (what is shown)."""
        fbo = self.ctx.simple_framebuffer(fb, components=4)
        try:
            self.ctx.copy_framebuffer(fbo, self.ctx.screen)
            data = fbo.read(components=4, alignment=1)
        finally:
            fbo.release()
            self.ctx.screen.use()
        img = np.frombuffer(data, np.uint8).reshape(fb[1], fb[0], 4)[::-1].copy()
        img[..., 3] = 255
        return img

    def write_screenshot(self, path: str, fb: tuple[int, int]) -> None:
        from freeform.render.png import write_png

        try:
            write_png(path, self.read_window(fb)[..., :3])
        except OSError as e:
            log.error("screenshot %s: %s", path, e)
            self.state.say(f"screenshot {path}: {e}", error=True)
            return
        self.shots_written.append(path)
        self.state.say(f"wrote {path}")
        log.info("wrote %s", path)

    # ----------------------------------------------------------------------------- input

    def handle_input(self, fb: tuple[int, int]) -> None:
        """Mouse (pan, zoom, fit) on the background, and the keyboard shortcuts."""
        io = imgui.get_io()
        st = self.state
        sx, sy = io.display_framebuffer_scale.x, io.display_framebuffer_scale.y
        mouse = (io.mouse_pos.x * sx, io.mouse_pos.y * sy)
        if not io.want_capture_mouse and self.structure is not None:
            if io.mouse_wheel and math.isfinite(mouse[0]):
                st.camera = cam.zoom_about(st.camera, fb, mouse, 1.15**io.mouse_wheel)
            if imgui.is_mouse_double_clicked(imgui.MouseButton_.left):
                self.fit_camera()
            elif imgui.is_mouse_clicked(imgui.MouseButton_.left):
                self._dragging = True
        if self._dragging:
            if imgui.is_mouse_down(imgui.MouseButton_.left):
                d = io.mouse_delta
                if (d.x or d.y) and math.isfinite(d.x):
                    st.camera = cam.pan(st.camera, (d.x * sx, d.y * sy))
            else:
                self._dragging = False
        if io.want_capture_keyboard:
            return
        for sc in SHORTCUTS:
            if any(imgui.is_key_pressed(getattr(imgui.Key, k), sc.repeat) for k in sc.keys):
                self.key_op(sc.op, io.key_shift)

    def key_op(self, op: str, shift: bool = False) -> None:
        """Perform a keyboard shortcut's operation (see ``keys.SHORTCUTS``)."""
        st = self.state
        k = 10.0 if shift else 1.0
        if op == "pause":
            st.paused = not st.paused
        elif op == "fullscreen":
            st.ask("fullscreen")
        elif op == "ui":
            st.show_ui = not st.show_ui
            self._apply_cursor()
        elif op == "screenshot":
            st.ask("screenshot")
        elif op == "next":
            st.ask("next_seed")
        elif op == "new_seed":
            st.ask("new_seed")
        elif op == "animate":
            if not st.exhibition:
                st.animate = not st.animate
        elif op in ("tau+", "tau-", "theta+", "theta-"):
            sign = 1.0 if op.endswith("+") else -1.0
            name = "tau" if op.startswith("tau") else "theta_deg"
            self.nudge(name, sign * k * (TAU_STEP if name == "tau" else THETA_STEP_DEG))
        elif op == "fit":
            st.ask("fit")
        elif op in ("zoom+", "zoom-"):
            fb = glfw.get_framebuffer_size(self.window)
            factor = 1.25 if op == "zoom+" else 0.8
            st.camera = cam.zoom_about(st.camera, fb, (fb[0] / 2, fb[1] / 2), factor)
        elif op == "help":
            st.show_help = not st.show_help
        elif op == "quit":
            if st.show_help:
                st.show_help = False  # Esc closes the help first
            else:
                st.ask("quit")

    def nudge(self, name: str, delta: float) -> None:
        """Move τ or θ by ``delta``; a moving one has its whole sweep shifted instead."""
        st = self.state
        meta = {f.name: f.metadata for f in fields(Params)}[name]
        lo, hi = float(meta["lo"]), float(meta["hi"])
        eps = 1e-3 * (hi - lo)
        if name in self._animated():
            m = getattr(st.animation, name)
            d = min(max(delta, lo + eps - m.lo), hi - eps - m.hi)
            st.animation = replace(st.animation, **{name: replace(m, lo=m.lo + d, hi=m.hi + d)})
        else:
            v = min(max(getattr(st.params, name) + delta, lo + eps), hi - eps)
            st.params = st.params.with_(**{name: v})

    def _apply_cursor(self) -> None:
        if self.window is None:
            return
        hidden = self.state.exhibition and not self.state.show_ui
        glfw.set_input_mode(
            self.window, glfw.CURSOR, glfw.CURSOR_HIDDEN if hidden else glfw.CURSOR_NORMAL
        )

    def _on_drop(self, window, paths) -> None:
        if paths:
            self.state.ask("load", str(paths[0]))

    def toggle_fullscreen(self) -> None:
        st = self.state
        if not st.fullscreen:
            monitor = self.monitor()
            if monitor is None:
                return
            x, y = glfw.get_window_pos(self.window)
            w, h = glfw.get_window_size(self.window)
            self._windowed_rect = (x, y, w, h)
            mode = glfw.get_video_mode(monitor)
            glfw.set_window_monitor(
                self.window, monitor, 0, 0, mode.size.width, mode.size.height, mode.refresh_rate
            )
            st.fullscreen = True
        else:
            x, y, w, h = self._windowed_rect or (60, 60, *self.opt.size)
            glfw.set_window_monitor(self.window, None, x, y, w, h, 0)
            st.fullscreen = False
        glfw.swap_interval(1 if self.opt.vsync else 0)

    # ----------------------------------------------------------------------------- actions

    def run_actions(self) -> None:
        st = self.state
        actions, st.actions = st.actions, []
        for a in actions:
            try:
                self.run_action(a.name, a.arg)
            except (FreeformError, OSError, ValueError) as e:
                log.warning("%s failed: %s", a.name, e)
                st.say(f"{a.name}: {e}", error=True)

    def run_action(self, name: str, arg: object = None) -> None:
        st = self.state
        if name == "rebuild":
            if self.exhibition is not None:
                st.say("in an exhibition, layers and solver apply from the next design")
                return
            self.request(BuildRequest(st.source, st.params))
        elif name == "load":
            if self.exhibition is not None:
                st.say("an exhibition shows its playlist; load files in the viewer", error=True)
                return
            path = str(arg)
            if not Path(path).is_file():
                raise FileNotFoundError(f"{path}: no such file")
            st.load_path = path
            self.request(BuildRequest(Source(complex=path), st.params, file_params=True))
        elif name in ("new_seed", "next_seed"):
            if self.exhibition is not None:
                self.exhibition.skip()
                return
            src = st.source
            if src.is_file or "seed" not in GENERATORS.get(src.complex, (None, ()))[1]:
                st.say(f"{src.describe()} has no seed", error=True)
                return
            seed = src.seed + 1 if name == "next_seed" else int(self.rng.integers(1, 2**31 - 1))
            st.source = replace(src, seed=seed)
            self.request(BuildRequest(st.source, st.params))
        elif name == "save_png":
            path, size = arg  # type: ignore[misc]
            design = self._settled_design()
            from freeform.draw import write_png

            t = time.perf_counter()
            write_png(design, st.look, path, size, ctx=self.ctx)
            self.ctx.screen.use()
            st.say(f"wrote {path} ({size[0]}×{size[1]}, {time.perf_counter() - t:.1f} s)")
        elif name == "save_svg":
            design = self._settled_design()
            from freeform.fileio import atomic_write
            from freeform.svg import design_svg

            atomic_write(str(arg), design_svg(design, st.look))
            st.say(f"wrote {arg}")
        elif name == "save_design":
            design = self._settled_design()
            from freeform.engine.designfile import dumps
            from freeform.fileio import atomic_write

            atomic_write(str(arg), dumps(design))
            st.say(f"wrote {arg}")
        elif name == "screenshot":
            stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
            self.pending_shot = str(arg) if arg else f"freeform-screenshot-{stamp}.png"
        elif name == "fit":
            self.fit_camera()
        elif name == "fullscreen":
            self.toggle_fullscreen()
        elif name == "quit":
            self.quit = True
        else:
            raise ValueError(f"unknown action {name!r}")

    def _settled_design(self) -> Design:
        """The design on screen with its background work done (a file gets the optimised
        auto-τ field and the right X/PIC choices, not what a frame drew meanwhile)."""
        if self.model is None:
            raise FreeformError("no design yet")
        if self.model.wanted() is not None:
            self.model.settle()  # a save may wait; a frame never does
            self._drawn_params = None
        return self.model.design
