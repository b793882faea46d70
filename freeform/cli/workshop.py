"""``freeform render``'s options for the workshop, read and checked before any work, and the
files they make: vector files on a physical sheet, cut files with kerf and the feature check,
plots, DXF, PDF and printed reliefs (``freeform.export.workshop`` and the writers it names).

Every value is one line of error naming its flag; a missing optional package is one line with
the command that installs it; every output (the file, ``--report``, ``--overlay``) is checked
before the design is built and written atomically.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import sys
from dataclasses import dataclass
from pathlib import Path

from freeform.engine.errors import ParameterError, show
from freeform.export.formats import RENDERS

#: the file kinds ``render`` writes, by suffix (the table in export/formats.py)
SUFFIXES = tuple(RENDERS)
#: the optional packages each suffix needs (import name → the package on PyPI)
NEEDS = {
    ".pdf": ("reportlab",),
    ".dxf": ("ezdxf",),
    ".stl": ("trimesh", "manifold3d"),
    ".3mf": (
        "trimesh",
        "manifold3d",
        "networkx",
        "lxml",
    ),  # trimesh's 3MF writer needs the last two
}
INSTALL = "(in a checkout of freeform: pip install '.[workshop]')"
#: the largest PNG side --physical-size and --dpi may ask for is the --size limit's
MAX_DPI = 10_000.0


def add_workshop_options(r: argparse.ArgumentParser) -> None:
    """The workshop's flags of ``render``: the sheet, the cut, the relief."""
    g = r.add_argument_group(
        "workshop (vector files in physical units, cutting, plotting, reliefs)"
    )
    _sheet_options(g)
    _cut_options(g)
    _relief_options(g)


def _sheet_options(g) -> None:
    """The page in physical units, and a PNG's resolution."""
    g.add_argument(
        "--physical-size",
        default=None,
        metavar="WxH{mm|cm|in}",
        help="the page of a vector file (SVG, PDF, DXF, STL, 3MF), e.g. 400x400mm: the drawing "
        "fitted inside; a PNG of that size at --dpi",
    )
    g.add_argument(
        "--sheet-margin",
        default=None,
        metavar="LENGTH",
        help="with --physical-size: the margin on every side (mm unless a unit follows; "
        "default 0 for cut and plot files, the look's --margin for pictures)",
    )
    g.add_argument(
        "--dpi",
        type=float,
        default=None,
        help="PNG pixels per inch, written in its pHYs chunk; with --physical-size the PNG's "
        "size (96 for a paint SVG's legible widths)",
    )


def _cut_options(g) -> None:
    """What the tool removes, what it cannot make, and the report."""
    g.add_argument(
        "--kerf",
        default=None,
        metavar="K",
        help="cut files: the tool's cut width (mm); every outline runs K/2 into the waste, so "
        "the bands keep their drawn width",
    )
    g.add_argument(
        "--min-feature",
        default=None,
        metavar="W",
        help="cut files: report bands narrower than W (mm) between holes and holes smaller than "
        "W across (count, worst, where)",
    )
    g.add_argument(
        "--repair",
        action="store_true",
        help="with --min-feature: widen the narrow bands and fill the small holes",
    )
    g.add_argument(
        "--overlay",
        default=None,
        metavar="FILE.svg",
        help="with --min-feature: an SVG of the outlines with every narrow band and small hole "
        "circled",
    )
    g.add_argument(
        "--report",
        default=None,
        metavar="FILE.json",
        help="cut, plot and relief files: areas, lengths in mm, outlines, pierces, islands, an "
        "estimated cutting time; a plot's strokes and pen-up travel; a relief's volume",
    )
    g.add_argument(
        "--cut-speed",
        type=float,
        default=None,
        metavar="MM/S",
        help="the cutting speed of the report's time estimate (default: 20 mm/s)",
    )


