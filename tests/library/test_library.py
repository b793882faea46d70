"""The library's front door (freeform/library): cheap to import, names found by tab
completion, errors that name the parameter, geometry as numpy arrays of the documented shapes,
cheap variants that reuse the structure, and short reprs."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import freeform as ff


@pytest.fixture(scope="module")
def d():
    return ff.design(points=200, seed=2)


def test_importing_the_package_loads_neither_numpy_nor_the_engine():
    code = "import sys, freeform; print('numpy' in sys.modules, 'freeform.engine' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


def test_every_public_name_is_listed_and_documented():
    assert set(ff.__all__) <= set(dir(ff))
    for name in ff.__all__:
        obj = getattr(ff, name)
        assert obj.__doc__ and obj.__doc__.strip(), name
    with pytest.raises(AttributeError):
        ff.no_such_name  # noqa: B018


def test_the_packages_give_the_names_their_modules_hold():
    """``freeform`` and ``freeform.render`` list the names that ``freeform.library`` and
    ``freeform.render.public`` import on first use: the same lists, each name there."""
    import freeform.library as library
    import freeform.render as render
    import freeform.render.public as public

    assert sorted(ff.__all__) == sorted(library.__all__)
    assert sorted(render.__all__) == sorted(public.__all__)
    for package, module in ((ff, library), (render, public)):
        assert all(getattr(package, n) is getattr(module, n) for n in package.__all__)
        assert set(package.__all__) <= set(dir(package))


def test_design_shows_every_option_to_help_and_completion():
    import inspect
    from dataclasses import fields

    shown = inspect.signature(ff.design).parameters
    for record in (ff.Source, ff.Params, ff.Look):
        assert {f.name for f in fields(record)} <= set(shown), record.__name__
    assert shown["tau"].default == 0.8 and shown["points"].default == 300
    assert shown["boundary"].default == "formula"  # the parameter's, not the region mask's


def test_boundary_reaches_the_packing_and_the_region_mask():
    d = ff.design(points=60, boundary="shape")
    assert d.params.boundary == "shape" and d.source.boundary == "shape"


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda: ff.Params(tau=1.5), "tau must be strictly between 0.5 and 0.95"),
        (lambda: ff.Params(theta_deg=95.0), "theta_deg must be strictly between 36 and 90"),
        (lambda: ff.Look(style="foo"), "style: 'foo' is not one of"),
        (
            lambda: ff.design(style="line"),
            "is not one of lines, filled, interlaced, deviation; did",
        ),
        (
            lambda: ff.design(solver="newtn"),
            "solver: 'newtn' is not one of newton, cs; did you mean",
        ),
        (lambda: ff.Look(outline=0.5), "outline (0.5) must not exceed band_width"),
        (lambda: ff.design(tau=1.5), "tau must be"),
        (lambda: ff.design(pionts=30), "unknown option 'pionts'; did you mean points"),
        (lambda: ff.design(complex="delauny"), "did you mean delaunay"),
        (lambda: ff.design(points=10**9), "points: 1,000,000,000 is over the limit"),
        (lambda: ff.design(grid="3by4", complex="hex"), "grid: expected 'WxH'"),
    ],
)
def test_errors_name_the_parameter_not_a_flag(make, message):
    with pytest.raises(ff.ParameterError) as e:
        make()
    assert message in str(e.value) and "--" not in str(e.value)


def test_the_geometry_is_arrays_of_the_documented_shapes(d):
    r = d.rosettes
    assert r.dtype.names == ("vertex", "order", "center", "radius")
    assert r["center"].shape == (len(r), 2) and len(r) == int(d.engine.kept.sum())
    assert not r.flags.writeable
    s = d.strands
    assert s.points.shape == (s.ptr[-1], 2) and len(s.closed) == len(s) == len(s.ptr) - 1
    assert np.array_equal(s[0], s.points[s.ptr[0] : s.ptr[1]])
    c = d.crossings
    assert c["over"].shape == (len(c), 2)
    for row in c[:20]:  # each crossing is a point of both its strands
        for which in ("over", "under"):
            strand, k = row[which]
            assert np.allclose(s[strand][k], row["point"])
    f, p = d.faces, d.polygons
    assert set(f.kind) <= {"star", "petal", "other"} and set(f.parity) <= {0, 1}
    assert np.count_nonzero(p.kind == "cyclic") == len(r)
    assert set(p.vertex[p.kind == "cyclic"]) == set(r["vertex"])
    assert d.segments.shape == (len(d.engine.segments), 4)


def test_a_variant_reuses_the_structure(d):
    v = d.with_params(tau=0.7, theta_deg=60)
    assert v.engine.structure is d.engine.structure  # coordinates only
    assert v.params.tau == 0.7 and v.params.theta_deg == 60 and d.params.tau == 0.8
    assert not np.allclose(v.segments, d.segments)
    again = d.with_params(layers=3)
    assert again.engine.structure.packing is d.engine.structure.packing  # the packing kept
    with pytest.raises(ff.ParameterError, match="unknown parameter 'tua'; did you mean tau"):
        d.with_params(tua=0.7)


def test_the_reprs_are_short(d):
    text = repr(d)
    assert text.startswith("<Design: ") and len(text) < 100
    orders = np.unique(d.rosettes["order"])
    assert f"orders {orders[0]}–{orders[-1]}, τ 0.8, θ 72°" in text
    assert repr(d.model).startswith("<Model: ") and len(repr(d.model)) < 100
    hexd = ff.design("hex", grid=(6, 6))
    assert "order 12," in repr(hexd)  # one order: no plural


def test_render_save_and_notebook_pictures(d, tmp_path, gl_session):
    img = d.render(size=(120, 90), style="filled")
    assert img.shape == (90, 120, 4) and img.dtype == np.uint8
    assert d._repr_png_().startswith(b"\x89PNG")
    assert d._repr_svg_().lstrip().startswith("<?xml")
    for name in ("a.png", "a.svg", "a.json", "a.json.gz"):
        assert d.save(tmp_path / name, size=100).stat().st_size > 0
    back = ff.load(tmp_path / "a.json")
    assert np.abs(back.segments - d.segments).max() < 1e-9 * np.ptp(d.segments)
    with pytest.raises(ff.ParameterError, match="save writes .png, .svg, .json"):
        d.save(tmp_path / "a.bmp")
