"""The viewer tests' display: a private Xvfb server, and running the viewer in a child process.

Window tests never open a window in the pytest process: the render tests make a headless EGL
context current here, and a GLX context cannot then be made current in the same process. Each
window test runs ``python -m freeform view ...`` (or ``drive.py``, for scripted input) with
``DISPLAY`` pointing at an Xvfb server started once per session.

Without Xvfb the window tests are skipped with the reason, unless ``FREEFORM_REQUIRE_GL=1``
(CI sets it): then they fail.
"""

from __future__ import annotations

import os
import select
import shutil
import subprocess
import sys

import moderngl
import pytest
from viewer_support import Run, drive_scenario, run_child, unavailable


def xvfb(size: str):
    """``DISPLAY`` of a private Xvfb with one screen of ``size`` (``"WxH"``, 24 bits), stopped
    when the generator is closed."""
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        unavailable("Xvfb is not installed (apt-get install xvfb xauth)")
    r, w = os.pipe()
    proc = subprocess.Popen(
        [xvfb, "-displayfd", str(w), "-screen", "0", f"{size}x24", "-nolisten", "tcp"],
        pass_fds=(w,),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    os.close(w)
    number = b""
    try:
        while not number.endswith(b"\n"):
            ready, _, _ = select.select([r], [], [], 10.0)
            if not ready:
                break
            chunk = os.read(r, 16)
            if not chunk:
                break
            number += chunk
    finally:
        os.close(r)
    if not number.strip():
        proc.kill()
        proc.wait()
        unavailable("Xvfb did not start")
    yield f":{number.decode().strip()}"
    proc.terminate()
    try:
        proc.wait(5)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


@pytest.fixture(scope="session")
def display() -> str:
    """``DISPLAY`` of a private Xvfb (1280×720×24), stopped at the end of the session."""
    yield from xvfb("1280x720")


@pytest.fixture(scope="session")
def wide_display() -> str:
    """``DISPLAY`` of a private Xvfb with a 16:10 screen (1440×900×24), as a gallery's."""
    yield from xvfb("1440x900")


@pytest.fixture
def view(display, tmp_path):
    """``view(*args)``: run ``freeform view ARGS`` on the test display, in ``tmp_path``."""

    def run(*args: str, timeout: float = 120.0) -> Run:
        cmd = [sys.executable, "-m", "freeform", "view", "--no-vsync", *args]
        return run_child(cmd, display, tmp_path, timeout)

    return run


@pytest.fixture
def wide_view(wide_display, tmp_path):
    """``wide_view(*args)``: ``view`` on the 16:10 display."""

    def run(*args: str, timeout: float = 120.0) -> Run:
        cmd = [sys.executable, "-m", "freeform", "view", "--no-vsync", *args]
        return run_child(cmd, wide_display, tmp_path, timeout)

    return run


@pytest.fixture
def drive(display, tmp_path):
    """``drive(scenario, *view args)``: run a scripted-input scenario of ``drive.py``; returns
    the run and the scenario's JSON record."""

    def run(scenario: str, *args: str, timeout: float = 120.0):
        return drive_scenario(display, tmp_path, scenario, *args, timeout=timeout)

    return run


@pytest.fixture
def ctx() -> moderngl.Context:
    """The headless EGL context (for reference images), checked for GL errors around the test."""
    from freeform.render.errors import RenderError
    from freeform.render.gl.context import headless_context

    try:
        c = headless_context()
    except RenderError as exc:
        unavailable(f"no headless OpenGL: {exc}")
    assert c.error == "GL_NO_ERROR"
    yield c
    assert c.error == "GL_NO_ERROR"
