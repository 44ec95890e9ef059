"""Wind: the sinusoid of eq. (50) of the WCA paper, plus constant gusts."""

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


@dataclass(frozen=True)
class Gust:
    """A constant wind `velocity` (world axes) between `start` and `end`."""

    velocity: Vec3
    start: float
    end: float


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
                x, y, z = x + g.velocity[0], y + g.velocity[1], z + g.velocity[2]
        return x, y, z


PAPER_WIND = Wind((Sinusoid(7.0, 0.5, 0.0), Sinusoid(7.5, 0.4, 20.0)))
CALM = Wind()
