"""τ and θ in motion: smooth periodic waveforms, a pure function of (seed, time).

Each animated parameter follows its own :class:`Motion` (range, period, waveform); the two
periods are independent, so the pair (τ, θ) traces a Lissajous-like path that repeats only
after the least common multiple of the periods. The starting phase of each motion comes from
the design's seed, so the same seed and the same clock time always give the same (τ, θ): a
scripted run (``--frames N --dt S``) is reproducible to the bit.

Waveforms map a phase u in [0, 1) to a level in [0, 1], continuous with continuous derivatives
across the period boundary:

- ``sine``: 0.5 − 0.5 cos 2πu (C∞);
- ``smooth``: a triangle eased by the quintic smoothstep 6x⁵ − 15x⁴ + 10x³ (C²; it lingers a
  little longer near both ends of the range than the sine does).

>>> round(sample_motion(Motion(lo=0.7, hi=0.9, period_s=10.0), 0.0, phase=0.0), 12)
0.7
>>> round(sample_motion(Motion(lo=0.7, hi=0.9, period_s=10.0), 5.0, phase=0.0), 12)
0.9
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

from freeform.engine.errors import ParameterError
from freeform.engine.params import Params

WAVEFORMS = ("sine", "smooth")


def waveform(name: str, u: float) -> float:
    """The level in [0, 1] of waveform ``name`` at phase ``u`` (any real; taken modulo 1)."""
    u = u % 1.0
    if name == "sine":
        return 0.5 - 0.5 * math.cos(2.0 * math.pi * u)
    if name == "smooth":
        x = 2.0 * u if u < 0.5 else 2.0 - 2.0 * u  # triangle 0 → 1 → 0
        return x * x * x * (x * (6.0 * x - 15.0) + 10.0)
    raise ParameterError(f"waveform: {name!r} is not one of {', '.join(WAVEFORMS)}")


def _meta(default, label, help, lo=None, hi=None, unit="", choices=None):
    return field(
        default=default,
        metadata=dict(label=label, help=help, lo=lo, hi=hi, unit=unit, choices=choices),
    )


@dataclass(frozen=True)
class Motion:
    """One animated parameter: it sweeps [lo, hi] once out and back every ``period_s``."""

    enabled: bool = _meta(True, "animate", "move this parameter")
    lo: float = _meta(0.7, "from", "lower end of the sweep")
    hi: float = _meta(0.9, "to", "upper end of the sweep")
    period_s: float = _meta(17.0, "period", "seconds for one sweep out and back", 0.5, 600.0, "s")
    waveform: str = _meta("sine", "waveform", "shape of the sweep", choices=WAVEFORMS)


def sample_motion(m: Motion, t: float, phase: float) -> float:
    """The value of motion ``m`` at clock time ``t`` seconds with starting ``phase`` in [0, 1)."""
    return m.lo + (m.hi - m.lo) * waveform(m.waveform, t / m.period_s + phase)


@dataclass(frozen=True)
class Animation:
    """The motions of τ and θ (θ in degrees, as everywhere at the edges)."""

    tau: Motion = field(default_factory=Motion)
    theta_deg: Motion = field(
        default_factory=lambda: Motion(lo=62.0, hi=80.0, period_s=23.0, waveform="sine")
    )

    def validated(self) -> Animation:
        """Check every range against the parameter's own valid range (``Params`` metadata)."""
        pf = {f.name: f.metadata for f in fields(Params)}
        for name in ("tau", "theta_deg"):
            m: Motion = getattr(self, name)
            lo, hi, unit = pf[name]["lo"], pf[name]["hi"], pf[name]["unit"]
            flag = "--" + name.replace("_deg", "")
            if not (lo < m.lo < hi and lo < m.hi < hi):
                raise ParameterError(
                    f"{flag}-range must lie strictly between {lo:g} and {hi:g}{unit} "
                    f"(got {m.lo:g}:{m.hi:g})"
                )
            if not (0.5 <= m.period_s <= 600.0):
                raise ParameterError(
                    f"{flag}-period must be between 0.5 and 600 s (got {m.period_s:g})"
                )
            waveform(m.waveform, 0.0)
        return self


#: slower, narrower motion for a gallery wall (the exhibition mode's default)
EXHIBITION_ANIMATION = Animation(
    tau=Motion(lo=0.74, hi=0.86, period_s=97.0, waveform="smooth"),
    theta_deg=Motion(lo=64.0, hi=78.0, period_s=131.0, waveform="smooth"),
)


def phases(seed: int) -> tuple[float, float]:
    """Starting phases in [0, 1) of τ and θ for a seed (a fixed, documented derivation)."""
    import numpy as np  # here: `freeform view --help` shows these records without numpy

    rng = np.random.default_rng([int(seed) & 0xFFFFFFFF, 0x7A0])
    a, b = rng.random(2)
    return float(a), float(b)


def sample(anim: Animation, seed: int, t: float, base: Params) -> Params:
    """The parameters at clock time ``t``: ``base`` with each enabled motion's value."""
    pa, pb = phases(seed)
    changes = {}
    if anim.tau.enabled:
        changes["tau"] = sample_motion(anim.tau, t, pa)
    if anim.theta_deg.enabled:
        changes["theta_deg"] = sample_motion(anim.theta_deg, t, pb)
    return base.with_(**changes) if changes else base
