"""A periodic SVG holds one period in ``<defs>`` and a ``<use>`` per period (export.svg
``wallpaper_svg``): the uses are the periods that reach the window, the file grows by a few
bytes a period, and its flattened geometry inside the viewport equals the SVG that wrote
every period out (``_drawing_svg`` of the one-window composition)."""

import io

import numpy as np
import pytest
import svgelements as se
from scipy.spatial import cKDTree

from freeform.engine.complex.torus import torus_hex
from freeform.engine.design.planar import build_design
from freeform.export import svg as svgmod
from freeform.render.style.look import Look


@pytest.fixture(scope="module")
def design():
    return build_design(torus_hex((3, 4)))


def _full_svg(design, look) -> str:
    """The SVG as it was before: every period's faces and strands written out."""
    saved = svgmod.wallpaper_svg

    def every_period(design, look, window, f, px_per_world=None):
        comp = svgmod.composition_for(design, look, window)
        layers = svgmod.at_nominal(comp.scene(design).layers, px_per_world)
        return svgmod._drawing_svg(design, look, layers, f, comp.names)

    svgmod.wallpaper_svg = every_period
    try:
        return svgmod.design_svg(design, look, (400, 300))
    finally:
        svgmod.wallpaper_svg = saved


def _shapes(text: str, box) -> dict:
    """Per paint (fill, or stroke and width), the flattened sub-paths (their vertices, in
    viewport units) with a vertex inside the viewport ``box`` (x0, y0, x1, y1), as (centroid,
    vertices) pairs."""
    out: dict = {}
    for el in se.SVG.parse(io.StringIO(text)).elements():
        if not isinstance(el, se.Path):
            continue
        if el.fill is not None and el.fill.value is not None:
            paint = f"fill {el.fill}"
        elif el.stroke is not None and el.stroke.value is not None:
            paint = f"stroke {el.stroke} {el.stroke_width:.4f}"
        else:
            continue
        for sub in el.as_subpaths():
            pts = np.array([(seg.end.x, seg.end.y) for seg in se.Path(sub) if seg.end is not None])
            inside = (pts[:, 0] > box[0]) & (pts[:, 0] < box[2])
            inside &= (pts[:, 1] > box[1]) & (pts[:, 1] < box[3])
            if len(pts) and inside.any():
                out.setdefault(paint, []).append((pts.mean(axis=0), pts))
    return out


def _uses(text: str, layer: str) -> int:
    """The ``<use>`` elements in the group ``layer`` (parsed, not counted in the text)."""
    import xml.etree.ElementTree as ET

    ns = "{http://www.w3.org/2000/svg}"
    root = ET.fromstring(text)
    group = next(g for g in root.iter(f"{ns}g") if g.get("id") == layer)
    return sum(1 for _ in group.iter(f"{ns}use"))


@pytest.mark.parametrize("style", ["interlaced", "filled", "lines"])
def test_the_uses_draw_what_every_period_written_out_drew(design, style):
    look = Look(style=style, periods=(3, 2))
    new, old = svgmod.design_svg(design, look, (400, 300)), _full_svg(design, look)
    assert "<use" in new and "<use" not in old
    box = (0.0, 0.0, 400.0, 300.0)
    a, b = _shapes(new, box), _shapes(old, box)
    assert set(a) == set(b) and a
    for colour in a:
        ca = np.array([c for c, _ in a[colour]])
        cb = np.array([c for c, _ in b[colour]])
        assert len(ca) == len(cb), colour
        dist, match = cKDTree(cb).query(ca)
        assert len(set(match)) == len(ca)  # one to one
        for (_, pa), j in zip(a[colour], match, strict=True):
            pb = b[colour][j][1]
            assert pa.shape == pb.shape and np.abs(pa - pb).max() < 1e-3  # viewport px


def test_one_use_per_period_that_reaches_the_window(design):
    look = Look(style="interlaced", periods=(5, 4))
    text = svgmod.design_svg(design, look)
    lat = design.structure.packing.lattice
    w1, w2 = complex(*lat[0]), complex(*lat[1])
    # brute force: the lattice translations whose period box, grown by the band half-width,
    # meets the window
    from freeform.render.scene.compose import design_window, stroke_style
    from freeform.render.wallpaper.stamped import StampedScene

    window = design_window(design, look)
    x0, y0, x1, y1 = StampedScene(design, look, window).cell
    d = stroke_style(design, look).half_width
    n = 0
    for i in range(-10, 20):
        for j in range(-10, 20):
            t = i * w1 + j * w2
            n += (
                (x1 + d + t.real >= window[0])
                and (x0 - d + t.real <= window[2])
                and (y1 + d + t.imag >= window[1])
                and (y0 - d + t.imag <= window[3])
            )
    assert n >= 20
    for layer in ("wallpaper-faces", "wallpaper-strands"):
        assert _uses(text, layer) == n
    # the file grows by the uses only: one period more costs a few hundred bytes at most
    bigger = svgmod.design_svg(design, Look(style="interlaced", periods=(6, 4)))
    per_period = (len(bigger) - len(text)) / max(1, bigger.count("<use") - text.count("<use"))
    assert 0 < per_period < 120


def test_the_strand_groups_are_in_the_period(design):
    """An editor sees one group per strand of the period (``strand-S``) in ``<defs>``; every
    period is a clone of the period's strands."""
    from freeform.render.wallpaper.stamped import period_wallpaper

    text = svgmod.design_svg(design, Look(style="interlaced", periods=(3, 2)))
    defs = text[text.index("<defs>") : text.index("</defs>")]
    net = period_wallpaper(design.structure)[1]
    ids = {f'id="strand-{s}"' for s in range(len(net.ptr) - 1)}
    assert sum(i in defs for i in ids) == len(ids)
    assert text.count('class="strand"') == len(ids)  # written once, not once a period


def test_a_painted_svg_wallpaper_is_not_held_to_the_circle_limit(tmp_path, capsys):
    """12x12 = 144 circles a period, 40x40 periods: 230,400 circles, over ``periodic_circles``:
    a cut SVG (every period's outlines) is refused in one line before anything is drawn, a
    painted one (one period and its uses) is written."""
    from freeform.cli.main import main
    from freeform.engine.limits import limit

    assert 144 * 40 * 40 > limit("periodic_circles")
    base = ["render", "--complex", "torus-hex", "--grid", "12x12", "--periods", "40x40"]
    cut = tmp_path / "cut.svg"
    assert main([*base, "--svg-mode", "cut", "-o", str(cut)]) == 2
    err = capsys.readouterr().err.strip()
    assert "cut SVG" in err and len(err.splitlines()) == 1 and not cut.exists()
    paint = tmp_path / "paint.svg"
    assert main([*base, "-o", str(paint)]) == 0
    text = paint.read_text()
    assert text.count("<use") >= 2 * 40 * 40 and len(text) < 2_000_000
