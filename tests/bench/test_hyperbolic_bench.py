"""The hyperbolic motifs' bench rows (freeform/bench/hyperbolic.py)."""

from __future__ import annotations

from freeform.bench.hyperbolic import bench_hyperbolic, format_hyperbolic


def test_the_rows_report_both_constructions_and_the_geodesic_table():
    rows = bench_hyperbolic(quick=True)
    hyp, euc = rows
    assert hyp["geometry"] == "disk" and euc["geometry"] == "disk-euclidean"
    assert hyp["rosettes"] == euc["rosettes"] > 0 and hyp["points"] == euc["points"]
    assert hyp["table"] > hyp["points"] == euc["table"]  # only the hyperbolic one is subdivided
    assert hyp["broken_fillers"] == euc["broken_fillers"] == 0
    assert hyp["update_ms"] > 0 and "disk-euclidean" in format_hyperbolic(rows)