def _relief_options(g) -> None:
    """A printed relief's heights."""
    g.add_argument(
        "--relief-height",
        default="3mm",
        metavar="LENGTH",
        help="STL/3MF: the bands' height above the plate (default: 3mm)",
    )
    g.add_argument(
        "--base",
        default="0",
        metavar="LENGTH",
        help="STL/3MF: the base plate's thickness under the piece's outline (default: 0, none)",
    )
    g.add_argument(
        "--weave",
        default=None,
        metavar="LENGTH",
        help="STL/3MF of an interlaced design: the weave's depth, the over band up by half of "
        "it at a crossing and the under band down by as much (default: a third of the height)",
    )


@dataclass(frozen=True)
class Workshop:
    """The workshop options, read and checked (lengths in millimetres)."""

    suffix: str
    mode: str
    physical: object | None  # export.workshop.Physical
    kerf: float
    min_feature: float | None
    repair: bool
    overlay: Path | None
    report: Path | None
    speed: float
    relief: object | None  # export.relief.Relief


def workshop_from_args(a: argparse.Namespace, out: Path) -> Workshop:
    """The options for output ``out``, checked in one line each (before any work)."""
    from freeform.engine.io.atomic import check_output
    from freeform.export.fabrication import CUT_SPEED
    from freeform.export.sheet import parse_length, parse_physical_size
    from freeform.export.workshop import Physical

    suffix = out.suffix.lower()
    _check_packages(suffix, out)
    mode = _mode(a, suffix)
    physical = None
    if a.physical_size is not None:
        size = parse_physical_size(a.physical_size)
        margin = None if a.sheet_margin is None else parse_length(a.sheet_margin, "--sheet-margin")
        physical = Physical(size, margin, _dpi(a) or 96.0)
    elif a.sheet_margin is not None:
        raise ParameterError("--sheet-margin needs --physical-size (the margin of a sheet)")
    if suffix in (".dxf", ".stl", ".3mf") and physical is None:
        raise ParameterError(
            f"-o {show(str(out))[1:-1]}: give --physical-size WxH (mm, cm or in), the size of "
            "the piece"
        )
    _dpi(a)
    kerf = _workshop_length(a.kerf, "--kerf", physical, mode == "cut" and suffix != ".stl")
    feature = _workshop_length(a.min_feature, "--min-feature", physical, mode == "cut")
    if feature is not None and feature <= 0:
        raise ParameterError("--min-feature: give a width above 0")
    for flag, given in (("--repair", a.repair), ("--overlay", a.overlay is not None)):
        if given and feature is None:
            raise ParameterError(f"{flag} needs --min-feature W")
    overlay = check_output(a.overlay, "--overlay") if a.overlay is not None else None
    if overlay is not None and overlay.suffix.lower() != ".svg":
        raise ParameterError(f"--overlay {show(str(overlay))[1:-1]}: choose a .svg file name")
    report = check_output(a.report, "--report") if a.report is not None else None
    if report is not None and mode == "paint":
        raise ParameterError(
            "--report is for cut, plot and relief files (--svg-mode cut|plot, -o FILE.dxf, "
            "-o FILE.stl)"
        )
    speed = CUT_SPEED if a.cut_speed is None else float(a.cut_speed)
    if not (speed > 0 and speed < 1e6):
        raise ParameterError(f"--cut-speed: {show(a.cut_speed)} is not a speed in mm/s above 0")
    relief = _relief(a) if suffix in (".stl", ".3mf") else None
    return Workshop(
        suffix, mode, physical, kerf or 0.0, feature, a.repair, overlay, report, speed, relief
    )


def _check_packages(suffix: str, out: Path) -> None:
    missing = [m for m in NEEDS.get(suffix, ()) if importlib.util.find_spec(m) is None]
    if missing:
        raise ParameterError(
            f"-o {show(str(out))[1:-1]} needs {' and '.join(missing)}: "
            f"pip install {' '.join(missing)} {INSTALL}"
        )


def _mode(a: argparse.Namespace, suffix: str) -> str:
    """What the file holds: the mode asked for (a DXF: cut unless plot; a relief: cut)."""
    mode = a.svg_mode
    if suffix == ".png" and mode != "paint":
        raise ParameterError(f"--svg-mode {mode}: a PNG is painted; choose -o FILE.svg or .pdf")
    if suffix == ".dxf":
        return "plot" if mode == "plot" else "cut"
    if suffix in (".stl", ".3mf"):
        if mode == "plot":
            raise ParameterError("--svg-mode plot: a relief is built from the cut mode's piece")
        return "cut"
    return mode


