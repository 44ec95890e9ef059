"""The planar hexacopter in flight: plant (rotor dynamics, failures, drag) and the
cascaded position/velocity/attitude/rate controller producing `[T, L, M, N]`.

Frames are the WCA paper's: world NED, body FRD (the frame in which the conventions'
allocation matrix is written: rotor 1 on the nose, thrust along −z_b). The plant computes
its wrench as `A diag(η) ω²` from the actual rotor speeds and effectiveness `η`, so the
allocator and the vehicle agree exactly unless a motor fails.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field

import numpy as np

import alloc
from alloc.sim.rigid_body import (
    ACT,
    QUAT,
    RATE,
    VEL,
    Vec3,
    attitude_error,
    euler_to_quaternion,
    rigid_body_derivative,
    rotate,
    rotate_inverse,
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


@dataclass
class HexacopterPlant:
    """Rigid body, first-order rotors `ω̇ = (ω_cmd − ω)/T_r` within their limits, drag
    `−c₁ v_rel − c₂ |v_rel| v_rel` against the air."""

    hexa: alloc.Hexacopter
    mass: float = 2.8
    inertia: Vec3 = (0.084673, 0.090899, 0.130068)
    rotor_time_constant: float = 0.02
    drag_linear: float = 0.3
    drag_quadratic: float = 0.1
    wind: Wind = field(default_factory=Wind)
    failures: tuple[Failure, ...] = ()

    def __post_init__(self) -> None:
        self.matrix = self.hexa.allocation_matrix.tolist()
        self.command = [0.0] * 6

    def effectiveness(self, t: float) -> list[float]:
        eta = [1.0] * 6
        for f in self.failures:
            if t >= f.time:
                eta[f.rotor - 1] = f.effectiveness
        return eta

    def wrench(self, t: float, omega: list[float]) -> list[float]:
        eta = self.effectiveness(t)
        sq = [e * w * w for e, w in zip(eta, omega)]
        return [sum(a * x for a, x in zip(row, sq)) for row in self.matrix]

    def derivative(self, t: float, s: list[float]) -> list[float]:
        omega = s[ACT : ACT + 6]
        thrust, roll, pitch, yaw = self.wrench(t, omega)
        q = s[QUAT : QUAT + 4]
        fx, fy, fz = rotate(q, (0.0, 0.0, -thrust))
        wx, wy, wz = self.wind.at(t)
        rx, ry, rz = s[VEL] - wx, s[VEL + 1] - wy, s[VEL + 2] - wz
        speed = math.sqrt(rx * rx + ry * ry + rz * rz)
        c = self.drag_linear + self.drag_quadratic * speed
        force = (fx - c * rx, fy - c * ry, fz - c * rz)
        d = rigid_body_derivative(
            s, self.mass, self.inertia, (0.0, 0.0, GRAVITY), force, (roll, pitch, yaw)
        )
        lo, hi = self.hexa.omega_min, self.hexa.omega_max
        for w, cmd in zip(omega, self.command):
            rate = (cmd - w) / self.rotor_time_constant
            # The speed limits hold for the motor itself, whatever it is told.
            if (w >= hi and rate > 0) or (w <= lo and rate < 0):
                rate = 0.0
            d.append(rate)
        return d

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
    mass: float = 2.8
    inertia: Vec3 = (0.084673, 0.090899, 0.130068)

    def __post_init__(self) -> None:
        self.integral = [0.0, 0.0, 0.0]

    def __call__(
        self, s: list[float], position_ref: Vec3, yaw_ref: float, dt: float
    ) -> list[float]:
        g = self.gains
        p, v, q, w = s[0:3], s[VEL : VEL + 3], s[QUAT : QUAT + 4], s[RATE : RATE + 3]
        v_ref = [g.position * (r - x) for r, x in zip(position_ref, p)]
        norm = math.sqrt(sum(x * x for x in v_ref))
        if norm > g.max_speed:
            v_ref = [x * g.max_speed / norm for x in v_ref]
        err = [r - x for r, x in zip(v_ref, v)]
        self.integral = [i + e * dt for i, e in zip(self.integral, err)]
        acc = [g.velocity * e + g.velocity_integral * i for e, i in zip(err, self.integral)]
        # Thrust vector in NED: m (a_ref − g); its opposite is the desired body z axis.
        f = [self.mass * acc[0], self.mass * acc[1], self.mass * (acc[2] - GRAVITY)]
        horizontal = math.hypot(f[0], f[1])
        limit = -f[2] * math.tan(g.max_tilt)
        if f[2] < 0 and horizontal > limit:
            f[0], f[1] = f[0] * limit / horizontal, f[1] * limit / horizontal
        body_z = rotate(q, (0.0, 0.0, 1.0))
        thrust = max(0.0, -sum(a * b for a, b in zip(f, body_z)))
        q_ref = _attitude_from_thrust(f, yaw_ref)
        ex, ey, ez = attitude_error(q, q_ref)
        w_ref = (g.attitude * ex, g.attitude * ey, g.yaw * ez)
        jx, jy, jz = self.inertia
        torque = [
            jx * g.rate * (w_ref[0] - w[0]) + (jz - jy) * w[1] * w[2],
            jy * g.rate * (w_ref[1] - w[1]) + (jx - jz) * w[2] * w[0],
            jz * g.yaw_rate * (w_ref[2] - w[2]) + (jy - jx) * w[0] * w[1],
        ]
        return [thrust, *torque]


def _attitude_from_thrust(f: list[float], yaw: float) -> tuple[float, float, float, float]:
    """The attitude whose −z_b points along `f` with heading `yaw`, as a quaternion."""
    n = math.sqrt(sum(x * x for x in f)) or 1.0
    b3 = np.array([-x / n for x in f])
    heading = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    b2 = np.cross(b3, heading)
    b2 /= np.linalg.norm(b2) or 1.0
    b1 = np.cross(b2, b3)
    r = np.column_stack([b1, b2, b3])
    return _quaternion_from_matrix(r)


def _quaternion_from_matrix(r: np.ndarray) -> tuple[float, float, float, float]:
    trace = r[0, 0] + r[1, 1] + r[2, 2]
    if trace > 0:
        k = 0.5 / math.sqrt(trace + 1.0)
        return 0.25 / k, (r[2, 1] - r[1, 2]) * k, (r[0, 2] - r[2, 0]) * k, (r[1, 0] - r[0, 1]) * k
    i = int(np.argmax([r[0, 0], r[1, 1], r[2, 2]]))
    j, k_ = (i + 1) % 3, (i + 2) % 3
    s = 2.0 * math.sqrt(1.0 + r[i, i] - r[j, j] - r[k_, k_])
    q = [0.0, 0.0, 0.0, 0.0]
    q[0] = (r[k_, j] - r[j, k_]) / s
    q[1 + i] = 0.25 * s
    q[1 + j] = (r[j, i] + r[i, j]) / s
    q[1 + k_] = (r[k_, i] + r[i, k_]) / s
    return q[0], q[1], q[2], q[3]


__all__ = [
    "YAW_GAINS",
    "CascadedController",
    "Failure",
    "Gains",
    "HexacopterPlant",
    "rotate_inverse",
]
