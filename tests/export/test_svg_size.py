"""An SVG written at ``--size WxH`` is W by H exactly and frames the drawing as the PNG of
that size does (centred, the same margin): rsvg's rendering of it is the PNG, to anti-aliasing."""

from __future__ import annotations

import re
import shutil
import subprocess

import numpy as np
import pytest
from PIL import Image

from freeform.cli.main import main

SMALL = ["--points", "80", "--seed", "3"]


@pytest.mark.parametrize("size", ["1200x1200", "900x500", "400x700"])
def test_an_svg_at_a_size_is_that_size_and_the_pngs_frame(tmp_path, capsys, size) -> None:
    w, h = (int(v) for v in size.split("x"))
    svg, png = tmp_path / "x.svg", tmp_path / "x.png"
    assert main(["render", *SMALL, "--size", size, "-o", str(svg)]) == 0
    head = svg.read_text()[:600]
    assert re.search(rf'width="{w}" height="{h}"', head), head
    vb = [float(v) for v in re.search(r'viewBox="([^"]*)"', head).group(1).split()]
    assert vb[2] / vb[3] == pytest.approx(w / h, rel=1e-5)
    if shutil.which("rsvg-convert") is None:
        return
    assert main(["render", *SMALL, "--size", size, "-o", str(png)]) == 0
    out = tmp_path / "svg.png"
    subprocess.run(["rsvg-convert", str(svg), "-o", str(out)], check=True)
    a = np.asarray(Image.open(png).convert("RGB")).astype(int)
    b = np.asarray(Image.open(out).convert("RGB")).astype(int)
    assert a.shape == b.shape == (h, w, 3)
    # the same picture: differences only along anti-aliased edges
    diff = np.abs(a - b).max(axis=-1)
    assert diff.mean() < 4 and (diff > 128).mean() < 0.01, (diff.mean(), (diff > 128).mean())
    # control: the drawing shifted by a few pixels is a different picture
    assert np.abs(a - np.roll(b, 4, axis=1)).max(axis=-1).mean() > 2 * diff.mean()
