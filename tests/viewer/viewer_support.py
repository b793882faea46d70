"""Helpers of the viewer tests (constants, running the viewer in a child process)."""

from __future__ import annotations

import os
import re
import subprocess
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
DRIVE = Path(__file__).with_name("drive.py")
#: a small, quick design for window tests (about 40 rosettes, builds in a few ms)
SMALL = ["--complex", "delaunay", "--points", "90", "--seed", "3"]


def unavailable(reason: str):
    """Skip, or fail when FREEFORM_REQUIRE_GL=1 (CI)."""
    if os.environ.get("FREEFORM_REQUIRE_GL") == "1":
        pytest.fail(f"FREEFORM_REQUIRE_GL=1 but {reason}", pytrace=False)
    pytest.skip(f"{reason} (set FREEFORM_REQUIRE_GL=1 to fail instead)")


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


def env_for(display: str) -> dict:
    env = dict(os.environ, DISPLAY=display)
    env.pop("WAYLAND_DISPLAY", None)
    env["PYTHONPATH"] = os.pathsep.join(
        p for p in (str(REPO), os.environ.get("PYTHONPATH", "")) if p
    )
    return env


def run_child(cmd: list[str], display: str, cwd: Path, timeout: float) -> Run:
    p = subprocess.run(
        cmd, env=env_for(display), cwd=cwd, capture_output=True, text=True, timeout=timeout
    )
    if "cannot open a window" in p.stderr:
        unavailable(f"the viewer could not open a window: {p.stderr.strip()[-300:]}")
    return Run(p.returncode, p.stdout, p.stderr)


def read(path: Path) -> np.ndarray:
    from freeform.render.png import read_png

    return read_png(path)


def drive_scenario(display: str, folder: Path, scenario: str, *args: str, timeout=120.0):
    """Run ``drive.py SCENARIO`` in ``folder``; returns the run and the scenario's record."""
    import json
    import sys

    out = folder / f"{scenario}.json"
    r = run_child([sys.executable, str(DRIVE), scenario, str(out), *args], display, folder, timeout)
    assert r.returncode == 0, f"drive {scenario} failed ({r.returncode}):\n{r.stderr[-3000:]}"
    return r, json.loads(out.read_text())
