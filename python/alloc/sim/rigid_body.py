"""A 6-DOF rigid body with quaternion attitude, integrated by fixed-step RK4.

State `s` is a flat list of floats: position (3, world), velocity (3, world), attitude
quaternion `q = (w, x, y, z)` taking body to world (4), body rates (3), then any actuator
states the vehicle appends. Plain floats and `math` keep a 1 kHz loop cheap in Python;
with `ops=numeric.ARRAY` the same laws step k states at once, `s` then of shape (n, k).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

from alloc.sim.numeric import SCALAR

Vec3 = tuple[float, float, float]
Derivative = Callable[[float, Any], Any]

POS, VEL, QUAT, RATE, ACT = 0, 3, 6, 10, 13


def rotate(q: Sequence[float], v: Sequence[float]) -> Vec3:
    """`R(q) v`, body to world."""
    w, x, y, z = q[0], q[1], q[2], q[3]
    vx, vy, vz = v
    # t = 2 q_vec × v;  v' = v + w t + q_vec × t
    tx, ty, tz = 2 * (y * vz - z * vy), 2 * (z * vx - x * vz), 2 * (x * vy - y * vx)
    return (
        vx + w * tx + y * tz - z * ty,
        vy + w * ty + z * tx - x * tz,
        vz + w * tz + x * ty - y * tx,
    )


def rotate_z(q: Any, v: Any) -> tuple[Any, Any, Any]:
    """`R(q) (0, 0, v)`: the body z axis, scaled by `v`, in world axes."""
    w, x, y, z = q[0], q[1], q[2], q[3]
    twice = 2.0 * v
    return twice * (w * y + x * z), twice * (y * z - w * x), v * (1.0 - 2.0 * (x * x + y * y))


def rotate_inverse(q: Sequence[float], v: Sequence[float]) -> Vec3:
    """`R(q)ᵀ v`, world to body."""
    return rotate((q[0], -q[1], -q[2], -q[3]), v)


def rigid_body_derivative(
    s: Sequence[float],
    mass: float,
    inertia: Vec3,
    gravity: Vec3,
    force_world: Vec3,
    torque_body: Vec3,
) -> list[float]:
    """Newton–Euler with a diagonal inertia: the first 13 derivatives."""
    q = s[QUAT : QUAT + 4]
    wx, wy, wz = s[RATE], s[RATE + 1], s[RATE + 2]
    jx, jy, jz = inertia
    qw, qx, qy, qz = q
    return [
        s[VEL],
        s[VEL + 1],
        s[VEL + 2],
        force_world[0] / mass + gravity[0],
        force_world[1] / mass + gravity[1],
        force_world[2] / mass + gravity[2],
        0.5 * (-qx * wx - qy * wy - qz * wz),
        0.5 * (qw * wx + qy * wz - qz * wy),
        0.5 * (qw * wy - qx * wz + qz * wx),
        0.5 * (qw * wz + qx * wy - qy * wx),
        (torque_body[0] - (jz - jy) * wy * wz) / jx,
        (torque_body[1] - (jx - jz) * wz * wx) / jy,
        (torque_body[2] - (jy - jx) * wx * wy) / jz,
    ]


def rk4_step(f: Derivative, t: float, s: Any, dt: float, ops: Any = SCALAR) -> Any:
    """One classical Runge–Kutta step, then the quaternion renormalised."""
    k1 = f(t, s)
    k2 = f(t + dt / 2, ops.axpy(s, dt / 2, k1))
    k3 = f(t + dt / 2, ops.axpy(s, dt / 2, k2))
    k4 = f(t + dt, ops.axpy(s, dt, k3))
    # s + dt/6 (k1 + 2 k2 + 2 k3 + k4), summed left to right.
    out = ops.axpy(s, dt / 6, ops.axpy(ops.axpy(ops.axpy(k1, 2.0, k2), 2.0, k3), 1.0, k4))
    ops.divide_rows(out, QUAT, QUAT + 4, ops.norm(out[QUAT : QUAT + 4]))
    return out


def euler_to_quaternion(roll: float, pitch: float, yaw: float) -> tuple[float, float, float, float]:
    """ZYX Euler angles (rad) to a unit quaternion."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    )


def quaternion_to_euler(q: Any, ops: Any = SCALAR) -> tuple[Any, Any, Any]:
    """Unit quaternion to ZYX Euler angles (roll, pitch, yaw), rad."""
    w, x, y, z = q
    roll = ops.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = ops.asin_clipped(2.0 * (w * y - z * x))
    yaw = ops.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return roll, pitch, yaw


def attitude_error(q: Any, q_ref: Any, ops: Any = SCALAR) -> tuple[Any, Any, Any]:
    """Rotation vector (body axes, rad) taking the attitude `q` to `q_ref`, shortest way."""
    w, x, y, z = q
    rw, rx, ry, rz = q_ref
    # e = q⁻¹ ⊗ q_ref
    ew = w * rw + x * rx + y * ry + z * rz
    ex = w * rx - x * rw - y * rz + z * ry
    ey = w * ry + x * rz - y * rw - z * rx
    ez = w * rz - x * ry + y * rx - z * rw
    sign = ops.sign(ew < 0)
    ew, ex, ey, ez = sign * ew, sign * ex, sign * ey, sign * ez
    n = ops.sqrt(ex * ex + ey * ey + ez * ez)
    # angle / n, and its limit 2 as n → 0
    scale = ops.where(n < 1e-12, 2.0, 2.0 * ops.atan2(n, ew) / ops.nonzero(n))
    return scale * ex, scale * ey, scale * ez


def wrap_angle(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi
