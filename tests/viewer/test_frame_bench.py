"""The ``frame`` section of ``freeform bench`` (viewer/bench/headless.py) and ``--gpu``: the
viewer's per-frame GPU work, headless, per size and samples. What the rows mean is checked
(keys, sizes, samples, the renderer named, one row per part), never how fast anything is."""

from __future__ import annotations

from freeform.bench.run import sections
from freeform.viewer.bench import headless
from freeform.viewer.bench.headless import bench_frame, format_frame
from freeform.viewer.bench.sections import SECTIONS

KEYS = {"part", "rosettes", "size", "frames", "ms_median", "ms_p99", "drawing", "msaa"}


def test_the_rows_name_their_size_samples_and_renderer(ctx) -> None:
    rows = bench_frame(quick=True, ctx=ctx)
    assert isinstance(rows, list), rows
    want = [
        (f"{w}x{h}", s, part)
        for w, h in headless.SIZES[True]
        for s in headless.SAMPLES
        for part in ("update+upload", "pattern draw")
    ]
    got = [(r["size"], r["samples"], r["part"]) for r in rows]
    # samples as drawn: 4 where the context multisamples at all (llvmpipe does)
    assert [(a, min(s, 4), p) for a, s, p in got] == want
    for r in rows:
        assert set(r) == KEYS | {"samples", "renderer"}
        assert r["msaa"] == r["samples"] and r["renderer"] == ctx.info["GL_RENDERER"]
        assert r["frames"] == headless.FRAMES[True] and r["ms_median"] > 0
    table = format_frame(rows)
    assert table[0].startswith("headless frame (") and len(table) == 2 + len(want) // 2


def test_gpu_runs_the_frame_rows_alone(monkeypatch) -> None:
    import freeform.bench.run as run

    seen = []
    monkeypatch.setattr(run, "measure", lambda chosen, quick: seen.extend(chosen) or {})
    monkeypatch.setattr(run, "report", lambda chosen, res: "")
    assert run.run_bench(True, None, SECTIONS, ("frame", "viewer")) == 0
    assert [s.name for s in seen] == ["viewer", "frame"]
    assert "frame" in [s.name for s in sections(SECTIONS)]
