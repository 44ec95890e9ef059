"""A 6-DOF rigid body with quaternion attitude, integrated by fixed-step RK4.

State `s` is a flat list of floats: position (3, world), velocity (3, world), attitude
quaternion `q = (w, x, y, z)` taking body to world (4), body rates (3), then any actuator
states the vehicle appends. Plain floats and `math` keep a 1 kHz loop cheap in Python.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

Vec3 = tuple[float, float, float]
Derivative = Callable[[float, list[float]], list[float]]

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


def rk4_step(f: Derivative, t: float, s: list[float], dt: float) -> list[float]:
    """One classical Runge–Kutta step, then the quaternion renormalised."""
    k1 = f(t, s)
    k2 = f(t + dt / 2, [a + dt / 2 * b for a, b in zip(s, k1)])
    k3 = f(t + dt / 2, [a + dt / 2 * b for a, b in zip(s, k2)])
    k4 = f(t + dt, [a + dt * b for a, b in zip(s, k3)])
    out = [a + dt / 6 * (b + 2 * c + 2 * d + e) for a, b, c, d, e in zip(s, k1, k2, k3, k4)]
    norm = math.sqrt(sum(x * x for x in out[QUAT : QUAT + 4]))
    for i in range(QUAT, QUAT + 4):
        out[i] /= norm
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


def quaternion_to_euler(q: Sequence[float]) -> Vec3:
    """Unit quaternion to ZYX Euler angles (roll, pitch, yaw), rad."""
    w, x, y, z = q
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


def attitude_error(q: Sequence[float], q_ref: Sequence[float]) -> Vec3:
    """Rotation vector (body axes, rad) taking the attitude `q` to `q_ref`, shortest way."""
    w, x, y, z = q
    rw, rx, ry, rz = q_ref
    # e = q⁻¹ ⊗ q_ref
    ew = w * rw + x * rx + y * ry + z * rz
    ex = w * rx - x * rw - y * rz + z * ry
    ey = w * ry + x * rz - y * rw - z * rx
    ez = w * rz - x * ry + y * rx - z * rw
    if ew < 0:
        ew, ex, ey, ez = -ew, -ex, -ey, -ez
    n = math.sqrt(ex * ex + ey * ey + ez * ez)
    if n < 1e-12:
        return 2 * ex, 2 * ey, 2 * ez
    angle = 2 * math.atan2(n, ew)
    return angle * ex / n, angle * ey / n, angle * ez / n


def wrap_angle(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi
