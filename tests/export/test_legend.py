"""``--legend``: the colours of ``--color-by order|size`` named in the picture's corner, in the
PNG (the swatches' colours are there) and in the SVG (a layer of swatches and labels); refused
with the reason for any other colouring."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.cli.main import main
from freeform.render import read_png
from freeform.render.scene.records import rgba
from freeform.render.style.palettes import PALETTES, ramp


def test_the_svg_legend_names_every_order_in_its_colour(tmp_path):
    out = tmp_path / "l.svg"
    assert (
        main(["render", "--points", "200", "--color-by", "order", "--legend", "-o", str(out)]) == 0
    )
    text = out.read_text()
    assert '<g id="legend"' in text
    labels = [t.split("</text>")[0].rsplit(">", 1)[1] for t in text.split("<text")[1:]]
    orders = [int(t.split()[1]) for t in labels]
    assert orders == sorted(orders) and len(orders) > 2
    for colour in ramp(PALETTES["ivory-indigo"], len(orders)):
        assert f'fill="{colour}"' in text


def test_the_png_legend_holds_its_swatches(tmp_path, gl_session):
    out, plain = tmp_path / "l.png", tmp_path / "p.png"
    args = ["render", "--points", "200", "--color-by", "size", "--size", "400x400"]
    assert main([*args, "--legend", "-o", str(out)]) == 0
    assert main([*args, "-o", str(plain)]) == 0
    a, b = read_png(out), read_png(plain)
    assert a.shape == b.shape
    corner = (slice(0, 120), slice(0, 160))
    assert not np.array_equal(a[corner], b[corner])  # the legend is there
    assert np.array_equal(a[200:, 200:], b[200:, 200:])  # and nowhere else
    first = np.array(rgba(ramp(PALETTES["ivory-indigo"], 2)[0])[:3]) * 255
    assert (np.abs(a[corner][..., :3].astype(float) - first).max(axis=-1) < 2).sum() > 20


@pytest.mark.parametrize("by", ["kind", "parity"])
def test_a_legend_of_another_colouring_is_refused(tmp_path, capsys, by):
    out = tmp_path / "x.png"
    assert main(["render", "--color-by", by, "--legend", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "--legend" in err and "--color-by order or size" in err and not out.exists()


def test_a_png_with_a_legend_records_its_dpi(tmp_path, gl_session):
    """The legend's PNG is written from memory, by another writer than the tiled one: it
    keeps the resolution --dpi asks for."""
    from PIL import Image

    out = tmp_path / "l.png"
    args = ["render", "--points", "200", "--color-by", "order", "--legend", "--dpi", "150"]
    assert main([*args, "--size", "300x300", "-o", str(out)]) == 0
    with Image.open(out) as im:
        assert im.info["dpi"] == pytest.approx((150, 150), abs=0.05)  # whole pixels a metre
