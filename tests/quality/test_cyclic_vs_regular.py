"""The §7 cyclic-versus-regular experiment (quality/experiment.py) on a packing it does not use."""

from freeform.quality.experiment import cyclic_vs_regular


def test_regular_polygons_lose_to_cyclic_ones_on_a_fresh_packing():
    row = cyclic_vs_regular(250, "uniform", 11)
    assert row["pentagons"] > 0
    assert 0 < row["cyclic_error"] < 0.05
    assert row["regular_error"] > 2 * row["cyclic_error"]
    assert row["cyclic_non_convex"] == 0
    assert 0 < row["star_deviation"] < 0.05
