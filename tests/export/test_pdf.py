"""The PDF writer (``export.pdf``), read back by pypdf: one page at the physical size, the
outlines as vector paths with hairline widths; rasterised by poppler (where installed), thin
lines, not a black area."""

from __future__ import annotations

import io
import re
import shutil
import subprocess

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design
from freeform.export.svg import design_svg
from freeform.export.workshop import Physical
from freeform.render.style.look import Look

pypdf = pytest.importorskip("pypdf")
pytest.importorskip("reportlab")

PT_PER_MM = 72.0 / 25.4


@pytest.fixture(scope="module")
def design():
    return build_design(delaunay(60, 8, "blue"))


def _pdf(design, look, mode, size) -> tuple[str, bytes]:
    from freeform.export.pdf import svg_pdf

    svg = design_svg(design, look, mode=mode, physical=Physical(size))
    return svg, svg_pdf(svg)


@pytest.mark.parametrize("mode", ["cut", "paint"])
def test_one_page_at_the_physical_size(design, mode) -> None:
    look = Look(style="interlaced", finish="frame", frame="rect")
    svg, pdf = _pdf(design, look, mode, (400.0, 300.0))
    reader = pypdf.PdfReader(io.BytesIO(pdf))
    assert len(reader.pages) == 1
    box = reader.pages[0].mediabox
    assert np.isclose(float(box.width), 400.0 * PT_PER_MM, rtol=1e-5)
    assert np.isclose(float(box.height), 300.0 * PT_PER_MM, rtol=1e-5)
    ops = reader.pages[0].get_contents().get_data().decode("latin-1")
    # the SVG's paths as vector paths, every straight segment one of them (the paint mode's
    # rectangles too: the background's)
    lines = len(re.findall(r" l\b", ops))
    assert lines >= svg.count("L") > 200
    if mode == "cut":
        assert lines == svg.count("L")
        assert re.search(r"(^|\s)0 w\b", ops)  # PDF's hairline: the thinnest the device draws


@pytest.mark.skipif(shutil.which("pdftoppm") is None, reason="needs poppler's pdftoppm")
def test_poppler_shows_hairlines(design, tmp_path) -> None:
    from PIL import Image
    from scipy.ndimage import binary_erosion

    look = Look(style="interlaced", finish="frame", frame="circle")
    (tmp_path / "cut.pdf").write_bytes(_pdf(design, look, "cut", (400.0, 400.0))[1])
    subprocess.run(
        ["pdftoppm", "-png", "-r", "200", "-singlefile", "cut.pdf", "cut"],
        cwd=tmp_path,
        capture_output=True,
        check=True,
    )
    ink = np.asarray(Image.open(tmp_path / "cut.png").convert("L")) < 250
    assert 0.001 < ink.mean() < 0.1, ink.mean()
    core = binary_erosion(ink, np.ones((5, 5), bool))
    assert core.sum() < 0.01 * ink.sum()
