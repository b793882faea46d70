"""The window: glfw, its OpenGL 3.3 core context, and imgui's context and backends.

:class:`Window` opens and closes them, makes them again after a context loss
(:meth:`Window.reopen`), switches full screen, and reads the back buffer. It knows nothing
about designs: the application (``app.py``) owns what is drawn, and releases its own GL objects
before the window's context goes (the exit hook, ``App.exit_gl``).

**Recovery** (an exhibition runs for weeks): :class:`Recovery` counts failed frames and
decides what each calls for: release the GL resources (they are made again by the next frame);
after :data:`REOPEN_AFTER` failures in a row, a new window and context; after
:data:`GIVE_UP_AFTER`, an interactive run gives up while an exhibition keeps trying once a
second.

Life: ``open`` (glfw, OpenGL 3.3 core, vsync, HiDPI-aware), then the **init hook** ``init_gl``:
wrap the context (``render.gl.context.window_context``, the one place contexts are made), start
imgui's glfw and OpenGL3 backends; at the end ``shutdown_gl`` stops the backends and ``close``
destroys the window.
"""

from __future__ import annotations

import ctypes
import logging
import os
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from imgui_bundle import imgui  # before glfw: it points pyglfw at the bundled libglfw

import glfw  # isort: skip

from freeform.render.errors import RenderError
from freeform.render.gl.context import window_context

log = logging.getLogger("freeform.viewer")

#: consecutive failed frames before the window and its context are made again
REOPEN_AFTER = 3
#: consecutive failed frames after which an interactive (not exhibition) run gives up
GIVE_UP_AFTER = 30


def _ui_font() -> Path | None:
    """A TrueType font with Greek letters: Droid Sans, shipped with imgui-bundle."""
    import imgui_bundle

    path = Path(imgui_bundle.__file__).parent / "assets" / "fonts" / "DroidSans.ttf"
    return path if path.is_file() else None


def _monitor_label(k: int, monitor) -> str:
    """``0 "NAME" 1440x900``: a monitor's number for ``--monitor``, its name and its mode."""
    mode = glfw.get_video_mode(monitor)
    name = glfw.get_monitor_name(monitor)
    name = name.decode(errors="replace") if isinstance(name, bytes) else str(name or "?")
    return f'{k} "{name}" {mode.size.width}x{mode.size.height}'


