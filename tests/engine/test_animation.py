"""Animation of τ and θ: smooth waveforms, independent motions, the same motion for the same
seed and time."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from freeform.engine.animation import (
    EXHIBITION_ANIMATION,
    WAVEFORMS,
    Animation,
    Motion,
    phases,
    sample,
    sample_motion,
    waveform,
)
from freeform.engine.errors import ParameterError
from freeform.engine.params import Params


@pytest.mark.parametrize("name", WAVEFORMS)
def test_waveform_spans_zero_to_one_and_is_smooth_across_the_period(name):
    u = np.linspace(0.0, 1.0, 2001)
    w = np.array([waveform(name, x) for x in u])
    assert w.min() == pytest.approx(0.0, abs=1e-12) and w.max() == pytest.approx(1.0, abs=1e-9)
    assert waveform(name, 0.0) == pytest.approx(waveform(name, 1.0), abs=1e-12)
    # first differences stay small everywhere, also across u = 1 → 0 (no kink or jump)
    h = 1e-4
    slopes = [(waveform(name, x + h) - waveform(name, x - h)) / (2 * h) for x in (0.0, 1.0, 0.5)]
    assert slopes[0] == pytest.approx(slopes[1], abs=1e-6)
    assert abs(slopes[0]) < 1e-3  # rests at the ends of the range
    assert np.abs(np.diff(w)).max() < 0.01


def test_unknown_waveform_is_a_parameter_error():
    with pytest.raises(ParameterError, match="waveform"):
        waveform("square", 0.3)


def test_same_seed_and_time_give_the_same_parameters():
    anim, base = Animation(), Params()
    a = sample(anim, 7, 12.345, base)
    b = sample(anim, 7, 12.345, base)
    assert (a.tau, a.theta_deg) == (b.tau, b.theta_deg)
    c = sample(anim, 8, 12.345, base)
    assert (a.tau, a.theta_deg) != (c.tau, c.theta_deg)  # another seed, another phase
    assert phases(7) == phases(7) and phases(7) != phases(8)


def test_tau_and_theta_move_independently_within_their_ranges():
    anim = Animation(
        tau=Motion(lo=0.72, hi=0.88, period_s=10.0),
        theta_deg=Motion(lo=60.0, hi=80.0, period_s=7.0),
    )
    ts = np.linspace(0.0, 70.0, 701)
    vals = np.array([(p.tau, p.theta_deg) for p in (sample(anim, 1, t, Params()) for t in ts)])
    assert vals[:, 0].min() >= 0.72 - 1e-12 and vals[:, 0].max() <= 0.88 + 1e-12
    assert vals[:, 1].min() >= 60.0 - 1e-12 and vals[:, 1].max() <= 80.0 + 1e-12
    # each repeats with its own period, the other does not
    t0 = 3.3
    p0, p10, p7 = (sample(anim, 1, t, Params()) for t in (t0, t0 + 10.0, t0 + 7.0))
    assert p10.tau == pytest.approx(p0.tau, abs=1e-12)
    assert p10.theta_deg != pytest.approx(p0.theta_deg, abs=1e-6)
    assert p7.theta_deg == pytest.approx(p0.theta_deg, abs=1e-9)
    assert p7.tau != pytest.approx(p0.tau, abs=1e-6)


def test_a_disabled_motion_keeps_the_chosen_value():
    anim = replace(Animation(), theta_deg=replace(Animation().theta_deg, enabled=False))
    base = Params(theta_deg=66.0)
    assert {sample(anim, 1, t, base).theta_deg for t in (0.0, 3.0, 11.0)} == {66.0}


def test_motion_at_phase_zero_starts_at_lo_and_turns_at_hi():
    m = Motion(lo=0.7, hi=0.9, period_s=4.0, waveform="smooth")
    assert sample_motion(m, 0.0, 0.0) == pytest.approx(0.7)
    assert sample_motion(m, 2.0, 0.0) == pytest.approx(0.9)


@pytest.mark.parametrize(
    "anim, flag",
    [
        (Animation(tau=Motion(lo=0.5, hi=1.2)), "--tau-range"),
        (Animation(theta_deg=Motion(lo=0.0, hi=80.0)), "--theta-range"),
        # the documented ranges, where every design is whole: θ in (36°, 90°), τ in (0.5, 0.95)
        (Animation(theta_deg=Motion(lo=15.0, hi=88.0)), "--theta-range must lie strictly .* 36"),
        (
            Animation(tau=Motion(lo=0.3, hi=0.9)),
            r"--tau-range must lie strictly between 0\.5 and 0\.95",
        ),
        (Animation(tau=Motion(period_s=0.1)), "--tau-period"),
    ],
)
def test_ranges_outside_the_parameters_valid_range_are_refused(anim, flag):
    with pytest.raises(ParameterError, match=flag):
        anim.validated()


def test_default_animations_are_valid():
    assert Animation().validated() and EXHIBITION_ANIMATION.validated()
