"""`alloc` allocators inside RotorPy (Folk et al., MIT licence): an independent simulator,
with its own SE3 controller, rigid body, motor lag, parasitic and rotor drag and wind.

Install it with `pip install --no-deps rotorpy==3.0.0`: the modules used here import numpy
and scipy only, while RotorPy's declared dependencies include cvxopt (GPL-3.0-or-later),
pandas and gymnasium, which this project does not take on.

RotorPy's SE3 controller commands a collective thrust and body moments (`cmd_thrust`,
`cmd_moment`, body frame FLU, world ENU); `fly` maps them to the conventions' `[T, L, M, N]`
(body FRD: `L = M_x`, `M = −M_y`, `N = −M_z`), hands them to any `alloc` allocator and
flies its rotor speeds in RotorPy's `Multirotor` (control abstraction `cmd_motor_speeds`).

RotorPy's vehicle and controller invert a square 4-rotor allocation matrix when built, and
its state packing assumes four rotors. `NRotorMultirotor` and `NRotorSE3Control` carry any
rotor count without copying RotorPy's code: both are built on the first four rotors, then
given the whole geometry (the controller's own mixer is never used: `fly` reads its
thrust and moments only), and the vehicle's step packs the state itself around RotorPy's
own dynamics (`_s_dot_fn`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

import alloc
from alloc.sim.rigid_body import quaternion_to_euler
from alloc.sim.scenarios import SimResult, _crash, _metrics

try:  # the optional extra
    import scipy.integrate
    from rotorpy.controllers.quadrotor_control import SE3Control
    from rotorpy.trajectories.hover_traj import HoverTraj
    from rotorpy.vehicles.hummingbird_params import quad_params as HUMMINGBIRD
    from rotorpy.vehicles.multirotor import Multirotor
    from rotorpy.wind.default_winds import NoWind, SinusoidWind
except ImportError as e:  # pragma: no cover - exercised only without the extra
    raise ImportError(
        "alloc.sim.rotorpy needs RotorPy: pip install --no-deps rotorpy==3.0.0 (and scipy)"
    ) from e

__all__ = [
    "HUMMINGBIRD",
    "NRotorMultirotor",
    "NRotorSE3Control",
    "PhasedSinusoidWind",
    "fly",
    "hexacopter_params",
    "multirotor_from_params",
    "paper_wind",
    "rotorpy_mixer",
    "rotors_from_params",
]

#: FLU body moments to the conventions' FRD torques (and back: the map is its own inverse).
FLU_TO_FRD = np.array([1.0, 1.0, -1.0, -1.0])


def rotors_from_params(params: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    """A RotorPy vehicle's rotors in the conventions' terms: positions (n, 3) in FRD and
    spins (+1 counter-clockwise seen from above). RotorPy's `rotor_directions` give the
    yaw torque about body `+z` up (FLU), the reaction torque: a spin's opposite."""
    pos = np.array([params["rotor_pos"][k] for k in params["rotor_pos"]], dtype=float)
    return pos * np.array([1.0, -1.0, -1.0]), -np.asarray(params["rotor_directions"], dtype=float)


def multirotor_from_params(params: dict[str, Any]) -> Any:
    """The `alloc.Multirotor` of a RotorPy vehicle (thrust `k_eta ω²`, torque `k_m ω²`)."""
    positions, spins = rotors_from_params(params)
    return alloc.Multirotor.from_rotors(
        positions,
        spins,
        float(params["k_eta"]),
        float(params["k_m"]),
        float(params["rotor_speed_min"]),
        float(params["rotor_speed_max"]),
    )


