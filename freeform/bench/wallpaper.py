"""`freeform bench`, section ``wallpaper``: big wallpapers drawn tile by tile (issue 15 item 4).

``freeform render --complex torus-hex --grid 6x6 --periods WxH`` at 1600×1600 pixels, each in a
fresh subprocess whose wall time and peak resident memory (``os.wait4``'s rusage, the same
figure as ``/usr/bin/time -v``'s "Maximum resident set size") are its row. With
``render.stamped`` the peak should not grow with the periods (one tile's periods and one band
of pixels are held at a time); the time still does (every period is built and drawn).
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def _run(periods: tuple[int, int], out: Path) -> dict:
    w, h = periods
    cmd = [sys.executable, "-m", "freeform", "render", "--complex", "torus-hex", "--grid",
           "6x6", "--periods", f"{w}x{h}", "--size", "1600x1600", "-o", str(out)]  # fmt: skip
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [
        str(Path(__file__).resolve().parents[2]), os.environ.get("PYTHONPATH")])))  # fmt: skip
    t = time.perf_counter()
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    seconds = time.perf_counter() - t
    proc.returncode = os.waitstatus_to_exitcode(status)
    err = proc.stderr.read().decode(errors="replace").strip() if proc.stderr else ""
    proc.stderr and proc.stderr.close()
    row = {"periods": w * h, "seconds": seconds, "peak_mb": usage.ru_maxrss / 1024.0}
    if proc.returncode != 0:
        row["error"] = err.splitlines()[-1] if err else f"exit status {proc.returncode}"
    return row


def bench_wallpaper(quick: bool = False) -> list[dict]:
    """Rows {periods, seconds, peak_mb} (and error where the render failed)."""
    sizes = ((1, 1), (4, 4)) if quick else ((8, 8), (32, 32), (64, 64))
    with tempfile.TemporaryDirectory() as tmp:
        return [_run(p, Path(tmp) / f"w{p[0]}.png") for p in sizes]


def format_wallpaper(rows: list[dict]) -> list[str]:
    lines = [
        "",
        "wallpaper: torus-hex 6x6 at 1600x1600, drawn tile by tile (a subprocess each)",
        f"  {'periods':>8} {'seconds':>8} {'peak MB':>8}",
    ]
    for r in rows:
        tail = f"  {r['error']}" if "error" in r else ""
        lines.append(f"  {r['periods']:>8} {r['seconds']:>8.2f} {r['peak_mb']:>8.0f}{tail}")
    return lines
