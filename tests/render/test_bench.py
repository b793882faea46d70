"""The benchmark helper runs and reports numbers (no timing assertions)."""

from __future__ import annotations

from freeform.render.bench import bench_lines, synthetic_segments


def test_bench_reports_fps(ctx) -> None:
    (result,) = bench_lines(counts=(300,), size=(64, 48), frames=2, ctx=ctx)
    assert result["segments"] == 300 and result["size"] == [64, 48]
    assert result["fps"] > 0 and result["fps_readback"] > 0 and result["renderer"]


def test_synthetic_segments_fill_the_frame() -> None:
    seg = synthetic_segments(1000, (200, 100), seed=1)
    assert seg.shape == (1000, 4)
    assert abs(seg[:, 0]).max() < 110 and abs(seg[:, 1]).max() < 60