def hexacopter_params(
    matrix: np.ndarray,
    omega_min: float,
    omega_max: float,
    *,
    mass: float = 2.8,
    inertia: tuple[float, float, float] = (0.084673, 0.090899, 0.130068),
    tau_m: float = 0.02,
    parasitic_drag: float = 0.1,
    rotor_drag: float = 9.2e-5,
) -> dict[str, Any]:
    """RotorPy parameters of a planar vehicle given by its `A` (4 × n, FRD, as
    `Hexacopter.allocation_matrix`), whose column j is `k_f [1, −y_j, x_j, s_j k_m/k_f]`
    (conventions: `rotors_from_params` and `alloc.Multirotor.from_rotors` invert it). Defaults:
    the Table 1 hexacopter with our simulator's drag (`parasitic_drag` N/(m/s)², RotorPy's
    `c_D`; `rotor_drag` its `k_d` = `k_z`, 6 rotors at hover speed ≈ 0.3 N/(m/s)) and rotor
    time constant."""
    a = np.asarray(matrix, dtype=float)
    k_eta = float(a[0, 0])
    k_m = float(np.abs(a[3]).max())
    flu = FLU_TO_FRD[:, None] * a
    positions = {
        f"r{j + 1}": np.array([-flu[2, j] / k_eta, flu[1, j] / k_eta, 0.0])
        for j in range(a.shape[1])
    }
    return {
        "mass": mass,
        "Ixx": inertia[0],
        "Iyy": inertia[1],
        "Izz": inertia[2],
        "Ixy": 0.0,
        "Iyz": 0.0,
        "Ixz": 0.0,
        "num_rotors": a.shape[1],
        "rotor_radius": 0.15,
        "rotor_pos": positions,
        "rotor_directions": np.sign(flu[3]),
        "rI": np.zeros(3),
        "c_Dx": parasitic_drag,
        "c_Dy": parasitic_drag,
        "c_Dz": parasitic_drag,
        "k_eta": k_eta,
        "k_m": k_m,
        "k_d": rotor_drag,
        "k_z": rotor_drag,
        "k_h": 0.0,
        "k_flap": 0.0,
        "tau_m": tau_m,
        "rotor_speed_min": omega_min,
        "rotor_speed_max": omega_max,
        "motor_noise_std": 0.0,
        # RotorPy's SE3 attitude gains are per unit inertia: the Hummingbird's serve.
        "kp_att": HUMMINGBIRD["kp_att"],
        "kd_att": HUMMINGBIRD["kd_att"],
    }


def _first_four(params: dict[str, Any]) -> dict[str, Any]:
    keys = list(params["rotor_pos"])[:4]
    return {
        **params,
        "num_rotors": 4,
        "rotor_pos": {k: params["rotor_pos"][k] for k in keys},
        "rotor_directions": np.asarray(params["rotor_directions"])[:4],
    }


class NRotorMultirotor(Multirotor):  # type: ignore[misc]
    """RotorPy's `Multirotor` with any number of rotors, commanded by motor speeds."""

    def __init__(self, params: dict[str, Any], initial_state: dict[str, Any], **kwargs: Any):
        super().__init__(
            _first_four(params), initial_state, control_abstraction="cmd_motor_speeds", **kwargs
        )
        self.num_rotors = params["num_rotors"]
        self.rotor_pos = params["rotor_pos"]
        self.rotor_dir = np.asarray(params["rotor_directions"])
        self.extract_geometry()
        # The 4-rotor proxy's mixer would be wrong: make any use of it fail loudly.
        del self.f_to_TM, self.TM_to_f

    def step(self, state: dict[str, Any], control: dict[str, Any], t_step: float) -> dict[str, Any]:
        """One step of RotorPy's own dynamics, the state packed for `num_rotors` rotors."""
        cmd = np.clip(control["cmd_motor_speeds"], self.rotor_speed_min, self.rotor_speed_max)
        s = np.concatenate(
            [state["x"], state["v"], state["q"], state["w"], state["wind"], state["rotor_speeds"]]
        )
        sol = scipy.integrate.solve_ivp(
            lambda t, y: self._s_dot_fn(t, y, cmd), (0.0, t_step), s, **self.integrator_kwargs
        )
        out: dict[str, Any] = self._unpack_state(sol["y"][:, -1])
        out["q"] = out["q"] / np.linalg.norm(out["q"])
        return out


class NRotorSE3Control(SE3Control):  # type: ignore[misc]
    """RotorPy's SE3 controller for any rotor count: only its thrust and moments are used."""

    def __init__(self, params: dict[str, Any]):
        super().__init__(_first_four(params))


class PhasedSinusoidWind:
    """Eq. (50) of the WCA paper in RotorPy's wind interface (world ENU): phases
    `(start, amplitude, frequency)`, the last started in force, each
    `V [sin 2πft, cos 2πft, 0]` (RotorPy's `SinusoidWind`, the y axis a quarter period on)."""

    def __init__(self, phases: tuple[tuple[float, float, float], ...]):
        self.phases = [
            (
                start,
                SinusoidWind(
                    np.array([v, v, 0.0]),
                    np.array([f, f, 1.0]),
                    np.array([0.0, 0.25 / f, 0.0]),
                ),
            )
            for start, v, f in phases
        ]

    def update(self, t: float, position: np.ndarray) -> np.ndarray:
        active = [w for start, w in self.phases if start <= t]
        return active[-1].update(t, position) if active else np.zeros(3)


def paper_wind(scale: float = 1.0) -> PhasedSinusoidWind:
    """7 m/s at 0.5 Hz, then 7.5 m/s at 0.4 Hz from 20 s (eq. 50), amplitudes times `scale`."""
    return PhasedSinusoidWind(((0.0, 7.0 * scale, 0.5), (20.0, 7.5 * scale, 0.4)))


