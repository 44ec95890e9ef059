"""The fully actuated vectoring-rotor vehicle in flight: plant (rotor and tilt-servo
dynamics) and a full-wrench PD controller.

Frames are the conventions' (world and body `z` up). The plant produces the wrench of the
actual rotor speeds and tilts, `Γ x` with `x_i = k_f ω_i² (−sin ε_i, cos ε_i)`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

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

GRAVITY = 9.81


@dataclass
class TiltPlant:
    """Rotors `ω̇ = (ω_cmd − ω)/T_r` (eq. 3) and servos
    `ε̈ = ω_n² (ε_cmd − ε) − 2 ζ ω_n ε̇` (eq. 5 with κ = 1): Section 4's values."""

    vehicle: alloc.TiltRotorVehicle
    mass: float = 0.5
    inertia: Vec3 = (0.01, 0.01, 0.01)
    rotor_time_constant: float = 0.01
    servo_frequency: float = 500.0
    servo_damping: float = 0.8

    def __post_init__(self) -> None:
        self.gamma = self.vehicle.effectiveness_matrix.tolist()
        self.rotors = self.vehicle.rotors
        self.n = len(self.rotors)
        self.omega_command = [0.0] * self.n
        self.tilt_command = [0.0] * self.n

    def wrench(self, omega: list[float], tilt: list[float]) -> list[float]:
        x: list[float] = []
        for r, w, e in zip(self.rotors, omega, tilt):
            f = r.kf * w * w
            x += [-f * math.sin(e), f * math.cos(e)]
        return [sum(a * b for a, b in zip(row, x)) for row in self.gamma]

    def derivative(self, t: float, s: list[float]) -> list[float]:
        n = self.n
        omega = s[ACT : ACT + n]
        tilt = s[ACT + n : ACT + 2 * n]
        tilt_rate = s[ACT + 2 * n : ACT + 3 * n]
        fx, fy, fz, tx, ty, tz = self.wrench(omega, tilt)
        force = rotate(s[QUAT : QUAT + 4], (fx, fy, fz))
        d = rigid_body_derivative(
            s, self.mass, self.inertia, (0.0, 0.0, -GRAVITY), force, (tx, ty, tz)
        )
        wn, zeta = self.servo_frequency, self.servo_damping
        d += [(c - w) / self.rotor_time_constant for c, w in zip(self.omega_command, omega)]
        d += tilt_rate
        d += [
            wn * wn * (c - e) - 2 * zeta * wn * r
            for c, e, r in zip(self.tilt_command, tilt, tilt_rate)
        ]
        return d

    def initial_state(self, position: Vec3) -> list[float]:
        hover = math.sqrt(self.mass * GRAVITY / sum(r.kf for r in self.rotors))
        speeds = [min(max(hover, r.omega_min), r.omega_max) for r in self.rotors]
        return [
            *position,
            0.0,
            0.0,
            0.0,
            1.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            *speeds,
            *([0.0] * (2 * self.n)),
        ]


@dataclass
class WrenchController:
    """PD on position and attitude, gravity compensated: `[f_body; τ]`."""

    mass: float = 0.5
    inertia: Vec3 = (0.01, 0.01, 0.01)
    position_gain: float = 1.2
    velocity_gain: float = 2.0
    attitude_gain: float = 16.0
    rate_gain: float = 8.0
    integral: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])

    def __call__(
        self, s: list[float], position_ref: Vec3, attitude_ref: Vec3, dt: float
    ) -> list[float]:
        p, v, q, w = s[0:3], s[VEL : VEL + 3], s[QUAT : QUAT + 4], s[RATE : RATE + 3]
        acc = [
            self.position_gain * (r - x) - self.velocity_gain * u
            for r, x, u in zip(position_ref, p, v)
        ]
        f_world = (self.mass * acc[0], self.mass * acc[1], self.mass * (acc[2] + GRAVITY))
        f_body = rotate_inverse(q, f_world)
        e = attitude_error(q, euler_to_quaternion(*attitude_ref))
        jx, jy, jz = self.inertia
        j = (jx, jy, jz)
        torque = [
            ji * (self.attitude_gain * ei - self.rate_gain * wi) for ji, ei, wi in zip(j, e, w)
        ]
        return [*f_body, *torque]