def _dpi(a: argparse.Namespace) -> float | None:
    if a.dpi is None:
        return None
    if not (1.0 <= a.dpi <= MAX_DPI):
        raise ParameterError(f"--dpi: {show(a.dpi)} is out of range (1 to {MAX_DPI:g})")
    return float(a.dpi)


def _workshop_length(text, flag: str, physical, applies: bool) -> float | None:
    """A length that only a cut file on a physical sheet takes."""
    from freeform.export.sheet import parse_length

    if text is None:
        return None
    if not applies:
        raise ParameterError(
            f"{flag} is for cut files (--svg-mode cut with .svg or .pdf, or -o FILE.dxf)"
        )
    if physical is None:
        raise ParameterError(f"{flag} needs --physical-size (its width is in mm of the piece)")
    return parse_length(text, flag)


def _relief(a: argparse.Namespace):
    from freeform.export.relief import Relief
    from freeform.export.sheet import parse_length

    height = parse_length(a.relief_height, "--relief-height")
    if height <= 0:
        raise ParameterError("--relief-height: give a height above 0")
    base = parse_length(a.base, "--base")
    weave = None if a.weave is None else parse_length(a.weave, "--weave")
    if weave is not None and weave >= 2 * height:
        raise ParameterError(f"--weave: {a.weave} is too deep for a height of {height:g} mm")
    return Relief(height, base, weave)


def png_size(ws: Workshop, size: tuple[int, int]) -> tuple[int, int]:
    """A PNG's pixels: the physical size at --dpi (96 by default), else ``--size``."""
    from freeform.cli.values import parse_size

    if ws.physical is None:
        return size
    w, h = ws.physical.size
    dpi = ws.physical.dpi
    return parse_size(f"{max(1, round(w / 25.4 * dpi))}x{max(1, round(h / 25.4 * dpi))}")


# ------------------------------------------------------------------------------ writing ---


def write_workshop(d, look, out: Path, ws: Workshop, size, window) -> list[str]:
    """Write a vector file, a DXF or a relief (and the report and overlay it asks for); the
    lines to print."""
    from freeform.engine.io.atomic import atomic_write
    from freeform.render.style.resolved import resolve_style

    style = resolve_style(look, d.structure)
    if ws.mode == "paint":  # an SVG or a PDF of the picture
        from freeform.export.svg import design_svg

        if ws.suffix == ".pdf" and style.look.tile:
            raise ParameterError("--tile: a PDF cannot hold the tile's pattern; write an SVG")
        svg = design_svg(d, style, size, window=window, physical=ws.physical)
        atomic_write(out, _pdf(svg) if ws.suffix == ".pdf" else svg)
        return []
    if ws.mode == "plot":
        return _write_plot(d, style, out, ws, size, window)
    return _write_cut(d, style, out, ws, size, window)


def _pdf(svg: str) -> bytes:
    from freeform.export.pdf import svg_pdf

    return svg_pdf(svg)


def _write_plot(d, style, out: Path, ws: Workshop, size, window) -> list[str]:
    from freeform.engine.io.atomic import atomic_write
    from freeform.export.plotter import linework_stats
    from freeform.export.workshop import design_linework, linework_sheet

    lw = design_linework(d, style, "plot", window)
    sheet = linework_sheet(lw, style.look, size, ws.physical)
    _write_linework(out, ws, lw, sheet, "plot")
    stats = linework_stats(lw)
    unit = sheet.unit
    line = (
        f"plot: {stats.strokes} strokes, {stats.pen_down * sheet.scale:.0f} {unit} drawn, "
        f"{stats.pen_up * sheet.scale:.0f} {unit} pen-up"
    )
    if ws.report is not None:
        data = {
            "unit": unit,
            "sheet": [sheet.width, sheet.height],
            "strokes": stats.strokes,
            "pen_down": round(stats.pen_down * sheet.scale, 3),
            "pen_up": round(stats.pen_up * sheet.scale, 3),
        }
        atomic_write(ws.report, json.dumps(data, indent=1) + "\n")
    return [line]


