"""`freeform bench` rows for large inputs: packing at 300k and 1M circles, the
structure (patch, motifs, strands, crossings, faces) at 10k and 100k rosettes, and the design
file's size and write/read times at 20k points (read: read and rebuild the design; a recipe,
and with its derived geometry).

Every case runs in a fresh subprocess (``python -m freeform.bench.scale CASE SIZE``) that builds
its input, times only the stage, and reports its own peak resident memory
(``freeform.engine.memory.peak_mb``: the whole process, input included, so the figure is an upper
bound on what the stage needs). A fresh process per case keeps one case's
heap from inflating the next one's peak. Times are wall-clock (``perf_counter``) with the CPU
time beside them: on a shared machine the CPU time shows what the wall time would be on an idle
one.

``--quick`` runs each case at a small size so that the bench's smoke test stays fast; its
numbers are not the targets'.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: full-size cases, and the sizes --quick uses instead
PACK_POINTS = (300_000, 1_000_000)
PACK_POINTS_QUICK = (3_000,)
STRUCTURE_ROSETTES = (10_000, 100_000)
STRUCTURE_ROSETTES_QUICK = (300,)
DESIGNFILE_POINTS = (20_000,)
DESIGNFILE_POINTS_QUICK = (300,)

#: blue-noise Delaunay points (seed 1) giving about this many rosettes at 2 layers
STRUCTURE_POINTS = {300: 480, 10_000: 10_900, 100_000: 108_000}


def _peak_mb() -> float:
    from freeform.engine.memory import peak_mb

    return peak_mb()


class _Clock:
    def __enter__(self):
        self.wall, self.cpu = time.perf_counter(), time.process_time()
        return self

    def __exit__(self, *exc):
        self.wall = time.perf_counter() - self.wall
        self.cpu = time.process_time() - self.cpu


# ----------------------------------------------------------------------------- cases (child side)


def case_pack(points: int) -> dict:
    from freeform.engine.complex.generators import delaunay
    from freeform.engine.packing.plane import pack

    with _Clock() as build:
        cx = delaunay(points, seed=1)
    with _Clock() as c:
        pk = pack(cx)
    return {
        "points": points,
        "solver": pk.solver,
        "seconds": c.wall,
        "cpu_seconds": c.cpu,
        "complex_seconds": build.wall,
        "angle_error": pk.angle_error,
        "tangency_error": pk.tangency_error,
        "iterations": pk.iterations,
        "peak_mb": _peak_mb(),
    }


def case_structure(rosettes: int) -> dict:
    from freeform.engine.complex.generators import delaunay
    from freeform.engine.design.planar import build_structure
    from freeform.engine.packing.plane import pack

    cx = delaunay(STRUCTURE_POINTS[rosettes], seed=1)
    pk = pack(cx)
    with _Clock() as c:
        s = build_structure(cx, packing=pk)
    return {
        "rosettes": int(s.kept.sum()),
        "seconds": c.wall,
        "cpu_seconds": c.cpu,
        "segments": int(len(s.motifs.seg)) if hasattr(s.motifs, "seg") else None,
        "strands": s.strands.n_strands,
        "faces": s.strands.n_faces,
        "peak_mb": _peak_mb(),
    }


def case_designfile(points: int) -> list[dict]:
    """The design file at ``points`` points, as a recipe and with its derived geometry: its
    size, the time to write it (encode and write), and the time to read it and rebuild the
    design from it (packing, structure, coordinates: what ``--complex FILE.json`` does)."""
    from freeform.engine.complex.generators import delaunay
    from freeform.engine.io.atomic import atomic_write
    from freeform.engine.io.encode import encode, params_from_dict, read_file
    from freeform.engine.model import design_for
    from freeform.engine.params import Params

    d = design_for(delaunay(points, seed=1))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for geometry in (False, True):
            path = Path(tmp) / "design.json"
            with _Clock() as w:
                atomic_write(path, encode(d, with_geometry=geometry))
            with _Clock() as r:
                cx, stored = read_file(path)
                again = design_for(cx, params_from_dict(stored, Params()))
            rows.append(
                {
                    "points": points,
                    "with_geometry": geometry,
                    "mb": path.stat().st_size / 1e6,
                    "write_s": w.wall,
                    "read_s": r.wall,
                    "read_cpu_s": r.cpu,
                    "segments": len(again.segments),
                }
            )
    for row in rows:
        row["peak_mb"] = _peak_mb()
    return rows


CASES = {"pack": case_pack, "structure": case_structure, "designfile": case_designfile}


# ----------------------------------------------------------------------------- parent side


def run_case(case: str, size: int, timeout: float = 1800) -> dict | list[dict]:
    """Run one case in a subprocess; its result row (or rows), or {"error": ...} naming what
    failed."""
    env = dict(os.environ)
    root = str(Path(__file__).resolve().parent.parent)
    env["PYTHONPATH"] = root + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    cmd = [sys.executable, "-m", "freeform.bench.scale", case, str(size)]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"case": case, "size": size, "error": f"timed out after {timeout:.0f} s"}
    lines = [ln for ln in p.stdout.splitlines() if ln.startswith(("{", "["))]
    if p.returncode != 0 or not lines:
        tail = (p.stderr.strip().splitlines() or ["no output"])[-1]
        return {"case": case, "size": size, "error": f"exit {p.returncode}: {tail}"}
    return json.loads(lines[-1])


def bench_scale(quick: bool = False) -> dict:
    """{"pack": [...], "structure": [...], "designfile": [...]} rows for the large cases."""
    return {
        "pack": [run_case("pack", n) for n in (PACK_POINTS_QUICK if quick else PACK_POINTS)],
        "structure": [
            run_case("structure", n)
            for n in (STRUCTURE_ROSETTES_QUICK if quick else STRUCTURE_ROSETTES)
        ],
        "designfile": [
            row
            for n in (DESIGNFILE_POINTS_QUICK if quick else DESIGNFILE_POINTS)
            for row in _rows(run_case("designfile", n))
        ],
    }


def _rows(result) -> list[dict]:
    """A case's rows: a case may give one row or several (the design file: recipe and
    geometry)."""
    return result if isinstance(result, list) else [result]


def scale_rows(quick: bool = False) -> dict:
    """The section's keys: the large packings join the ``pack`` rows (those that failed are kept
    apart, under ``pack_failed``, for the table: the rows of ``pack`` keep their keys), and the
    ``structure`` and ``designfile`` rows."""
    big = bench_scale(quick)
    out = {
        "pack": [r for r in big["pack"] if "error" not in r],
        "structure": big["structure"],
        "designfile": big["designfile"],
    }
    failed = [r for r in big["pack"] if "error" in r]
    return {**out, "pack_failed": failed} if failed else out


def format_scale(res: dict) -> list[str]:
    """Table lines for the large-case rows (rows with an error print it)."""
    lines = ["", "large packings (subprocess each; peak = whole process)"]
    lines.append(
        f"  {'points':>9} {'seconds':>8} {'cpu s':>7} {'peak MB':>8} {'angle err':>10} "
        f"{'tangency':>9}"
    )
    for r in (*res.get("pack", []), *res.get("pack_failed", [])):
        if "error" in r:
            lines.append(f"  {r['size']:>9} {r['error']}")
            continue
        if "peak_mb" not in r:
            continue  # the small rows have their own table
        lines.append(
            f"  {r['points']:>9} {r['seconds']:>8.2f} {r['cpu_seconds']:>7.2f} "
            f"{r['peak_mb']:>8.0f} {r['angle_error']:>10.1e} {r['tangency_error']:>9.1e}"
        )
    lines += ["", "structure (patch, motifs, strands, crossings, faces)"]
    lines.append(f"  {'rosettes':>9} {'seconds':>8} {'cpu s':>7} {'peak MB':>8}")
    for r in res.get("structure", []):
        if "error" in r:
            lines.append(f"  {r['size']:>9} {r['error']}")
            continue
        lines.append(
            f"  {r['rosettes']:>9} {r['seconds']:>8.2f} {r['cpu_seconds']:>7.2f} "
            f"{r['peak_mb']:>8.0f}"
        )
    lines += ["", "design file (a recipe; with its derived geometry); read = read and rebuild"]
    lines.append(
        f"  {'points':>9} {'geometry':>9} {'MB':>7} {'write s':>8} {'read s':>7} {'cpu s':>7}"
    )
    for r in res.get("designfile", []):
        if "error" in r:
            lines.append(f"  {r['size']:>9} {r['error']}")
            continue
        lines.append(
            f"  {r['points']:>9} {'with' if r['with_geometry'] else 'recipe':>9} "
            f"{r['mb']:>7.2f} {r['write_s']:>8.2f} {r['read_s']:>7.2f} {r['read_cpu_s']:>7.2f}"
        )
    return lines


def main(argv: list[str]) -> int:
    case, size = argv[0], int(argv[1])
    print(json.dumps(CASES[case](size)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
