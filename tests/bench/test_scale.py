"""The large-input benchmark rows (freeform/bench_scale.py): the keys the --json contract names,
numbers that are measured (positive, errors within the tolerances), a failing case reported as a
row, not a traceback. No timing assertions."""

from freeform.bench import scale as B
from freeform.engine.tolerances import ANGLE_SUM_TOL, TANGENCY_TOL


def test_pack_row_in_a_subprocess():
    r = B.run_case("pack", 2000)
    assert r["points"] == 2000 and r["solver"] == "newton"
    assert r["seconds"] > 0 and r["peak_mb"] > 10
    assert r["angle_error"] <= ANGLE_SUM_TOL and r["tangency_error"] <= TANGENCY_TOL


def test_structure_row():
    r = B.case_structure(300)
    assert set(r) >= {"rosettes", "seconds", "peak_mb"}
    assert 250 <= r["rosettes"] <= 350 and r["seconds"] > 0 and r["faces"] > r["rosettes"]


def test_designfile_rows():
    recipe, full = B.case_designfile(300)
    for r in (recipe, full):
        assert set(r) >= {"points", "mb", "write_s", "read_s", "with_geometry"}
        assert r["points"] == 300 and r["write_s"] > 0 and r["read_s"] > 0
    assert recipe["with_geometry"] is False and full["with_geometry"] is True
    assert 0 < recipe["mb"] < full["mb"] / 5  # the recipe leaves the derived coordinates out
    assert recipe["segments"] == full["segments"] > 0  # both rebuild the same design


def test_a_failing_case_is_a_row_with_the_reason():
    r = B.run_case("pack", 2)  # fewer than 4 points: the generator refuses
    assert r["case"] == "pack" and "points must be at least 4" in r["error"]


def test_tables_print_every_section():
    rows = {
        "pack": [{"size": 5, "error": "boom"}],
        "structure": [{"size": 5, "error": "boom"}],
        "designfile": [{"size": 5, "error": "boom"}],
    }
    text = "\n".join(B.format_scale(rows))
    assert text.count("boom") == 3
