"""Named flight scenarios of both papers, run through any allocator's public `allocate`.

An allocator object passed to `run_scenario` is called once per time step as
`allocate(u)`, `u` a list of floats: `[T, L, M, N]` (N, N·m, body FRD) on the planar
hexacopter, `[fx, fy, fz, tx, ty, tz]` (N, N·m, body axes) on the vectoring-rotor vehicle.
What it returns must have, like `alloc.Allocation` and `alloc.TiltAllocation`:

- `omega`: the rotor speeds, rad/s, array-like of shape `(n,)` (`n = 6` on the
  hexacopter), finite and within each rotor's `[omega_min, omega_max]`;
- `achieved`: the wrench they produce, shape `(4,)` on the hexacopter, `(6,)` on the
  vectoring-rotor vehicle, finite;
- hexacopter: `saturated`, a bool (whether the command was reduced);
- vectoring rotors: `tilt`, the tilt angles, rad, shape `(n,)`, finite and within
  `[-tilt_max, tilt_max]`; `status`, a str (`"solved"` unless the command was reduced);
  `violations`, an int >= 0 (bounds broken before any final clip).

The first result is checked against all of this before the run goes on, every later one
for the count and finiteness of what is integrated (`omega`, `tilt`): a broken allocator
raises `alloc.InvalidParameterError` naming what is wrong (and the time step), rather than
flying NaN.
"""

from __future__ import annotations

import math
import numbers
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, NoReturn

import numpy as np

import alloc
from alloc.sim import overrides as ov
from alloc.sim.hexacopter import (
    GRAVITY,
    YAW_GAINS,
    CascadedController,
    Failure,
    Gains,
    HexacopterPlant,
)
from alloc.sim.rigid_body import ACT, QUAT, Vec3, quaternion_to_euler, rk4_step, wrap_angle
from alloc.sim.tilt import TiltPlant, WrenchController
from alloc.sim.wind import CALM, Gust, Sinusoid, Wind

#: WCA's yaw reserve: the paper reserves γ = 5 % "of the total thrust" for yaw; by default
#: we read it as T_N = γ T_max, hence N_max = (κ/μ) γ T_max (0.0552 N·m on the Table 1
#: vehicle); the overrides `yaw_reserve_reading` and `yaw_reserve_fraction` change that.
YAW_RESERVE_FRACTION = ov.HEXA_DEFAULTS["yaw_reserve_fraction"]

HOVER_ALTITUDE = 10.0


@dataclass
class SimResult:
    """Time series (rows at the recording rate) and summary metrics of one run."""

    scenario: str
    allocator: str
    time: np.ndarray
    position: np.ndarray
    position_ref: np.ndarray
    attitude: np.ndarray
    attitude_ref: np.ndarray
    rotor_speed: np.ndarray
    command: np.ndarray
    achieved: np.ndarray
    tilt: np.ndarray | None = None
    metrics: dict[str, Any] = field(default_factory=dict)


def wca_yaw_reserve(hexa: alloc.Hexacopter) -> float:
    """WCA's yaw reserve in the scenarios, N·m: the paper's (`hexa.paper_yaw_reserve`, the
    default of `alloc.WCA`; docs/conventions.md, "The simulator's 5 %")."""
    return hexa.paper_yaw_reserve


def yaw_reserve(hexa: alloc.Hexacopter, reading: str, fraction: float, mass: float) -> float:
    """WCA's yaw reserve N_max (N·m) under one reading of the paper's γ (see
    `overrides.YAW_RESERVE_READINGS`)."""
    if reading == "max-thrust":
        # The paper's reading (`hexa.paper_yaw_reserve`, at γ = 5 %) is linear in γ.
        return hexa.paper_yaw_reserve * (fraction / YAW_RESERVE_FRACTION)
    if reading == "hover-thrust":
        return hexa.kappa / hexa.mu * fraction * mass * GRAVITY
    return fraction * hexa.yaw_torque_max


def _allocator_object(obj: Any) -> tuple[str, Any]:
    if not callable(getattr(obj, "allocate", None)):
        raise alloc.InvalidParameterError(
            f"allocator must be a name or an object with an allocate method, got {obj!r}"
        )
    return type(obj).__name__, obj


#: The allocators built by name with WCA's envelope (thrust clamp and yaw reserve).
RESERVED: dict[str, Callable[..., Any]] = {"wca": alloc.WCA, "clamped-cca": alloc.ClampedCCA}


