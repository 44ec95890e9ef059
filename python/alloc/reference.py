"""A plain NumPy reference of CCA and WCA, written straight from the paper.

Ducard & Hua, "WCA: A New Efficient Nonlinear Adaptive Control Allocation for Planar
Hexacopters", IEEE Access 2023. Every step follows the paper's own case analysis, branches
and all (Section V-E1 lists the three thrust ranges times six edges one by one), so it can
serve as an independent oracle for the fast, branch-free Rust core and as the baseline of
the benchmarks. It is slow on purpose: clarity first.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, NamedTuple

import numpy as np
import numpy.typing as npt

SQRT3 = math.sqrt(3.0)
#: The documented tolerance of the limit flags (`alloc.LIMIT_TOLERANCE`): an axis is limited
#: when the delivered wrench misses the command by more than this times the axis's reach.
LIMIT_TOLERANCE = 1e-9
Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Vehicle:
    """The parameters of a planar hexacopter (Table 1 of the paper)."""

    mu: float
    kappa: float
    arm: float
    omega_min: float
    omega_max: float

    @classmethod
    def of(cls, hexa: object) -> Vehicle:
        """The parameters of an `alloc.Hexacopter` (or anything with the same attributes)."""
        names = ("mu", "kappa", "arm", "omega_min", "omega_max")
        return cls(*(float(getattr(hexa, n)) for n in names))

    @property
    def thrust_min(self) -> float:
        return 6.0 * self.mu * self.omega_min**2

    @property
    def thrust_max(self) -> float:
        return 6.0 * self.mu * self.omega_max**2


class Result(NamedTuple):
    omega: Array
    omega_sq: Array
    achieved: Array
    weights: Array
    thrust_limited: bool
    torque_limited: bool
    yaw_limited: bool
    saturated: bool


def allocation_matrix(veh: Vehicle) -> Array:
    """`A` of eq. (6), in the project's conventions."""
    mu, k, l, s = veh.mu, veh.kappa, veh.arm, SQRT3 / 2
    return np.array(
        [
            [mu, mu, mu, mu, mu, mu],
            [0, -mu * l * s, -mu * l * s, 0, mu * l * s, mu * l * s],
            [mu * l, mu * l / 2, -mu * l / 2, -mu * l, -mu * l / 2, mu * l / 2],
            [-k, k, -k, k, -k, k],
        ]
    )


def weighted_inverse(veh: Vehicle, a: float, b: float, c: float) -> Array:
    """The matrix of eq. (20); with a = b = c = 1/3 it is eq. (9)."""
    mu, l, q = veh.mu, veh.arm, veh.mu * veh.arm / veh.kappa
    return np.array(
        [
            [3 * a * l, 0, 2, -q],
            [3 * b * l, -SQRT3, 1, q],
            [3 * c * l, -SQRT3, -1, -q],
            [3 * a * l, 0, -2, q],
            [3 * b * l, SQRT3, -1, -q],
            [3 * c * l, SQRT3, 1, q],
        ]
    ) / (6 * mu * l)


def axis_reach(veh: Vehicle) -> Array:
    """The largest `|T|, |L|, |M|, |N|` over the box `ω_min² ≤ Ω_i ≤ ω_max²`, axis by axis."""
    a = allocation_matrix(veh)
    lo, hi = a * veh.omega_min**2, a * veh.omega_max**2
    return np.maximum(np.maximum(lo, hi).sum(axis=1), -np.minimum(lo, hi).sum(axis=1))


def _result(
    veh: Vehicle, omega_sq: Array, weights: Array, requested: Array, delivered: Array | None
) -> Result:
    """`delivered`: the wrench the flags compare with `requested` (None: the achieved one)."""
    achieved = allocation_matrix(veh) @ omega_sq
    miss = np.abs(requested - (achieved if delivered is None else delivered))
    t, l, m, n = miss > LIMIT_TOLERANCE * axis_reach(veh)
    return Result(
        omega=np.sqrt(omega_sq),
        omega_sq=omega_sq,
        achieved=achieved,
        weights=weights,
        thrust_limited=bool(t),
        torque_limited=bool(l or m),
        yaw_limited=bool(n),
        saturated=bool(t or l or m or n),
    )


def cca(veh: Vehicle, v: npt.ArrayLike) -> Result:
    """Classical allocation: eq. (10), then each speed truncated to its limits (III-G)."""
    v = np.asarray(v, dtype=float)
    omega_sq = weighted_inverse(veh, 1 / 3, 1 / 3, 1 / 3) @ v
    clipped = np.clip(omega_sq, veh.omega_min**2, veh.omega_max**2)
    return _result(veh, clipped, np.full(3, 1 / 3), v, None)


