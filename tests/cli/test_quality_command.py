"""`freeform quality`: the sweep table, JSON and plot, per-polygon τ, and its errors."""

import json

import numpy as np
import pytest

from freeform.cli.main import main
from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_structure, evaluate
from freeform.engine.params import Params
from freeform.engine.quality.deviation import sweep_offset

from helpers import listed


def zabrodsky(z: np.ndarray, normalisation: str = "rms") -> float:
    """The deviation of polygon z (n,) complex from the regular n-gon, by brute force: the
    least-squares fit of c + a ω^j (numpy's lstsq, no Fourier transform), its mean squared
    residual over the mean (rms) or largest (max) squared distance from the centroid."""
    n = len(z)
    basis = np.stack([np.ones(n), np.exp(2j * np.pi * np.arange(n) / n)], axis=1)
    coef = np.linalg.lstsq(basis, z, rcond=None)[0]
    residual = np.mean(np.abs(z - basis @ coef) ** 2)
    r2 = np.abs(z - z.mean()) ** 2
    return float(residual / (r2.mean() if normalisation == "rms" else r2.max()))


def pentagon_error(polygons: list[dict], normalisation: str = "rms") -> float:
    """The design error (paper §8): the mean deviation of the drawn pentagons of a design's
    polygons (``Design.polygons()`` or a design file's ``polygons``)."""
    return float(
        np.mean(
            [
                zabrodsky(np.array([complex(x, y) for x, y in p["points"]]), normalisation)
                for p in polygons
                if p["kind"] == "pentagon"
            ]
        )
    )


def test_the_brute_force_deviation_is_that_of_the_definition():
    """Control: 0 for a regular pentagon at any place, size and turn; a 2 × 1 rectangle is
    0.1 (rms) and, its vertices all at the largest distance, 0.1 (max) too; a kite is less
    deviant by max than by rms."""
    ring = np.exp(2j * np.pi * np.arange(5) / 5)
    assert zabrodsky(3 + 1j + 0.5j * ring) == pytest.approx(0, abs=1e-15)
    rect = np.array([0, 2, 2 + 1j, 1j])
    assert zabrodsky(rect) == pytest.approx(0.1) and zabrodsky(rect, "max") == pytest.approx(0.1)
    kite = np.array([0, 1, 3j, -1])
    assert zabrodsky(kite, "max") < zabrodsky(kite) < 1


def test_sweep_json_matches_the_designs_and_the_plot_is_written(tmp_path, capsys):
    out, plot = tmp_path / "q.json", tmp_path / "q.png"
    argv = ["quality", "--points", "160", "--seed", "4", "--tau-sweep", "0.7:0.9:0.05"]
    assert main([*argv, "--json", str(out), "-o", str(plot)]) == 0
    data = json.loads(out.read_text())
    assert np.allclose(data["tau"], [0.7, 0.75, 0.8, 0.85, 0.9])
    # each τ's error and fallback count from the design at that τ: its pentagons measured by
    # brute force, its motifs' fallback count (not the sweep's own pass over the patch)
    s = build_structure(delaunay(160, 4))
    designs = [evaluate(s, Params(tau=t)) for t in data["tau"]]
    assert np.allclose(data["error"], [pentagon_error(d.polygons()) for d in designs], rtol=1e-9)
    assert data["broken_fillers"] == [d.geometry.broken_fillers for d in designs]
    assert data["best"]["tau"] == pytest.approx(0.8)
    assert data["best"]["tau"] == data["tau"][int(np.argmin(data["error"]))]
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text = capsys.readouterr().out
    assert "best τ = 0.8000" in text and "← least" in text


def test_auto_and_offset_are_reported(tmp_path, capsys):
    out = tmp_path / "q.json"
    argv = ["quality", "--points", "160", "--seed", "3", "--sampler", "uniform", "--tau", "auto"]
    assert main([*argv, "--offset-sweep", "0.1:0.3:0.1", "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    auto = data["auto"]
    assert auto["error"] <= auto["error_start"] == pytest.approx(data["at_tau"]["error"])
    assert auto["broken_fillers_start"] == data["at_tau"]["broken_fillers"]
    off = data["offset"]
    assert np.allclose(off["d_over_r"], [0.1, 0.2, 0.3])
    s = build_structure(delaunay(160, 3, "uniform"))
    r = float(np.median(s.packing.radii[s.kept]))
    assert off["r_median"] == pytest.approx(r, rel=1e-12)
    ref = sweep_offset(s, r * np.array([0.1, 0.2, 0.3]))
    assert np.allclose(off["error"], ref.error, rtol=1e-12)
    assert off["best"]["error"] == pytest.approx(min(off["error"]), rel=1e-12)
    assert data["tau"] == [] and data["error"] == []  # no --tau-sweep
    assert "per-polygon τ" in capsys.readouterr().out


@pytest.mark.parametrize(
    "extra,names",
    [
        (["--tau-sweep", "0.9:0.7:0.1"], "--tau-sweep: need A ≤ B"),
        (["--tau-sweep", "0.5:1.5:0.1"], "--tau-sweep: values must lie in"),
        (["--tau-sweep", "x"], "--tau-sweep: expected A:B:STEP"),
        (["-o", "plot.png"], "give --tau-sweep"),
        (["--tau", "often"], "--tau: expected a number or auto (got 'often')"),
    ],
)
def test_bad_options_are_one_line_errors(extra, names, capsys):
    assert main(["quality", "--points", "60", *extra]) == 2
    err = capsys.readouterr().err
    assert err.startswith("freeform: error:") and err.count("\n") == 1
    assert names in err and "Traceback" not in err


def test_smoothness_weight_reaches_the_optimiser(tmp_path):
    out = tmp_path / "q.json"
    argv = ["quality", "--points", "160", "--sampler", "uniform", "--tau", "auto"]
    assert main([*argv, "--smooth", "10", "--json", str(out)]) == 0
    tight = json.loads(out.read_text())["auto"]
    assert main([*argv, "--smooth", "0", "--json", str(out)]) == 0
    loose = json.loads(out.read_text())["auto"]
    assert tight["smooth"] == 10 and loose["smooth"] == 0
    assert tight["step_rms"] < loose["step_rms"] and tight["error"] >= loose["error"]


def test_max_normalisation_sweep(tmp_path):
    out, design = tmp_path / "q.json", tmp_path / "d.json"
    argv = ["--points", "120", "--seed", "6"]
    assert (
        main(
            [
                "quality",
                *argv,
                "--tau-sweep",
                "0.75:0.75:0.1",
                "--normalisation",
                "max",
                "--json",
                str(out),
            ]
        )
        == 0
    )
    assert main(["export", *argv, "--tau", "0.75", "--with-geometry", "-o", str(design)]) == 0
    polygons = listed(json.loads(design.read_text()))["polygons"]
    data = json.loads(out.read_text())
    assert data["measure"]["normalisation"] == "max"
    # the design file rounds coordinates to ROUND_REL (1e-9) of the design's size; the
    # deviation, a ratio of squared distances on unit-sized polygons, moves by about that much
    assert data["error"][0] == pytest.approx(pentagon_error(polygons, "max"), rel=1e-6)
    assert pentagon_error(polygons, "max") < pentagon_error(polygons) * (1 - 1e-3)