def _hexa_allocator(name: Any, hexa: alloc.Hexacopter, o: dict[str, Any]) -> tuple[str, Any]:
    if not isinstance(name, str):
        return _allocator_object(name)
    if name == "cca":
        return name, alloc.CCA(hexa)
    if name in RESERVED:
        reserve = yaw_reserve(hexa, o["yaw_reserve_reading"], o["yaw_reserve_fraction"], o["mass"])
        return name, RESERVED[name](hexa, yaw_reserve=reserve)
    raise alloc.InvalidParameterError(
        f'hexacopter allocator must be "wca", "cca", "clamped-cca" or an object, got {name!r}'
    )


def _tilt_allocator(name: Any, vehicle: alloc.TiltRotorVehicle) -> tuple[str, Any]:
    if not isinstance(name, str):
        return _allocator_object(name)
    makers: dict[str, Callable[[], Any]] = {
        "proposed": lambda: alloc.TiltAllocator(vehicle),
        "relaxed": lambda: alloc.TiltRelaxed(vehicle),
        "pseudo-inverse": lambda: alloc.TiltPseudoInverse(vehicle),
    }
    if name not in makers:
        raise alloc.InvalidParameterError(
            'tilt allocator must be "proposed", "relaxed", "pseudo-inverse" or an object, '
            f"got {name!r}"
        )
    return name, makers[name]()