def _write_cut(d, style, out: Path, ws: Workshop, size, window) -> list[str]:
    """A cut file (or a relief): the plan, its sheet, the feature check and its repair, the
    islands, the kerf, the file, the report and the overlay."""
    from freeform.engine.io.atomic import atomic_write
    from freeform.export import fabrication as fab
    from freeform.export.cut import cut_plan
    from freeform.export.linework import cut_linework
    from freeform.export.workshop import linework_sheet

    plan = cut_plan(d, style, window)
    sheet = linework_sheet(cut_linework(plan), style.look, size, ws.physical)
    lines = []
    check = None
    if ws.min_feature is not None:
        check = fab.feature_check(plan, ws.min_feature, sheet)
        lines.append(check.line(sheet.unit))
        if ws.repair and not check.ok:
            plan = fab.repair(plan, ws.min_feature, sheet.scale)
            check = fab.feature_check(plan, ws.min_feature, sheet)
            lines.append("repaired: " + check.line(sheet.unit))
    islands = fab.islands(plan)
    if islands or plan.framed:
        lines.append(
            f"islands: {islands}"
            + (" (pieces the frame does not hold: they fall out)" if islands else "")
        )
    if ws.overlay is not None:
        atomic_write(ws.overlay, fab.overlay_svg(cut_linework(plan), sheet, check))
    if ws.relief is not None:
        return lines + _write_relief(d, style, out, ws, sheet, plan, window)
    closed = fab.closed_by_kerf(plan, ws.kerf, sheet.scale)
    if closed:
        print(
            f"freeform: warning: --kerf {ws.kerf:g}: {closed} "
            f"{'hole is' if closed == 1 else 'holes are'} narrower than the kerf and will not "
            f"be cut (--min-feature {ws.kerf:g} finds {'it' if closed == 1 else 'them'})",
            file=sys.stderr,
        )
    lw = cut_linework(fab.kerf_plan(plan, ws.kerf, sheet.scale))
    _write_linework(out, ws, lw, sheet, "cut")
    if ws.report is not None:
        data = fab.report(plan, lw, sheet, ws.kerf, ws.speed, check)
        atomic_write(ws.report, json.dumps(data, indent=1) + "\n")
    return lines


def _write_linework(out: Path, ws: Workshop, lw, sheet, mode: str) -> None:
    from freeform.engine.io.atomic import atomic_write
    from freeform.export.linework import linework_svg

    if ws.suffix == ".dxf":
        from freeform.export.dxf import linework_dxf

        atomic_write(out, linework_dxf(lw, sheet))
        return
    svg = linework_svg(lw, sheet, f"freeform rosettes: {mode}")
    atomic_write(out, _pdf(svg) if ws.suffix == ".pdf" else svg)


def _write_relief(d, style, out: Path, ws: Workshop, sheet, plan, window) -> list[str]:
    from freeform.engine.io.atomic import atomic_write
    from freeform.export.relief import relief_bytes, relief_mesh

    mesh = relief_mesh(d, style, sheet, ws.relief, plan, window)
    atomic_write(out, relief_bytes(mesh, ws.suffix))
    x, y, z = mesh.extents
    line = (
        f"relief: {x:.1f} × {y:.1f} × {z:.2f} mm, {mesh.volume / 1000:.2f} cm³, "
        f"{len(mesh.faces)} triangles, watertight: {'yes' if mesh.is_watertight else 'no'}"
    )
    if ws.report is not None:
        data = {
            "unit": "mm",
            "size": [round(float(v), 3) for v in mesh.extents],
            "volume": round(float(mesh.volume), 3),
            "band_area": round(plan.material.area * sheet.scale**2, 3),
            "triangles": len(mesh.faces),
            "watertight": bool(mesh.is_watertight),
        }
        atomic_write(ws.report, json.dumps(data, indent=1) + "\n")
    return [line]


__all__ = [
    "SUFFIXES",
    "Workshop",
    "add_workshop_options",
    "png_size",
    "workshop_from_args",
    "write_workshop",
]
