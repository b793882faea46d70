"""The benchmark helper runs and reports numbers (no timing assertions)."""

from __future__ import annotations

from freeform.bench.render import bench_lines, synthetic_segments


def test_bench_reports_fps(ctx) -> None:
    (result,) = bench_lines(counts=(300,), size=(64, 48), frames=2, ctx=ctx)
    assert result["segments"] == 300 and result["size"] == [64, 48]
    assert result["fps"] > 0 and result["fps_readback"] > 0 and result["renderer"]


def test_synthetic_segments_fill_the_frame() -> None:
    seg = synthetic_segments(1000, (200, 100), seed=1)
    assert seg.shape == (1000, 4)
    assert abs(seg[:, 0]).max() < 110 and abs(seg[:, 1]).max() < 60


def test_bench_designs_reports_every_style_and_mode(ctx) -> None:
    from freeform.bench.render import bench_designs

    rows = bench_designs(quick=True, size=(64, 36), frames=2, ctx=ctx)
    assert {(r["style"], r["mode"]) for r in rows} == {
        (s, m) for s in ("lines", "filled", "interlaced") for m in ("draw", "update+upload+draw")
    }
    for r in rows:
        assert r["fps"] > 0 and r["size"] == [64, 36] and r["rosettes"] > 10
        assert 0 < r["instances"] < r["segments"]
        assert (r["triangles"] > 0) == (r["style"] != "lines")