def yaw_steps(t: float, period: float = 5.0, amplitude: float = math.pi / 2) -> float:
    """0, +a, 0, −a, … changing every `period` seconds, from `period` on."""
    k = int(t // period)
    return (0.0, amplitude, 0.0, -amplitude)[k % 4] if k > 0 else 0.0


#: Why a run stopped, by the codes of `crash_codes` (0: it did not).
CRASH_REASONS = (None, "divergence", "ground contact", "attitude")


def crash_codes(
    position: np.ndarray, velocity: np.ndarray, euler: np.ndarray, ground: float, upward_z: bool
) -> np.ndarray:
    """Per column (one per run; rows x, y, z), the index in `CRASH_REASONS` of the first
    crash criterion it meets."""
    altitude = position[2] if upward_z else -position[2]
    finite = np.isfinite(position).all(0) & np.isfinite(velocity).all(0) & np.isfinite(euler).all(0)
    divergence = ~finite | (np.abs(position).max(0) > 1e3)
    ground_contact = (altitude <= ground) & (np.sqrt((velocity * velocity).sum(0)) > 1.0)
    attitude = (np.abs(euler[0]) > math.radians(80)) | (np.abs(euler[1]) > math.radians(80))
    return np.where(divergence, 1, np.where(ground_contact, 2, np.where(attitude, 3, 0)))


def _crash(
    position: Sequence[float], velocity: Sequence[float], euler: Vec3, ground: float, upward_z: bool
) -> str | None:
    p, v, e = (np.array(x, dtype=float).reshape(3, 1) for x in (position, velocity, euler))
    return CRASH_REASONS[int(crash_codes(p, v, e, ground, upward_z)[0])]


def finish(
    res: SimResult, crashed: str | None, crash_time: float | None, saturated: int, calls: int
) -> None:
    """Fills in `res.metrics`."""
    res.metrics = _metrics(res)
    res.metrics.update(
        crashed=crashed is not None,
        crash_reason=crashed,
        crash_time=crash_time,
        saturated_fraction=saturated / max(1, calls),
    )


def _metrics(res: SimResult) -> dict[str, Any]:
    err = res.position - res.position_ref
    alt = err[:, 2]
    yaw = np.array([wrap_angle(a) for a in res.attitude[:, 2] - res.attitude_ref[:, 2]])
    return {
        "altitude_rmse": float(np.sqrt(np.mean(alt**2))),
        "max_altitude_error": float(np.max(np.abs(alt))),
        "position_rmse": float(np.sqrt(np.mean(np.sum(err**2, axis=1)))),
        "yaw_rmse": float(np.sqrt(np.mean(yaw**2))),
    }


#: What `allocate` must return (the module docstring has the details), for error messages.
HEXA_RESULT = (
    "allocate(u) must return an object with omega (6 rotor speeds, rad/s, finite, within"
    " [omega_min, omega_max]), achieved (the wrench [T, L, M, N], 4 finite values) and"
    " saturated (a bool)"
)
TILT_RESULT = (
    "allocate(u) must return an object with omega (n rotor speeds, rad/s, finite, within"
    " [omega_min, omega_max]), tilt (n angles, rad, finite, within [-tilt_max, tilt_max]),"
    " achieved (the wrench [fx, fy, fz, tx, ty, tz], 6 finite values), status (a str) and"
    " violations (an int >= 0)"
)
#: Room for the round-off of a clip, relative to the limit.
LIMIT_TOLERANCE = 1e-9


def _refuse_result(label: str, tilt: bool, problem: str) -> NoReturn:
    raise alloc.InvalidParameterError(
        f"allocator {label!r}: {problem}; {TILT_RESULT if tilt else HEXA_RESULT}"
    )


def _check_first_result(r: Any, label: str, plant: Any, tilt: bool) -> None:
    """The whole contract of the module docstring, on the allocator's first result."""

    def attribute(name: str) -> Any:
        if not hasattr(r, name):
            _refuse_result(label, tilt, f"its result {type(r).__name__} has no {name!r}")
        return getattr(r, name)

    def values(name: str, size: int) -> np.ndarray:
        value = attribute(name)
        try:
            a = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            _refuse_result(label, tilt, f"{name} is not numeric, got {value!r}")
        if a.shape != (size,):
            _refuse_result(label, tilt, f"{name} has shape {a.shape}, expected ({size},)")
        if not np.isfinite(a).all():
            _refuse_result(label, tilt, f"{name} holds NaN or infinities: {a}")
        return a

    if tilt:
        lo = np.array([rotor.omega_min for rotor in plant.rotors])
        hi = np.array([rotor.omega_max for rotor in plant.rotors])
    else:
        lo, hi = np.full(6, plant.hexa.omega_min), np.full(6, plant.hexa.omega_max)
    omega = values("omega", len(hi))
    if np.any(omega < lo * (1 - LIMIT_TOLERANCE)) or np.any(omega > hi * (1 + LIMIT_TOLERANCE)):
        _refuse_result(
            label, tilt, f"omega {omega} rad/s leaves the speed limits [{lo.min()}, {hi.max()}]"
        )
    values("achieved", 6 if tilt else 4)
    if not tilt:
        if not isinstance(attribute("saturated"), (bool, np.bool_)):
            _refuse_result(label, tilt, f"saturated must be a bool, got {r.saturated!r}")
        return
    tilt_max = np.array([rotor.tilt_max for rotor in plant.rotors])
    angles = values("tilt", len(tilt_max))
    if np.any(np.abs(angles) > tilt_max * (1 + LIMIT_TOLERANCE)):
        _refuse_result(label, tilt, f"tilt {angles} rad leaves [-tilt_max, tilt_max]")
    if not isinstance(attribute("status"), str):
        _refuse_result(label, tilt, f"status must be a str, got {r.status!r}")
    count = attribute("violations")
    if isinstance(count, bool) or not isinstance(count, numbers.Integral) or count < 0:
        _refuse_result(label, tilt, f"violations must be an int >= 0, got {count!r}")


def _run(
    scenario: str,
    allocator_name: str,
    allocator: Any,
    plant: Any,
    controller: Callable[..., list[float]],
    state: list[float],
    position_ref: Callable[[float], Vec3],
    attitude_ref: Callable[[float], Vec3],
    duration: float,
    dt: float,
    record_every: int,
    upward_z: bool,
    tilt: bool,
    sensor_steps: int = 0,
    actuator_steps: int = 0,
) -> SimResult:
    steps = round(duration / dt)
    # What the controller sees and what the motors are told lag by whole steps; before the
    # first arrives, the initial state and the initial rotor speeds (and tilts).
    seen = deque([state] * sensor_steps)
    pending: deque[tuple[list[float], list[float]]] = deque(
        [(state[ACT : ACT + plant.n], state[ACT + plant.n : ACT + 2 * plant.n])] * actuator_steps
        if tilt
        else [(state[ACT : ACT + 6], [])] * actuator_steps
    )
    rows: dict[str, list[Any]] = {k: [] for k in ("t", "p", "pr", "e", "er", "w", "u", "a", "tilt")}
    crashed, crash_time, violations, saturated = None, None, 0, 0
    n = plant.n if tilt else 6
    calls = 0
    for k in range(steps):
        calls += 1
        t = k * dt
        p_ref, att_ref = position_ref(t), attitude_ref(t)
        seen.append(state)
        u = controller(seen.popleft(), p_ref, att_ref if tilt else att_ref[2], dt)
        if not all(map(math.isfinite, u)):
            crashed, crash_time = "divergence", t
            break
        r = allocator.allocate(u)
        if k == 0:
            _check_first_result(r, allocator_name, plant, tilt)
        omega = np.asarray(r.omega, dtype=float).reshape(-1).tolist()
        angles = np.asarray(r.tilt, dtype=float).reshape(-1).tolist() if tilt else []
        # Cheap enough for every step: a run must never integrate NaN.
        if len(omega) != n or len(angles) != (n if tilt else 0):
            _refuse_result(allocator_name, tilt, f"wrong count of values at step {k} (t = {t:g} s)")
        if not all(map(math.isfinite, omega + angles)):
            what = f"omega {omega}" + (f", tilt {angles}" if tilt else "")
            _refuse_result(
                allocator_name, tilt, f"NaN or infinities at step {k} (t = {t:g} s): {what}"
            )
        pending.append((omega, angles))
        if tilt:
            plant.omega_command, plant.tilt_command = pending.popleft()
            violations += r.violations
            saturated += r.status != "solved"
        else:
            plant.command = pending.popleft()[0]
            saturated += bool(r.saturated)
        if k % record_every == 0:
            euler = quaternion_to_euler(state[QUAT : QUAT + 4])
            rows["t"].append(t)
            rows["p"].append(state[0:3])
            rows["pr"].append(p_ref)
            rows["e"].append(euler)
            rows["er"].append(att_ref)
            rows["w"].append(state[ACT : ACT + n])
            rows["u"].append(list(u))
            rows["a"].append(np.asarray(r.achieved, dtype=float).tolist())
            if tilt:
                rows["tilt"].append(state[ACT + n : ACT + 2 * n])
            reason = _crash(state[0:3], state[3:6], euler, 0.0, upward_z)
            if reason:
                crashed, crash_time = reason, t
                break
        state = rk4_step(plant.derivative, t, state, dt)
    res = SimResult(
        scenario=scenario,
        allocator=allocator_name,
        time=np.array(rows["t"]),
        position=np.array(rows["p"]),
        position_ref=np.array(rows["pr"]),
        attitude=np.array(rows["e"]),
        attitude_ref=np.array(rows["er"]),
        rotor_speed=np.array(rows["w"]),
        command=np.array(rows["u"]),
        achieved=np.array(rows["a"]),
        tilt=np.array(rows["tilt"]) if tilt else None,
    )
    finish(res, crashed, crash_time, saturated, calls)
    if tilt:
        res.metrics["violations"] = int(violations)
    return res


#: The gust of the failure scenarios (our choice: the paper names a gust, not its size).
GUST = {"gust_velocity": (5.0, 3.0, 0.0), "gust_start": 20.0, "gust_duration": 3.0}
#: Per-scenario settings of the planar hexacopter (the rest are `overrides.HEXA_DEFAULTS`).
HEXA_SCENARIOS: dict[str, dict[str, Any]] = {
    # Eq. (50): 7 m/s at 0.5 Hz, then 7.5 m/s at 0.4 Hz from 20 s.
    "wind": {
        "duration": 40.0,
        "wind_amplitude": (7.0, 7.5),
        "wind_frequency": (0.5, 0.4),
        "wind_start": (0.0, 20.0),
    },
    "yaw-slow": {"duration": 30.0, "yaw_gains": "slow", "yaw_steps": True},
    "yaw-tuned": {"duration": 30.0, "yaw_gains": "tuned", "yaw_steps": True},
    "yaw-detuned": {"duration": 30.0, "yaw_gains": "detuned", "yaw_steps": True},
    **{
        f"payload-{m}": {
            "duration": 30.0,
            "mass": float(m),
            "yaw_gains": "tuned",
            "yaw_steps": True,
        }
        for m in ("2.8", "3.2", "3.4", "3.6")
    },
    "failure-1": {"duration": 30.0, "failures": (1,), **GUST},
    "failure-1-4": {"duration": 30.0, "failures": (1, 4), **GUST},
    "failure-1-3": {"duration": 30.0, "failures": (1, 3), **GUST},
}
TILT_SCENARIOS: dict[str, dict[str, Any]] = {"tilt-pose": {"duration": 10.0}}
SCENARIOS = (*HEXA_SCENARIOS, *TILT_SCENARIOS)
FAILURE_TIME = ov.HEXA_DEFAULTS["failure_time"]
DT = ov.COMMON_DEFAULTS["dt"]
RECORD_EVERY = ov.COMMON_DEFAULTS["record_every"]


def run_scenario(name: str, allocator: Any = None, **overrides: Any) -> SimResult:
    """Runs scenario `name` (see `SCENARIOS`) and returns its time series and `metrics`
    (`altitude_rmse`, `position_rmse`, `yaw_rmse`, `crashed`, …).

    `allocator`: for the hexacopter `"wca"` (default), `"cca"` or `"clamped-cca"` (CCA
    behind WCA's thrust clamp and yaw limit, the same yaw reserve), for `tilt-pose`
    `"proposed"` (default), `"relaxed"` or `"pseudo-inverse"`, or any object with an
    `allocate` method returning what the module docstring says: `omega` (rad/s, within the
    speed limits) and `achieved`, then `saturated` on the hexacopter, or `tilt`, `status`
    and `violations` on the vectoring-rotor vehicle.

    Overrides (every setting the papers leave unstated; defaults in
    `alloc.sim.overrides.HEXA_DEFAULTS` and `TILT_DEFAULTS`, then the scenario's own):
    `duration` (s), `dt` (s, 1 ms), `record_every` (10 steps), `vehicle`, `sensor_delay`
    and `actuator_delay` (s, whole steps, 0), `rotor_time_constant` (s); for the
    hexacopter `mass` (kg), `yaw_gains` (name or `(yaw, yaw_rate)`), `position_gain`,
    `velocity_gain`, `velocity_integral_gain`, `attitude_gain`, `rate_gain`, `max_speed`
    (m/s), `max_tilt` (rad), `drag_linear` (N·s/m), `drag_quadratic` (N·s²/m²),
    `failures` (rotor numbers 1–6, failing at `failure_time` s, or `Failure` objects),
    `yaw_steps` (bool), `yaw_reserve_reading` and `yaw_reserve_fraction` (allocators
    `"wca"` and `"clamped-cca"` only), the wind as `wind_amplitude` (m/s), `wind_frequency` (Hz) and
    `wind_start` (s) (a number or one value per phase, eq. 50), `gust_velocity` (m/s,
    NED), `gust_start`, `gust_duration` (s) and `gust_shape` (`"step"`, `"1-cosine"`), or
    all of it as one `wind` object; for `tilt-pose` `position_gain`, `velocity_gain`,
    `attitude_gain`, `rate_gain`, `servo_frequency` (rad/s), `servo_damping`.

    Raises `alloc.InvalidParameterError` before the run for an unknown scenario, an unknown
    override name, an override value out of its domain or a first allocation breaking that
    contract, and during the run for an allocation holding NaN or infinities.
    """
    allocator, o = prepare(name, allocator, overrides)
    return (_hexa if name in HEXA_SCENARIOS else _tilt)(name, allocator, o)


def prepare(name: str, allocator: Any, overrides: dict[str, Any]) -> tuple[Any, dict[str, Any]]:
    """The allocator (its default filled in) and the checked settings of one run."""
    if name in HEXA_SCENARIOS:
        settings, default = HEXA_SCENARIOS[name], "wca"
    elif name in TILT_SCENARIOS:
        settings, default = TILT_SCENARIOS[name], "proposed"
    else:
        raise alloc.InvalidParameterError(
            f"unknown scenario {name!r}{ov.did_you_mean(name, SCENARIOS)}; known: "
            + ", ".join(SCENARIOS)
        )
    o = ov.resolve(name, name in HEXA_SCENARIOS, settings, overrides)
    allocator = default if allocator is None else allocator
    given = [k for k in ov.YAW_RESERVE if k in overrides]
    if given and not (isinstance(allocator, str) and allocator in RESERVED):
        raise alloc.InvalidParameterError(
            f'{", ".join(given)} shape the allocator built by name "wca" (or "clamped-cca"),'
            f" not {allocator!r}"
        )
    return allocator, o


def hexacopter_wind(o: dict[str, Any]) -> Any:
    """The wind of settings `o`: the `wind` object, or the sinusoid phases and the gust."""
    if o["wind"] is not None:
        return o["wind"]
    amplitude, frequency, start = (
        ov.phases_of(o[k]) for k in ("wind_amplitude", "wind_frequency", "wind_start")
    )
    n = max(len(amplitude), len(frequency), len(start))
    sinusoids: tuple[Sinusoid, ...] = ()
    if any(amplitude):
        sinusoids = tuple(
            Sinusoid(
                amplitude[i % len(amplitude)], frequency[i % len(frequency)], start[i % len(start)]
            )
            for i in range(n)
        )
    gusts: tuple[Gust, ...] = ()
    velocity = tuple(float(v) for v in o["gust_velocity"])
    if any(velocity):
        start_time = float(o["gust_start"])
        end = start_time + float(o["gust_duration"])
        gusts = (Gust((velocity[0], velocity[1], velocity[2]), start_time, end, o["gust_shape"]),)
    return Wind(sinusoids, gusts) if sinusoids or gusts else CALM


def yaw_gain_pair(o: dict[str, Any]) -> tuple[float, float]:
    """The (yaw, yaw rate) gains of settings `o`."""
    gains = o["yaw_gains"]
    yaw, rate = YAW_GAINS[gains] if isinstance(gains, str) else gains
    return yaw, rate


def failures_of(o: dict[str, Any]) -> tuple[Failure, ...]:
    """The `Failure`s of settings `o` (a rotor number fails at `failure_time`)."""
    return tuple(
        f if isinstance(f, Failure) else Failure(f, o["failure_time"]) for f in o["failures"]
    )


def _hexa(name: str, allocator: Any, o: dict[str, Any]) -> SimResult:
    hexa = o["vehicle"] or alloc.Hexacopter.ducard_hua_2023()
    label, allocator = _hexa_allocator(allocator, hexa, o)
    yaw, yaw_rate = yaw_gain_pair(o)
    failures = failures_of(o)
    mass = o["mass"]
    plant = HexacopterPlant(
        hexa,
        mass=mass,
        rotor_time_constant=o["rotor_time_constant"],
        drag_linear=o["drag_linear"],
        drag_quadratic=o["drag_quadratic"],
        wind=hexacopter_wind(o),
        failures=failures,
    )
    gains = Gains(yaw=yaw, yaw_rate=yaw_rate, **{f: o[k] for k, f in ov.HEXA_GAINS.items()})
    # The vehicle is trimmed for its total mass, so a payload changes only what the motors
    # must deliver (Section VII-A3), not the controller's model.
    controller = CascadedController(gains, mass=mass)
    start = (0.0, 0.0, -HOVER_ALTITUDE)
    steps = o["yaw_steps"]
    return _run(
        name,
        label,
        allocator,
        plant,
        controller,
        plant.initial_state(start),
        lambda t: start,
        lambda t: (0.0, 0.0, yaw_steps(t) if steps else 0.0),
        o["duration"],
        o["dt"],
        o["record_every"],
        upward_z=False,
        tilt=False,
        sensor_steps=ov.delay_steps(o, "sensor_delay"),
        actuator_steps=ov.delay_steps(o, "actuator_delay"),
    )


def _tilt(name: str, allocator: Any, o: dict[str, Any]) -> SimResult:
    vehicle = o["vehicle"] or alloc.TiltRotorVehicle.nery_bezerra_santos()
    label, allocator = _tilt_allocator(allocator, vehicle)
    plant = TiltPlant(
        vehicle,
        rotor_time_constant=o["rotor_time_constant"],
        servo_frequency=o["servo_frequency"],
        servo_damping=o["servo_damping"],
    )
    controller = WrenchController(**{k: o[k] for k in ov.TILT_GAINS})
    target = (10.0, 10.0, HOVER_ALTITUDE + 10.0)
    attitude = (math.radians(-30.0), math.radians(30.0), math.radians(30.0))
    start = (0.0, 0.0, HOVER_ALTITUDE)
    return _run(
        name,
        label,
        allocator,
        plant,
        controller,
        plant.initial_state(start),
        lambda t: target,
        lambda t: attitude,
        o["duration"],
        o["dt"],
        o["record_every"],
        upward_z=True,
        tilt=True,
        sensor_steps=ov.delay_steps(o, "sensor_delay"),
        actuator_steps=ov.delay_steps(o, "actuator_delay"),
    )
