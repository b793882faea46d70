"""`freeform bench`, section ``wallpaper``: big wallpapers.

``freeform render --complex torus-hex --grid 6x6 --periods WxH`` (or ``--window``) at
1600×1600 pixels, each in a fresh subprocess whose wall time and peak resident memory (its own,
printed by :mod:`freeform.cli.peak`: the figure of ``/usr/bin/time -v``'s "Maximum resident set
size" run from a small shell) are its row. ``render.wallpaper.stamped`` uploads one period and draws
the others as GL instances (or, where periods are a few pixels across, from one period's image), so
the peak does not grow with the periods; the time grows with the instanced primitives, at most
``LOD_PRIMITIVES``.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: the ``--window`` row: 2000 × 2000 world units, about 32,100 periods of torus-hex 6x6
WINDOW = (0, 0, 2000, 2000)
#: torus-hex 6x6's period cell (10.392 × 12 world units)
CELL_AREA = 10.392304845413264 * 12.0


def _run(periods: tuple[int, int], out: Path, window: tuple | None = None) -> dict:
    w, h = periods
    cmd = [
        sys.executable,
        "-m",
        "freeform.cli.peak",
        "render",
        "--complex",
        "torus-hex",
        "--grid",
        "6x6",
        "--size",
        "1600x1600",
        "-o",
        str(out),
    ]
    if window is None:
        cmd += ["--periods", f"{w}x{h}"]
    else:
        cmd += ["--window", ",".join(str(v) for v in window)]
    env = dict(
        os.environ,
        PYTHONPATH=os.pathsep.join(
            filter(None, [str(Path(__file__).resolve().parents[2]), os.environ.get("PYTHONPATH")])
        ),
    )
    t = time.perf_counter()
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, _ = os.wait4(proc.pid, 0)
    seconds = time.perf_counter() - t
    proc.returncode = os.waitstatus_to_exitcode(status)
    err = proc.stderr.read().decode(errors="replace").strip() if proc.stderr else ""
    proc.stderr and proc.stderr.close()
    lines = err.splitlines()
    peak = float(lines.pop().split()[1]) if lines and lines[-1].startswith("peak_mb ") else None
    err = "\n".join(lines)
    row = {"periods": w * h, "seconds": seconds, "peak_mb": peak}
    if window is not None:
        row["window"] = ",".join(str(v) for v in window)
    if proc.returncode != 0:
        row["error"] = err.splitlines()[-1] if err else f"exit status {proc.returncode}"
    return row


def bench_wallpaper(quick: bool = False) -> list[dict]:
    """Rows {periods, seconds, peak_mb} (and error where the render failed)."""
    sizes = ((1, 1), (4, 4)) if quick else ((8, 8), (32, 32), (64, 64))
    with tempfile.TemporaryDirectory() as tmp:
        rows = [_run(p, Path(tmp) / f"w{p[0]}.png") for p in sizes]
        if not quick:
            x0, y0, x1, y1 = WINDOW
            n = round((x1 - x0) * (y1 - y0) / CELL_AREA)
            rows.append(_run((n, 1), Path(tmp) / "window.png", WINDOW))
        return rows


def format_wallpaper(rows: list[dict]) -> list[str]:
    lines = [
        "",
        "wallpaper: torus-hex 6x6 at 1600x1600, instances of one period (a subprocess each)",
        f"  {'periods':>8} {'seconds':>8} {'peak MB':>8}",
    ]
    for r in rows:
        tail = f"  --window {r['window']}" if "window" in r else ""
        tail += f"  {r['error']}" if "error" in r else ""
        lines.append(f"  {r['periods']:>8} {r['seconds']:>8.2f} {r['peak_mb']:>8.0f}{tail}")
    return lines
