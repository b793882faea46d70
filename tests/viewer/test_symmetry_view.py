"""``freeform view --symmetry``: the panel shows the option, and the window draws the design
with its mirror (a d6 medallion's horizontal mirror is the picture's)."""

from __future__ import annotations

import numpy as np
from viewer_support import read

#: lines: interlacing is no mirror's (a mirror turns every crossing's over and under round)
SIZE = ["--size", "320x320", "--style", "lines"]


def _flip_difference(img: np.ndarray) -> float:
    """Mean difference of the picture and its mirror image top to bottom (grey levels)."""
    a = img.astype(int)
    return float(np.abs(a - a[::-1]).max(axis=2).mean())


def test_a_symmetric_design_in_the_window(view, tmp_path):
    r = view(
        "--symmetry", "d6", "--points", "150", *SIZE, "--frames", "2", "--screenshot", "ui.png"
    )
    assert r.returncode == 0, r.stderr  # the panel drew its symmetry widgets
    r = view(
        "--symmetry",
        "d6",
        "--points",
        "150",
        *SIZE,
        "--no-ui",
        "--frames",
        "2",
        "--screenshot",
        "d6.png",
    )
    assert r.returncode == 0, r.stderr
    r = view("--points", "150", *SIZE, "--no-ui", "--frames", "2", "--screenshot", "plain.png")
    assert r.returncode == 0, r.stderr
    mirrored, plain = (
        _flip_difference(read(tmp_path / "d6.png")),
        _flip_difference(read(tmp_path / "plain.png")),
    )
    assert mirrored < 0.2 * plain, (mirrored, plain)


def test_the_panel_offers_the_wallpaper_groups_for_a_torus(view, tmp_path):
    from freeform.engine.complex.wallpaper import WALLPAPER_GROUPS
    from freeform.viewer.panel import WALLPAPER_KINDS

    assert WALLPAPER_KINDS == ("none", *WALLPAPER_GROUPS)
    r = view(
        "--complex",
        "torus-random",
        "--symmetry",
        "p6m",
        "--points",
        "120",
        *SIZE,
        "--frames",
        "2",
        "--screenshot",
        "p6m.png",
    )
    assert r.returncode == 0, r.stderr  # the panel drew its wallpaper menu
