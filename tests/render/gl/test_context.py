"""Context creation: cached, and clear errors when EGL is missing."""

from __future__ import annotations

import pytest

from freeform.render.errors import RenderError
from freeform.render.gl import context


def test_missing_egl_raises_a_clear_error() -> None:
    with pytest.raises(RenderError) as info:
        context._create_headless(libegl="/nonexistent/libEGL.so.1")
    message = str(info.value)
    assert "EGL" in message and "apt-get install libegl1" in message


def test_missing_gl_library_raises_a_clear_error() -> None:
    with pytest.raises(RenderError, match="libgl1-mesa-dri"):
        context._create_headless(libgl="/nonexistent/libGL.so.1")


def test_headless_context_is_cached(ctx) -> None:
    assert context.headless_context() is ctx
    limits = context.context_limits(ctx)
    assert limits["version"] >= 330 and limits["max_renderbuffer_size"] >= 1024


def test_importing_render_creates_no_context() -> None:
    import subprocess
    import sys

    code = (
        "import freeform.render, freeform.render.gl.context as c; "
        "assert c._cached is None; print('ok')"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert out.stdout.strip() == "ok", out.stderr