def rotorpy_mixer(params: dict[str, Any]) -> Callable[[float, np.ndarray], np.ndarray]:
    """RotorPy's own mixer for a 4-rotor vehicle (its `Multirotor` with control abstraction
    `cmd_ctbm`): `(cmd_thrust, cmd_moment)` -> rotor speeds, for comparison."""
    vehicle = Multirotor(params, control_abstraction="cmd_ctbm")

    def mix(thrust: float, moment: np.ndarray) -> np.ndarray:
        control = {"cmd_thrust": thrust, "cmd_moment": np.asarray(moment, dtype=float)}
        return np.asarray(vehicle.get_cmd_motor_speeds(None, control), dtype=float)

    return mix


def _initial_state(params: dict[str, Any], position: np.ndarray) -> dict[str, Any]:
    hover = math.sqrt(params["mass"] * 9.81 / (params["num_rotors"] * params["k_eta"]))
    hover = min(max(hover, params["rotor_speed_min"]), params["rotor_speed_max"])
    return {
        "x": np.asarray(position, dtype=float),
        "v": np.zeros(3),
        "q": np.array([0.0, 0.0, 0.0, 1.0]),
        "w": np.zeros(3),
        "wind": np.zeros(3),
        "rotor_speeds": np.full(params["num_rotors"], hover),
    }


def fly(
    allocator: Any,
    params: dict[str, Any],
    *,
    duration: float = 10.0,
    dt: float = 0.01,
    wind: Any = None,
    label: str | None = None,
    scenario: str = "rotorpy-hover",
    record_every: int = 1,
) -> SimResult:
    """Hovers RotorPy's vehicle `params` at 10 m in `wind` (a RotorPy wind, default none)
    for `duration` s, RotorPy's SE3 controller at `1/dt` Hz, `allocator.allocate([T, L, M,
    N])` choosing the rotor speeds (its `.omega`, rotor j = RotorPy's j-th). Positions are
    RotorPy's (world ENU); `metrics` as `run_scenario`'s."""
    n = params["num_rotors"]
    vehicle = (
        Multirotor(params, control_abstraction="cmd_motor_speeds")
        if n == 4
        else NRotorMultirotor(params, _initial_state(params, np.zeros(3)))
    )
    controller = SE3Control(params) if n == 4 else NRotorSE3Control(params)
    target = np.array([0.0, 0.0, 10.0])
    trajectory = HoverTraj(x0=target)
    wind = NoWind() if wind is None else wind
    state = _initial_state(params, target)
    rows: dict[str, list[Any]] = {k: [] for k in ("t", "p", "e", "w", "u", "a")}
    crashed, crash_time = None, None
    for k in range(round(duration / dt)):
        t = k * dt
        state["wind"] = wind.update(t, state["x"])
        control = controller.update(t, state, trajectory.update(t))
        command = FLU_TO_FRD * np.array([control["cmd_thrust"], *control["cmd_moment"]])
        r = allocator.allocate(command)
        omega = np.asarray(r.omega, dtype=float)
        if omega.shape != (n,) or not np.isfinite(omega).all():
            raise ValueError(f"allocator gave {omega!r} for {n} rotors at t = {t:g} s")
        if k % record_every == 0:
            qx, qy, qz, qw = state["q"]
            euler = quaternion_to_euler((qw, qx, qy, qz))
            rows["t"].append(t)
            rows["p"].append(np.array(state["x"]))
            rows["e"].append(euler)
            rows["w"].append(np.array(state["rotor_speeds"]))
            rows["u"].append(command)
            rows["a"].append(np.asarray(r.achieved, dtype=float))
            reason = _crash(state["x"], state["v"], euler, -math.inf, upward_z=True)
            if reason:
                crashed, crash_time = reason, t
                break
        state = vehicle.step(state, {"cmd_motor_speeds": omega}, dt)
    count = len(rows["t"])
    result = SimResult(
        scenario=scenario,
        allocator=label or type(allocator).__name__,
        time=np.array(rows["t"]),
        position=np.array(rows["p"]),
        position_ref=np.tile(target, (count, 1)),
        attitude=np.array(rows["e"]),
        attitude_ref=np.zeros((count, 3)),
        rotor_speed=np.array(rows["w"]),
        command=np.array(rows["u"]),
        achieved=np.array(rows["a"]),
    )
    result.metrics = _metrics(result)
    result.metrics.update(crashed=crashed is not None, crash_reason=crashed, crash_time=crash_time)
    return result
