"""Wind: the sinusoid of eq. (50) of the WCA paper, plus gusts (constant, or the
"1-cosine" discrete gust of MIL-F-8785C §3.7.3)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from alloc.sim.rigid_body import Vec3


@dataclass(frozen=True)
class Sinusoid:
    """`V_w [sin(2π f t), cos(2π f t), 0]`, eq. (50), from `start` on."""

    amplitude: float
    frequency: float
    start: float = 0.0


#: `step`: the full velocity from start to end; `1-cosine`: `V (1 − cos(2π τ/d))/2`,
#: `τ = t − start`, `d = end − start` (MIL-F-8785C §3.7.3, over the whole gust).
GUST_SHAPES = ("step", "1-cosine")


@dataclass(frozen=True)
class Gust:
    """A wind `velocity` (world axes) between `start` and `end`, of shape `shape`."""

    velocity: Vec3
    start: float
    end: float
    shape: str = "step"

    def factor(self, t: float) -> float:
        if not self.start <= t < self.end:
            return 0.0
        if self.shape == "step":
            return 1.0
        return 0.5 * (1.0 - math.cos(2 * math.pi * (t - self.start) / (self.end - self.start)))


@dataclass(frozen=True)
class Wind:
    """The sinusoid in force at `t` is the last one started; gusts add."""

    sinusoids: tuple[Sinusoid, ...] = ()
    gusts: tuple[Gust, ...] = field(default=())

    def at(self, t: float) -> Vec3:
        x = y = z = 0.0
        active = [s for s in self.sinusoids if s.start <= t]
        if active:
            s = active[-1]
            phase = 2 * math.pi * s.frequency * t
            x, y = s.amplitude * math.sin(phase), s.amplitude * math.cos(phase)
        for g in self.gusts:
            if g.start <= t < g.end:
                c = g.factor(t)
                x, y, z = x + c * g.velocity[0], y + c * g.velocity[1], z + c * g.velocity[2]
        return x, y, z


PAPER_WIND = Wind((Sinusoid(7.0, 0.5, 0.0), Sinusoid(7.5, 0.4, 20.0)))
CALM = Wind()
