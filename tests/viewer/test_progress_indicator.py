"""The progress indicator follows a build's engine stages (``drive.py progress``, in a window):
what the render thread copied from the builder each frame names the stages in order, with
their counts, and the bar only moves forward."""

from __future__ import annotations

from viewer_support import SMALL

from freeform.viewer.builder import STAGES

ENGINE_ORDER = ["complex", "radii", "layout", "patch", "motifs", "strands"]


def test_the_indicator_shows_each_engine_stage_while_a_design_builds(drive):
    args = [*SMALL, "--size", "480x320", "--frames", "5000", "--no-vsync"]
    _, rec = drive("progress", *args)
    assert rec["status"] == 0
    running = [(stage, frac) for run, stage, frac in rec["frames"] if run]
    assert len(running) >= 10, rec["frames"][:20]
    # each frame's text is a builder step, then (once the engine reports) its stage and count
    steps = {name for name, _ in STAGES}
    assert all(stage.split(":")[0] in steps for stage, _ in running), running
    seen = []
    for stage, _ in running:
        parts = stage.split(": ")
        if len(parts) > 1 and (not seen or seen[-1] != parts[1]):
            seen.append(parts[1])
    # every stage lasts several frames (the listener holds each report): all are seen, in order
    assert seen == ENGINE_ORDER, seen
    assert any(s.startswith("building motifs: strands: ") and "/3 passes" in s for s, _ in running)
    fractions = [f for _, f in running]
    assert fractions == sorted(fractions) and fractions[-1] > fractions[0]
    assert not rec["frames"][-1][0]  # and it went away when the build was done
