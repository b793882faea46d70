"""The one place that creates moderngl contexts.

Every other module, every test and the viewer obtain a context here:

- ``headless_context()``: an off-screen OpenGL 3.3+ context through EGL (Mesa's llvmpipe on a
  machine without a GPU), created once per process and cached.
- ``window_context()``: wraps the context that is current on the calling thread (the glfw window
  the viewer made current), so the same renderer draws into the window.

Failures raise ``RenderError`` with a message naming what is missing and how to install it.
"""

from __future__ import annotations

import ctypes.util
import os
import threading
from typing import Any

import moderngl

from freeform.render.errors import RenderError

#: Lowest OpenGL version the shaders need (GLSL 330 core, instancing, gl_VertexID).
REQUIRED_GL = 330

_INSTALL_HINT = (
    "install Mesa's EGL and software OpenGL driver: "
    "apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri (Debian/Ubuntu), "
    "dnf install mesa-libEGL mesa-dri-drivers (Fedora)"
)

_lock = threading.Lock()
_cached: tuple[int, moderngl.Context] | None = None  # (pid that created it, context)


def _create_headless(**settings: Any) -> moderngl.Context:
    """A fresh EGL standalone context; ``settings`` go to glcontext (``libegl``, ``libgl``)."""
    if "libegl" not in settings and ctypes.util.find_library("EGL") is None:
        raise RenderError(f"no EGL library (libEGL.so) was found: {_INSTALL_HINT}")
    if "libgl" not in settings and ctypes.util.find_library("GL") is None:
        raise RenderError(f"no OpenGL library (libGL.so) was found: {_INSTALL_HINT}")
    try:
        ctx = moderngl.create_context(
            standalone=True, backend="egl", require=REQUIRED_GL, **settings
        )
    except ValueError as exc:  # moderngl: "Requested OpenGL version 330, got version ..."
        raise RenderError(
            f"OpenGL {REQUIRED_GL // 100}.{REQUIRED_GL % 100 // 10} or newer is "
            f"needed: {exc}; {_INSTALL_HINT}"
        ) from exc
    except Exception as exc:  # glcontext raises bare Exception ("... not loaded", no display)
        raise RenderError(
            f"cannot create a headless OpenGL context through EGL ({exc}): {_INSTALL_HINT}"
        ) from exc
    return ctx


def headless_context() -> moderngl.Context:
    """The process's off-screen OpenGL context (EGL), created on first use and then reused.

    A forked child process gets its own context (a GL context does not survive ``fork``).
    Raises ``RenderError`` when EGL or a usable OpenGL driver is missing.
    """
    global _cached
    with _lock:
        if _cached is None or _cached[0] != os.getpid():
            _cached = (os.getpid(), _create_headless())
        return _cached[1]


def window_context() -> moderngl.Context:
    """Wrap the OpenGL context current on this thread (e.g. a glfw window's) for moderngl.

    Call after ``glfw.make_context_current(window)``. Raises ``RenderError`` if no context is
    current or its OpenGL version is below 3.3 (ask glfw for a 3.3 core profile).
    """
    try:
        return moderngl.create_context(require=REQUIRED_GL)
    except ValueError as exc:
        raise RenderError(
            f"the window's OpenGL context is too old: {exc}; request a "
            "3.3 core profile (glfw.CONTEXT_VERSION_MAJOR/MINOR = 3/3)"
        ) from exc
    except Exception as exc:
        raise RenderError(
            f"no current OpenGL context to wrap ({exc}): create the window and "
            "call glfw.make_context_current(window) first"
        ) from exc


def context_limits(ctx: moderngl.Context) -> dict[str, int | str]:
    """The limits the renderer plans with: renderer name, max renderbuffer/texture size, samples."""
    info = ctx.info
    return {
        "renderer": str(info["GL_RENDERER"]),
        "version": int(ctx.version_code),
        "max_renderbuffer_size": int(info["GL_MAX_RENDERBUFFER_SIZE"]),
        "max_texture_size": int(info["GL_MAX_TEXTURE_SIZE"]),
        "max_samples": int(info["GL_MAX_SAMPLES"]),
        "max_viewport": int(min(info["GL_MAX_VIEWPORT_DIMS"])),
    }