def edge_weights(L: float, M: float, e: float, E: float) -> Array:
    """Weights for a normalised torque on the WCA hexagon's edge, Section V-E1.

    The text's Case 2 top-left/bottom-right edges print `b = (L + e)/2`; Appendix B gives
    `b = (E + e)/2`, used here.
    """
    if M >= 0 and SQRT3 * abs(L) <= M:
        edge = "top"
    elif M <= 0 and SQRT3 * abs(L) <= -M:
        edge = "bottom"
    elif (L < 0) == (M >= 0):
        edge = "top-left/bottom-right"
    else:
        edge = "top-right/bottom-left"
    aL = abs(L)

    if E >= 1 - 2 * e:  # Case 1: T_min <= T <= T_2
        if edge in ("top", "bottom"):
            a = (1 - e) / 2
            b = (1 + e) / 4 - np.sign(M) * L / SQRT3
            c = 1 - a - b
        elif edge == "top-left/bottom-right":
            c = (-1 + 5 * e) / 2 + 2 * aL / SQRT3
            b = (1 - e) / 2
            a = 1 - b - c
        else:
            b = (-1 + 5 * e) / 2 + 2 * aL / SQRT3
            c = (1 - e) / 2
            a = 1 - b - c
    elif E >= (1 - e) / 2:  # Case 2: T_2 < T <= T_4
        if edge in ("top", "bottom"):
            a = (E + e) / 2
            b = (2 - E - e) / 4 - np.sign((E + e - 2 / 3) * L * M) * min(
                aL / SQRT3, abs(3 * E + 3 * e - 2) / 4
            )
            c = 1 - a - b
        else:
            if E + e >= 2 / 3:
                x = (1 - 2 * E + e) / 2 + max(min(2 * aL / SQRT3, (3 * E - 1) / 2), (1 - 3 * e) / 2)
            else:
                x = (1 + E - 2 * e) / 2 - min(max(2 * aL / SQRT3, (3 * E - 1) / 2), (1 - 3 * e) / 2)
            if edge == "top-left/bottom-right":
                c, b = x, (E + e) / 2
            else:
                b, c = x, (E + e) / 2
            a = 1 - b - c
    else:  # Case 3: T_4 < T <= T_max
        if edge in ("top", "bottom"):
            a = (1 - E) / 2
            b = (1 + E) / 4 + np.sign(M) * L / SQRT3
            c = 1 - a - b
        elif edge == "top-left/bottom-right":
            c = (-1 + 5 * E) / 2 - 2 * aL / SQRT3
            b = (1 - E) / 2
            a = 1 - b - c
        else:
            b = (-1 + 5 * E) / 2 - 2 * aL / SQRT3
            c = (1 - E) / 2
            a = 1 - b - c
    return np.array([a, b, c], dtype=float)


def _ray_to_hexagon(L: float, M: float, top: float, side: float) -> float:
    """The factor t putting t·(L, M) on the hexagon `|M| <= top`, `√3|L| + |M| <= side`."""
    return min(top / abs(M) if M else math.inf, side / (SQRT3 * abs(L) + abs(M)))


def wca(
    veh: Vehicle,
    v: npt.ArrayLike,
    yaw_reserve: float = 0.0,
    mode: Literal["interpolated", "edge"] = "interpolated",
) -> Result:
    """WCA, Sections V-VI, with Approach 1 (`edge`) or Approach 2 (`interpolated`)."""
    T, L, M, N = (float(x) for x in np.asarray(v, dtype=float))

    # Section VI: yaw reserve and thrust first.
    T_N = veh.mu / veh.kappa * yaw_reserve
    T_min, T_max = veh.thrust_min + T_N, veh.thrust_max - T_N
    T_out = min(max(T, T_min), T_max)
    N_out = min(max(N, -yaw_reserve), yaw_reserve)

    # Eq. (23), (40), (24)-(26).
    e, E = T_min / (3 * T_out), T_max / (3 * T_out)
    alpha = max(min(1 - 3 * e, E - e, 3 * E - 1), 0.0)
    beta = max(min(1 - 3 * e, 3 * E - 1), 0.0)
    Lr, Mr = L / (T_out * veh.arm), M / (T_out * veh.arm)

    weights = np.full(3, 1 / 3)
    inside_wca = abs(Mr) <= 3 * alpha / 4 and SQRT3 * abs(Lr) + abs(Mr) <= 3 * alpha / 2
    if Lr or Mr:
        # Project onto the WCA hexagon (Fig. 19) along the ray from the origin (V-E).
        t_w = _ray_to_hexagon(Lr, Mr, 3 * alpha / 4, 3 * alpha / 2)
        Lw, Mw = t_w * Lr, t_w * Mr
        if not inside_wca:
            Lr, Mr = Lw, Mw
        w_edge = edge_weights(Lw, Mw, e, E)
        if mode == "edge":  # Approach 1
            weights = w_edge
        else:  # Approach 2
            inside_cca = 2 * abs(Mr) <= beta and SQRT3 * abs(Lr) + abs(Mr) <= beta
            if not inside_cca:
                t_c = _ray_to_hexagon(Lr, Mr, beta / 2, beta)
                Lc, Mc = t_c * Lr, t_c * Mr
                if Mw == Mc:
                    delta = (Lr - Lc) / (Lw - Lc)
                else:
                    delta = (Mr - Mc) / (Mw - Mc)
                a = 1 / 3 + (w_edge[0] - 1 / 3) * delta  # eq. (48)
                b = 1 / 3 + (w_edge[1] - 1 / 3) * delta
                weights = np.array([a, b, 1 - a - b])

    command = np.array([T_out, Lr * T_out * veh.arm, Mr * T_out * veh.arm, N_out])
    omega_sq = weighted_inverse(veh, *weights) @ command
    # Eq. (20) keeps Ω within bounds; the clip removes rounding only.
    omega_sq = np.clip(omega_sq, veh.omega_min**2, veh.omega_max**2)
    # The flags compare the command WCA produces (A Ω equals it to rounding).
    return _result(veh, omega_sq, weights, np.array([T, L, M, N]), command)


def batch(allocate, veh: Vehicle, V: npt.ArrayLike, **kwargs: object) -> dict[str, Array]:
    """Row-by-row batch of `cca` or `wca`, stacked like `allocate_batch`'s result."""
    rows = [allocate(veh, v, **kwargs) for v in np.asarray(V, dtype=float)]
    return {name: np.array([getattr(r, name) for r in rows]) for name in Result._fields}