class Window:
    """One glfw window with its GL context and imgui; see the module docstring.

    ``opt`` is the application's ``Options`` (size, title, vsync, monitor); ``on_drop(path)``
    is called for a file dropped on the window.
    """

    def __init__(self, opt, on_drop: Callable[[str], None] | None = None) -> None:
        self.opt = opt
        self.on_drop = on_drop
        self.handle = None  # the glfw window
        self.ctx = None  # its moderngl context
        self.imgui_ctx = None
        self.fullscreen = False
        self._windowed_rect: tuple[int, int, int, int] | None = None
        self._glfw_errors = 0
        self._glfw_last = ""

    # -- life ------------------------------------------------------------------------------

    def _glfw_error(self, code: int, text: bytes | str) -> None:
        msg = text.decode(errors="replace") if isinstance(text, bytes) else text
        self._glfw_last = msg.strip()
        if self.handle is None:
            return  # before a window exists the error is part of open's message
        self._glfw_errors += 1
        if self._glfw_errors <= 20 or self._glfw_errors % 1000 == 0:
            log.warning("glfw error %#x: %s", code, msg)

    def open(self, fullscreen: bool = False) -> None:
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
        monitor = self.monitor() if fullscreen else None
        w, h = self.opt.size
        if monitor is not None:
            mode = glfw.get_video_mode(monitor)
            w, h = mode.size.width, mode.size.height
            glfw.window_hint(glfw.REFRESH_RATE, mode.refresh_rate)
        handle = glfw.create_window(w, h, self.opt.title, monitor, None)
        if not handle:
            raise RenderError(
                "cannot open a window with an OpenGL 3.3 core context "
                f"({self._glfw_last or 'glfw gave no reason'}); on a machine without a screen "
                "run under xvfb-run"
            )
        self.handle = handle
        self.fullscreen = monitor is not None
        if monitor is None and self.opt.monitor > 0:
            self.place_on_monitor(w, h)
        glfw.make_context_current(handle)
        glfw.swap_interval(1 if self.opt.vsync else 0)
        glfw.set_drop_callback(handle, self._dropped)

    def _dropped(self, handle, paths) -> None:
        if paths and self.on_drop is not None:
            self.on_drop(str(paths[0]))

    def place_on_monitor(self, w: int, h: int) -> None:
        """A window (not full screen) centred in the work area of the ``--monitor`` chosen."""
        monitor = self.monitor()
        if monitor is None:
            return
        x, y, mw, mh = glfw.get_monitor_workarea(monitor)
        glfw.set_window_pos(self.handle, x + max((mw - w) // 2, 0), y + max((mh - h) // 2, 0))

    def monitor(self):
        """The monitor chosen with ``--monitor`` (the primary one if that does not exist)."""
        monitors = glfw.get_monitors() or []
        if not monitors:
            log.warning("no monitor reported; staying in a window")
            return None
        k = self.opt.monitor
        if not 0 <= k < len(monitors):
            log.warning(
                "--monitor %d: no monitor %d (have %d: %s); using the primary one",
                k,
                k,
                len(monitors),
                ", ".join(_monitor_label(i, m) for i, m in enumerate(monitors)),
            )
            k = 0
        return monitors[k]

    def init_gl(self) -> float:
        """The init hook: wrap the window's context, start imgui's backends; returns the UI
        scale (see :meth:`ui_scale`)."""
        self.ctx = window_context()
        scale = self.ui_scale()
        if self.imgui_ctx is None:
            self.imgui_ctx = imgui.create_context()
            io = imgui.get_io()
            io.set_ini_filename(None)  # nothing written next to the user's files
            io.config_error_recovery = True
            io.config_error_recovery_enable_assert = False
            imgui.style_colors_dark()
            if abs(scale - 1.0) > 0.01:
                imgui.get_style().scale_all_sizes(scale)
                imgui.get_style().font_scale_dpi = scale
            font = _ui_font()
            if font is not None:  # the default font has no Greek (τ, θ) or ° ×
                io.fonts.add_font_from_file_ttf(str(font), 15.0)
        address = ctypes.cast(self.handle, ctypes.c_void_p).value
        imgui.backends.glfw_init_for_opengl(address, True)
        imgui.backends.opengl3_init("#version 330 core")
        log.info(
            "window %dx%d, framebuffer %dx%d, %s",
            *glfw.get_window_size(self.handle),
            *glfw.get_framebuffer_size(self.handle),
            self.ctx.info["GL_RENDERER"],
        )
        return scale

    def ui_scale(self) -> float:
        """How much larger the UI is drawn than at 96 dpi, in imgui's units (points).

        The monitor's content scale, less what the framebuffer scale already does: on macOS a
        2× screen has window points of 2 pixels (the UI needs no scaling in points); on X11 and
        Windows window units are pixels, so the UI itself must be twice as large.
        """
        content = max(glfw.get_window_content_scale(self.handle))
        win_w = max(glfw.get_window_size(self.handle)[0], 1)
        fb_scale = glfw.get_framebuffer_size(self.handle)[0] / win_w
        return min(max(content / max(fb_scale, 1e-3), 0.5), 4.0)

    def shutdown_gl(self) -> None:
        """Stop imgui's backends and forget the context (the application released its GL
        objects first)."""
        if self.ctx is None:
            return
        try:
            imgui.backends.opengl3_shutdown()
            imgui.backends.glfw_shutdown()
        except Exception as e:  # noqa: BLE001
            log.debug("imgui backend shutdown: %s", e)
        self.ctx = None

    def close(self) -> None:
        """Destroy the window and imgui's context."""
        if self.handle is not None:
            glfw.destroy_window(self.handle)
            self.handle = None
        if self.imgui_ctx is not None:
            imgui.destroy_context(self.imgui_ctx)
            self.imgui_ctx = None

    def reopen(self) -> None:
        """After a context loss (the backends are stopped): a new window and context; imgui's
        context is kept. Call :meth:`init_gl` next."""
        if self.handle is not None:
            glfw.destroy_window(self.handle)
            self.handle = None
        self.open(self.fullscreen)

    # -- while running ---------------------------------------------------------------------

    def framebuffer_size(self) -> tuple[int, int]:
        return tuple(glfw.get_framebuffer_size(self.handle))

    def toggle_fullscreen(self) -> bool:
        """Full screen on the chosen monitor, or back to the window; returns the new state."""
        if not self.fullscreen:
            monitor = self.monitor()
            if monitor is None:
                return False
            x, y = glfw.get_window_pos(self.handle)
            w, h = glfw.get_window_size(self.handle)
            self._windowed_rect = (x, y, w, h)
            mode = glfw.get_video_mode(monitor)
            glfw.set_window_monitor(
                self.handle, monitor, 0, 0, mode.size.width, mode.size.height, mode.refresh_rate
            )
            self.fullscreen = True
        else:
            x, y, w, h = self._windowed_rect or (60, 60, *self.opt.size)
            glfw.set_window_monitor(self.handle, None, x, y, w, h, 0)
            self.fullscreen = False
        glfw.swap_interval(1 if self.opt.vsync else 0)
        return self.fullscreen

    def show_cursor(self, shown: bool) -> None:
        if self.handle is None:
            return
        glfw.set_input_mode(
            self.handle, glfw.CURSOR, glfw.CURSOR_NORMAL if shown else glfw.CURSOR_HIDDEN
        )

    def read(self, fb: tuple[int, int]) -> np.ndarray:
        """The back buffer as ``(H, W, 4) uint8``, row 0 the top (what is shown)."""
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


class Recovery:
    """What a failed frame calls for (see the module docstring); counts for the logs."""

    def __init__(self) -> None:
        self.in_row = 0  # failed frames since the last good one
        self.total = 0
        self.reopened = 0  # windows made again

    def ok(self) -> None:
        self.in_row = 0

    def failed(
        self,
        error: Exception,
        ctx,
        release: Callable[[], None],
        reopen: Callable[[], None],
        may_give_up: bool,
    ) -> bool:
        """Log ``error``, then release or reopen; True when the run should give up."""
        self.in_row += 1
        self.total += 1
        if self.total <= 10 or self.total % 1000 == 0:
            log.error(
                "frame failed (%s: %s); recovering",
                type(error).__name__,
                error,
                exc_info=self.total <= 2,
            )
        if ctx is not None:
            try:
                _ = ctx.error  # clear a pending error flag
            except Exception:  # noqa: BLE001
                pass
        try:
            if self.in_row >= REOPEN_AFTER and self.in_row % REOPEN_AFTER == 0:
                self.reopened += 1
                reopen()
            else:
                release()
        except Exception as e:  # noqa: BLE001
            log.error("recovery failed: %s", e)
            time.sleep(0.5)  # no busy loop while the display is gone
        if self.in_row < GIVE_UP_AFTER:
            return False
        if may_give_up:
            log.error("%d frames in a row failed; giving up", self.in_row)
            return True
        time.sleep(1.0)  # an exhibition keeps trying, once a second
        return False
