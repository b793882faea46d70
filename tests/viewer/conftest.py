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
import re
import select
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
DRIVE = Path(__file__).with_name("drive.py")
#: a small, quick design for window tests (about 40 rosettes, builds in a few ms)
SMALL = ["--complex", "delaunay", "--points", "90", "--seed", "3"]


def _unavailable(reason: str):
    if os.environ.get("FREEFORM_REQUIRE_GL") == "1":
        pytest.fail(f"FREEFORM_REQUIRE_GL=1 but {reason}", pytrace=False)
    pytest.skip(f"{reason} (set FREEFORM_REQUIRE_GL=1 to fail instead)")


@pytest.fixture(scope="session")
def display() -> str:
    """``DISPLAY`` of a private Xvfb (1280×720×24), stopped at the end of the session."""
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        _unavailable("Xvfb is not installed (apt-get install xvfb xauth)")
    r, w = os.pipe()
    proc = subprocess.Popen(
        [xvfb, "-displayfd", str(w), "-screen", "0", "1280x720x24", "-nolisten", "tcp"],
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
        _unavailable("Xvfb did not start")
    yield f":{number.decode().strip()}"
    proc.terminate()
    try:
        proc.wait(5)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


@dataclass
class Run:
    returncode: int
    stdout: str
    stderr: str

    def lines(self, pattern: str) -> list[str]:
        return [ln for ln in self.stderr.splitlines() if re.search(pattern, ln)]

    def peak_mb(self) -> float:
        m = re.findall(r"memory \(exit\).*peak ([\d.]+) MiB", self.stderr)
        assert m, f"no exit memory line in:\n{self.stderr[-2000:]}"
        return float(m[-1])

    def rss_mb(self) -> list[float]:
        return [float(v) for v in re.findall(r"rss ([\d.]+) MiB", self.stderr)]


def _env(display: str) -> dict:
    env = dict(os.environ, DISPLAY=display)
    env.pop("WAYLAND_DISPLAY", None)
    env["PYTHONPATH"] = os.pathsep.join(
        p for p in (str(REPO), os.environ.get("PYTHONPATH", "")) if p
    )
    return env


def _run(cmd: list[str], display: str, cwd: Path, timeout: float) -> Run:
    p = subprocess.run(
        cmd, env=_env(display), cwd=cwd, capture_output=True, text=True, timeout=timeout
    )
    if "cannot open a window" in p.stderr:
        _unavailable(f"the viewer could not open a window: {p.stderr.strip()[-300:]}")
    return Run(p.returncode, p.stdout, p.stderr)


@pytest.fixture
def view(display, tmp_path):
    """``view(*args)``: run ``freeform view ARGS`` on the test display, in ``tmp_path``."""

    def run(*args: str, timeout: float = 120.0) -> Run:
        cmd = [sys.executable, "-m", "freeform", "view", "--no-vsync", *args]
        return _run(cmd, display, tmp_path, timeout)

    return run


@pytest.fixture
def drive(display, tmp_path):
    """``drive(scenario, *view args)``: run a scripted-input scenario of ``drive.py``; returns
    the run and the scenario's JSON record."""

    def run(scenario: str, *args: str, timeout: float = 120.0):
        import json

        out = tmp_path / f"{scenario}.json"
        cmd = [sys.executable, str(DRIVE), scenario, str(out), *args]
        r = _run(cmd, display, tmp_path, timeout)
        assert r.returncode == 0, f"drive {scenario} failed ({r.returncode}):\n{r.stderr[-3000:]}"
        return r, json.loads(out.read_text())

    return run


def read(path: Path) -> np.ndarray:
    from freeform.render.png import read_png

    return read_png(path)
