"""Wind: the sinusoid of eq. (50) of the WCA paper, plus gusts (constant, or the
"1-cosine" discrete gust of MIL-F-8785C §3.7.3)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from alloc.sim.numeric import ARRAY, SCALAR
from alloc.sim.rigid_body import Vec3

#: `step`: the full velocity from start to end; `1-cosine`: `V (1 − cos(2π τ/d))/2`,
#: `τ = t − start`, `d = end − start` (MIL-F-8785C §3.7.3, over the whole gust).
GUST_SHAPES = ("step", "1-cosine")


@dataclass(frozen=True)
class Sinusoid:
    """`V_w [sin(2π f t), cos(2π f t), 0]`, eq. (50), from `start` on."""

    amplitude: float
    frequency: float
    start: float = 0.0


@dataclass(frozen=True)
class Gust:
    """A wind `velocity` (world axes) between `start` and `end`, of shape `shape`."""

    velocity: Vec3
    start: float
    end: float
    shape: str = "step"

    def factor(self, t: float) -> float:
        return gust_factor(t, self.start, self.end, self.shape == "1-cosine", SCALAR)


def gust_factor(t: float, start: Any, end: Any, cosine: Any, ops: Any) -> Any:
    """The fraction of a gust's velocity blowing at `t` (see `GUST_SHAPES`)."""
    inside = (start <= t) & (t < end)
    bump = 0.5 * (1.0 - ops.cos(2 * math.pi * (t - start) / (end - start)))
    return ops.where(inside, ops.where(cosine, bump, 1.0), 0.0)


def air_velocity(t: float, sinusoids: list[Any], gusts: list[Any], ops: Any) -> Vec3:
    """The sinusoid in force at `t` is the last one started; gusts add. `sinusoids`:
    `(amplitude, frequency, start)`, `gusts`: `(vx, vy, vz, start, end, cosine)`."""
    x: Any = 0.0
    y: Any = 0.0
    z: Any = 0.0
    for amplitude, frequency, start in sinusoids:
        phase = 2 * math.pi * frequency * t
        on = start <= t
        x = ops.where(on, amplitude * ops.sin(phase), x)
        y = ops.where(on, amplitude * ops.cos(phase), y)
    for vx, vy, vz, start, end, cosine in gusts:
        c = gust_factor(t, start, end, cosine, ops)
        x, y, z = x + c * vx, y + c * vy, z + c * vz
    return x, y, z


@dataclass(frozen=True)
class Wind:
    """Sinusoids (eq. 50) and gusts: see `air_velocity`."""

    sinusoids: tuple[Sinusoid, ...] = ()
    gusts: tuple[Gust, ...] = field(default=())

    def at(self, t: float) -> Vec3:
        if not self.sinusoids and not self.gusts:
            return 0.0, 0.0, 0.0
        sinusoids, gusts = self._terms
        return air_velocity(t, sinusoids, gusts, SCALAR)

    def __post_init__(self) -> None:
        # Frozen: the terms, computed once, are not a field.
        object.__setattr__(self, "_terms", _terms([self]))

    _terms: ClassVar[tuple[list[Any], list[Any]]]


def _terms(winds: list[Wind]) -> tuple[list[Any], list[Any]]:
    """The sinusoid and gust terms of `winds`, one column per wind, padded with terms that
    never start (floats when there is one wind)."""

    def column(values: list[float]) -> Any:
        return values[0] if len(values) == 1 else np.array(values)

    sinusoids = []
    for j in range(max(len(w.sinusoids) for w in winds)):
        s = [
            w.sinusoids[j] if j < len(w.sinusoids) else Sinusoid(0.0, 0.0, math.inf) for w in winds
        ]
        sinusoids.append(
            tuple(column([getattr(x, a) for x in s]) for a in ("amplitude", "frequency", "start"))
        )
    gusts = []
    for j in range(max(len(w.gusts) for w in winds)):
        g = [
            w.gusts[j] if j < len(w.gusts) else Gust((0.0, 0.0, 0.0), math.inf, math.inf)
            for w in winds
        ]
        gusts.append(
            (
                *(column([x.velocity[a] for x in g]) for a in range(3)),
                column([x.start for x in g]),
                column([x.end for x in g]),
                column([x.shape == "1-cosine" for x in g]),
            )
        )
    return sinusoids, gusts


class WindBank:
    """The winds of k variants in lockstep: `at(t)` gives arrays (k,). A wind that is not
    a `Wind` is asked with its own `at`, variant by variant."""

    def __init__(self, winds: list[Any]) -> None:
        self.winds = winds
        self.custom = not all(isinstance(w, Wind) for w in winds)
        # One wind for all: floats, computed as in a single run.
        self.shared = not self.custom and all(w == winds[0] for w in winds)
        if not self.custom and not self.shared:
            sinusoids, gusts = _terms(winds)
            k = len(winds)
            # One column per variant even when they agree (k = 1 stays an array).
            self.sinusoids = [tuple(np.broadcast_to(v, (k,)) for v in s) for s in sinusoids]
            self.gusts = [tuple(np.broadcast_to(v, (k,)) for v in g) for g in gusts]

    def at(self, t: float) -> Vec3:
        if self.shared:
            return self.winds[0].at(t)
        if self.custom:
            v = np.array([w.at(t) for w in self.winds], dtype=float).T
            return v[0], v[1], v[2]
        return air_velocity(t, self.sinusoids, self.gusts, ARRAY)


PAPER_WIND = Wind((Sinusoid(7.0, 0.5, 0.0), Sinusoid(7.5, 0.4, 20.0)))
CALM = Wind()
