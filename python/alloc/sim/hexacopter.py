"""The planar hexacopter in flight: plant (rotor dynamics, failures, drag) and the
cascaded position/velocity/attitude/rate controller producing `[T, L, M, N]`.

Frames are the WCA paper's: world NED, body FRD (the frame in which the conventions'
allocation matrix is written: rotor 1 on the nose, thrust along −z_b). The plant computes
its wrench as `A diag(η) ω²` from the actual rotor speeds and effectiveness `η`, so the
allocator and the vehicle agree exactly unless a motor fails.

The laws are written component by component against `ops` (`numeric.SCALAR` for one run,
`numeric.ARRAY` for variants in lockstep, every parameter then a float or an array (k,)).
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field
from typing import Any

import alloc
from alloc.sim.numeric import SCALAR
from alloc.sim.rigid_body import (
    ACT,
    QUAT,
    RATE,
    VEL,
    Vec3,
    attitude_error,
    euler_to_quaternion,
    rigid_body_derivative,
    rotate_inverse,
    rotate_z,
)
from alloc.sim.wind import Wind

GRAVITY = 9.81
ROTORS = 6


@dataclass(frozen=True)
class Gains:
    """Controller gains (per second, or per second squared for the rate loop)."""

    position: float = 1.0
    velocity: float = 3.0
    velocity_integral: float = 0.5
    attitude: float = 6.0
    rate: float = 20.0
    yaw: float = 3.0
    yaw_rate: float = 6.0
    max_speed: float = 5.0
    max_tilt: float = math.radians(35)


#: The yaw gain sets of Section VII-A2 (yaw-angle P and yaw-rate P): our choice of values,
#: the paper does not print its own.
YAW_GAINS = {"slow": (1.0, 2.0), "tuned": (3.0, 6.0), "detuned": (8.0, 20.0)}


@dataclass(frozen=True)
class Failure:
    """Rotor `rotor` (1 to 6) drops to effectiveness `effectiveness` (0 to 1) at time
    `time` (s, >= 0)."""

    rotor: int
    time: float
    effectiveness: float = 0.0

    def __post_init__(self) -> None:
        # Rotors are numbered from 1: rotor 0 would fail rotor 6 through negative indexing.
        r = self.rotor
        if isinstance(r, bool) or not isinstance(r, numbers.Integral) or not 1 <= r <= ROTORS:
            raise alloc.InvalidParameterError(
                f"Failure rotor must be an integer from 1 to {ROTORS} (rotors are numbered"
                f" from 1), got {r!r}"
            )
        t, e = self.time, self.effectiveness
        if not (finite_number(t) and t >= 0):
            raise alloc.InvalidParameterError(
                f"Failure time must be a finite number of seconds >= 0, got {t!r}"
            )
        if not (finite_number(e) and 0 <= e <= 1):
            raise alloc.InvalidParameterError(
                f"Failure effectiveness must be a number in [0, 1], got {e!r}"
            )


def finite_number(x: object) -> bool:
    """A real number (not a bool, whose arithmetic would hide a slip), neither NaN nor ±∞."""
    return isinstance(x, numbers.Real) and not isinstance(x, bool) and math.isfinite(x)


#: A float, or in lockstep an array (k,) of one value per variant.
Real = Any


@dataclass
class HexacopterPlant:
    """Rigid body, first-order rotors `ω̇ = (ω_cmd − ω)/T_r` within their limits, drag
    `−c₁ v_rel − c₂ |v_rel| v_rel` against the air."""

    hexa: alloc.Hexacopter
    mass: Real = 2.8
    inertia: Any = (0.084673, 0.090899, 0.130068)
    rotor_time_constant: Real = 0.02
    drag_linear: Real = 0.3
    drag_quadratic: Real = 0.1
    wind: Any = field(default_factory=Wind)
    failures: tuple[Failure, ...] = ()
    ops: Any = SCALAR

    def __post_init__(self) -> None:
        self.matrix = self.ops.matrix(self.hexa.allocation_matrix)
        self.omega_min: Real = self.hexa.omega_min
        self.omega_max: Real = self.hexa.omega_max
        self.command: Any = [0.0] * 6
        self.gravity = self.ops.constants((0.0, 0.0, GRAVITY))
        # (rotor index, time, effectiveness), applied in order: the last started holds.
        self.layers: list[tuple[int, Real, Real]] = [
            (f.rotor - 1, f.time, f.effectiveness) for f in self.failures
        ]

    def effectiveness(self, t: float) -> list[Real]:
        eta = self.ops.ones(6)
        for rotor, time, effectiveness in self.layers:
            eta[rotor] = self.ops.where(t >= time, effectiveness, eta[rotor])
        return eta

    def wrench(self, t: float, omega: Any) -> Any:
        """`[T, L, M, N] = A diag(η) ω²` (in lockstep an array (4, k))."""
        ops = self.ops
        if not self.layers:  # η = 1: `e * w * w` is `w * w`, exactly
            sq = [w * w for w in ops.lanes(omega)]
        else:
            sq = [e * w * w for e, w in zip(ops.lanes(self.effectiveness(t)), ops.lanes(omega))]
        return ops.matvec(self.matrix, sq)

    def derivative(self, t: float, s: Any) -> list[Real]:
        ops = self.ops
        omega = s[ACT : ACT + 6]
        thrust, roll, pitch, yaw = self.wrench(t, omega)
        q = s[QUAT : QUAT + 4]
        fx, fy, fz = rotate_z(q, -thrust)
        wx, wy, wz = self.wind.at(t)
        rx, ry, rz = s[VEL] - wx, s[VEL + 1] - wy, s[VEL + 2] - wz
        speed = ops.sqrt(rx * rx + ry * ry + rz * rz)
        c = self.drag_linear + self.drag_quadratic * speed
        force = (fx - c * rx, fy - c * ry, fz - c * rz)
        d = rigid_body_derivative(
            s, self.mass, self.inertia, self.gravity, force, (roll, pitch, yaw)
        )
        lo, hi = self.omega_min, self.omega_max
        for w, cmd in zip(ops.lanes(omega), ops.lanes(self.command)):
            rate = (cmd - w) / self.rotor_time_constant
            # The speed limits hold for the motor itself, whatever it is told.
            d.append(ops.where(((w >= hi) & (rate > 0)) | ((w <= lo) & (rate < 0)), 0.0, rate))
        return ops.state(d)

    def initial_state(self, position: Vec3, yaw: float = 0.0) -> list[float]:
        hover = math.sqrt(self.mass * GRAVITY / (6 * self.hexa.mu))
        hover = min(max(hover, self.hexa.omega_min), self.hexa.omega_max)
        return [
            *position,
            0.0,
            0.0,
            0.0,
            *euler_to_quaternion(0.0, 0.0, yaw),
            0.0,
            0.0,
            0.0,
            *([hover] * 6),
        ]


@dataclass
class CascadedController:
    """Position → velocity (PI) → thrust vector and attitude → rate → `[T, L, M, N]`.

    It assumes the nominal mass `mass` and inertia, so a payload is a disturbance.
    """

    gains: Gains = field(default_factory=Gains)
    mass: Real = 2.8
    inertia: Any = (0.084673, 0.090899, 0.130068)
    ops: Any = SCALAR

    def __post_init__(self) -> None:
        self.integral: list[Real] = [0.0, 0.0, 0.0]

    def __call__(self, s: Any, position_ref: Vec3, yaw_ref: Real, dt: Real) -> list[Real]:
        g, ops = self.gains, self.ops
        p, v, q, w = s[0:3], s[VEL : VEL + 3], s[QUAT : QUAT + 4], s[RATE : RATE + 3]
        v_ref = [g.position * (r - x) for r, x in zip(position_ref, p)]
        norm = ops.sqrt(v_ref[0] * v_ref[0] + v_ref[1] * v_ref[1] + v_ref[2] * v_ref[2])
        limit_speed = ops.minimum(1.0, g.max_speed / ops.nonzero(norm))
        v_ref = [x * limit_speed for x in v_ref]
        err = [r - x for r, x in zip(v_ref, v)]
        self.integral = [i + e * dt for i, e in zip(self.integral, err)]
        acc = [g.velocity * e + g.velocity_integral * i for e, i in zip(err, self.integral)]
        # Thrust vector in NED: m (a_ref − g); its opposite is the desired body z axis.
        f = [self.mass * acc[0], self.mass * acc[1], self.mass * (acc[2] - GRAVITY)]
        horizontal = ops.hypot(f[0], f[1])
        limit = -f[2] * ops.tan(g.max_tilt)
        tilted = (f[2] < 0) & (horizontal > limit)
        scale = ops.where(tilted, limit / ops.nonzero(horizontal), 1.0)
        f[0], f[1] = f[0] * scale, f[1] * scale
        body_z = rotate_z(q, 1.0)
        thrust = ops.positive_part(-(f[0] * body_z[0] + f[1] * body_z[1] + f[2] * body_z[2]))
        q_ref = _attitude_from_thrust(f, yaw_ref, ops)
        ex, ey, ez = attitude_error(q, q_ref, ops)
        w_ref = (g.attitude * ex, g.attitude * ey, g.yaw * ez)
        jx, jy, jz = self.inertia
        torque = [
            jx * g.rate * (w_ref[0] - w[0]) + (jz - jy) * w[1] * w[2],
            jy * g.rate * (w_ref[1] - w[1]) + (jx - jz) * w[2] * w[0],
            jz * g.yaw_rate * (w_ref[2] - w[2]) + (jy - jx) * w[0] * w[1],
        ]
        return [thrust, *torque]


def _attitude_from_thrust(f: list[Real], yaw: Real, ops: Any) -> tuple[Real, Real, Real, Real]:
    """The attitude whose −z_b points along `f` with heading `yaw`, as a quaternion."""
    n = ops.nonzero(ops.sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]))
    b3 = (-f[0] / n, -f[1] / n, -f[2] / n)
    hx, hy = ops.cos(yaw), ops.sin(yaw)
    # b2 = b3 × heading (heading horizontal), normalised; b1 = b2 × b3.
    b2 = (-(b3[2] * hy), b3[2] * hx, b3[0] * hy - b3[1] * hx)
    m = ops.nonzero(ops.sqrt(b2[0] * b2[0] + b2[1] * b2[1] + b2[2] * b2[2]))
    b2 = (b2[0] / m, b2[1] / m, b2[2] / m)
    b1 = (
        b2[1] * b3[2] - b2[2] * b3[1],
        b2[2] * b3[0] - b2[0] * b3[2],
        b2[0] * b3[1] - b2[1] * b3[0],
    )
    return quaternion_from_columns(b1, b2, b3, ops)


def quaternion_from_columns(c0: Any, c1: Any, c2: Any, ops: Any) -> tuple[Real, Real, Real, Real]:
    """The unit quaternion of the rotation matrix with columns `c0, c1, c2`, by the largest
    of its trace and diagonal (Shepperd, J. Guid. Control 1978)."""
    r00, r10, r20 = c0
    r01, r11, r21 = c1
    r02, r12, r22 = c2
    trace = r00 + r11 + r22
    positive = trace > 0
    k = 0.5 / ops.sqrt(ops.where(positive, trace + 1.0, 1.0))
    q = (0.25 / k, (r21 - r12) * k, (r02 - r20) * k, (r10 - r01) * k)
    if ops.all(positive):
        return q
    largest = ops.where(r00 >= r11, ops.where(r00 >= r22, 0, 2), ops.where(r11 >= r22, 1, 2))
    candidates = []
    for i, diagonal in enumerate((r00 - r11 - r22, r11 - r22 - r00, r22 - r00 - r11)):
        s = 2.0 * ops.sqrt(ops.where(largest == i, 1.0 + diagonal, 1.0))
        if i == 0:
            candidates.append(((r21 - r12) / s, 0.25 * s, (r10 + r01) / s, (r20 + r02) / s))
        elif i == 1:
            candidates.append(((r02 - r20) / s, (r01 + r10) / s, 0.25 * s, (r21 + r12) / s))
        else:
            candidates.append(((r10 - r01) / s, (r02 + r20) / s, (r12 + r21) / s, 0.25 * s))
    return tuple(  # type: ignore[return-value]
        ops.where(
            positive,
            q[a],
            ops.where(
                largest == 0,
                candidates[0][a],
                ops.where(largest == 1, candidates[1][a], candidates[2][a]),
            ),
        )
        for a in range(4)
    )


__all__ = [
    "YAW_GAINS",
    "CascadedController",
    "Failure",
    "Gains",
    "HexacopterPlant",
    "rotate_inverse",
]
