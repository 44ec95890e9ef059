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

import difflib
import math
import numbers
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, NoReturn

import numpy as np

import alloc
from alloc.sim.hexacopter import (
    YAW_GAINS,
    CascadedController,
    Failure,
    Gains,
    HexacopterPlant,
    finite_number,
)
from alloc.sim.rigid_body import ACT, QUAT, Vec3, quaternion_to_euler, rk4_step, wrap_angle
from alloc.sim.tilt import TiltPlant, WrenchController
from alloc.sim.wind import CALM, PAPER_WIND, Gust, Wind

HOVER_ALTITUDE = 10.0
GUST = Gust((5.0, 3.0, 0.0), 20.0, 23.0)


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


def _allocator_object(obj: Any) -> tuple[str, Any]:
    if not callable(getattr(obj, "allocate", None)):
        raise alloc.InvalidParameterError(
            f"allocator must be a name or an object with an allocate method, got {obj!r}"
        )
    return type(obj).__name__, obj


def _hexa_allocator(name: Any, hexa: alloc.Hexacopter) -> tuple[str, Any]:
    if not isinstance(name, str):
        return _allocator_object(name)
    if name == "wca":
        return name, alloc.WCA(hexa, yaw_reserve=wca_yaw_reserve(hexa))
    if name == "cca":
        return name, alloc.CCA(hexa)
    raise alloc.InvalidParameterError(
        f'hexacopter allocator must be "wca", "cca" or an object, got {name!r}'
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


def _crash(
    position: Sequence[float], velocity: Sequence[float], euler: Vec3, ground: float, upward_z: bool
) -> str | None:
    altitude = position[2] if upward_z else -position[2]
    if (
        not all(math.isfinite(x) for x in (*position, *velocity, *euler))
        or max(map(abs, position)) > 1e3
    ):
        return "divergence"
    if altitude <= ground and math.sqrt(sum(v * v for v in velocity)) > 1.0:
        return "ground contact"
    if abs(euler[0]) > math.radians(80) or abs(euler[1]) > math.radians(80):
        return "attitude"
    return None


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
) -> SimResult:
    steps = round(duration / dt)
    rows: dict[str, list[Any]] = {k: [] for k in ("t", "p", "pr", "e", "er", "w", "u", "a", "tilt")}
    crashed, crash_time, violations, saturated = None, None, 0, 0
    n = plant.n if tilt else 6
    calls = 0
    for k in range(steps):
        calls += 1
        t = k * dt
        p_ref, att_ref = position_ref(t), attitude_ref(t)
        u = controller(state, p_ref, att_ref if tilt else att_ref[2], dt)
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
        if tilt:
            plant.omega_command = omega
            plant.tilt_command = angles
            violations += r.violations
            saturated += r.status != "solved"
        else:
            plant.command = omega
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
    res.metrics = _metrics(res)
    res.metrics.update(
        crashed=crashed is not None,
        crash_reason=crashed,
        crash_time=crash_time,
        saturated_fraction=saturated / max(1, calls),
    )
    if tilt:
        res.metrics["violations"] = int(violations)
    return res


#: Per-scenario settings of the planar hexacopter: duration, mass, yaw gains, wind, failures.
HEXA_SCENARIOS: dict[str, dict[str, Any]] = {
    "wind": {"duration": 40.0, "wind": PAPER_WIND},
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
    "failure-1": {"duration": 30.0, "failures": (1,), "wind": Wind(gusts=(GUST,))},
    "failure-1-4": {"duration": 30.0, "failures": (1, 4), "wind": Wind(gusts=(GUST,))},
    "failure-1-3": {"duration": 30.0, "failures": (1, 3), "wind": Wind(gusts=(GUST,))},
}
TILT_SCENARIOS: dict[str, dict[str, Any]] = {"tilt-pose": {"duration": 10.0}}
SCENARIOS = (*HEXA_SCENARIOS, *TILT_SCENARIOS)
FAILURE_TIME = 5.0
DT = 1e-3
RECORD_EVERY = 10
#: The overrides every scenario reads, then those only the hexacopter's read.
OVERRIDES = ("duration", "dt", "record_every", "vehicle")
HEXA_OVERRIDES = (*OVERRIDES, "mass", "yaw_gains", "wind", "failures", "yaw_steps")


def run_scenario(name: str, allocator: Any = None, **overrides: Any) -> SimResult:
    """Runs scenario `name` (see `SCENARIOS`) and returns its time series and `metrics`
    (`altitude_rmse`, `position_rmse`, `yaw_rmse`, `crashed`, …).

    `allocator`: for the hexacopter `"wca"` (default) or `"cca"`, for `tilt-pose`
    `"proposed"` (default), `"relaxed"` or `"pseudo-inverse"`, or any object with an
    `allocate` method returning what the module docstring says: `omega` (rad/s, within the
    speed limits) and `achieved`, then `saturated` on the hexacopter, or `tilt`, `status`
    and `violations` on the vectoring-rotor vehicle.

    Overrides: `duration` (s), `dt` (s, default 1 ms), `record_every` (default 10 steps),
    `vehicle`, and for the hexacopter `mass` (kg), `yaw_gains` (name or `(yaw, yaw_rate)`),
    `wind`, `failures` (rotor numbers 1–6, failing at 5 s, or `Failure` objects),
    `yaw_steps` (bool).

    Raises `alloc.InvalidParameterError` before the run for an unknown scenario, an unknown
    override name, an override value out of its domain or a first allocation breaking that
    contract, and during the run for an allocation holding NaN or infinities.
    """
    if name in HEXA_SCENARIOS:
        settings, default = HEXA_SCENARIOS[name], "wca"
    elif name in TILT_SCENARIOS:
        settings, default = TILT_SCENARIOS[name], "proposed"
    else:
        raise alloc.InvalidParameterError(
            f"unknown scenario {name!r}{_did_you_mean(name, SCENARIOS)}; known: "
            + ", ".join(SCENARIOS)
        )
    o = {**settings, **overrides}
    _check_overrides(name, o, overrides)
    run = _hexa if name in HEXA_SCENARIOS else _tilt
    return run(name, default if allocator is None else allocator, o)


def _did_you_mean(word: str, known: Sequence[str]) -> str:
    close = difflib.get_close_matches(word, known, n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _check_overrides(name: str, o: dict[str, Any], overrides: dict[str, Any]) -> None:
    """Rejects, naming it and its value, an override `run_scenario` does not read or one
    out of its domain: the one place the settings `o` of a run are checked."""
    accepted = HEXA_OVERRIDES if name in HEXA_SCENARIOS else OVERRIDES
    for key in overrides:
        if key not in accepted:
            raise alloc.InvalidParameterError(
                f"unknown override {key!r} for scenario {name!r}{_did_you_mean(key, accepted)};"
                f" accepted: {', '.join(accepted)}"
            )

    def bad(key: str, domain: str) -> alloc.InvalidParameterError:
        return alloc.InvalidParameterError(f"{key} must be {domain}, got {o[key]!r}")

    dt, duration = o.get("dt", DT), o["duration"]
    if not (finite_number(dt) and finite_number(duration) and 0 < dt <= duration):
        raise alloc.InvalidParameterError(
            f"need 0 < dt <= duration, both finite (s), got dt={dt!r}, duration={duration!r}"
        )
    every = o.get("record_every", RECORD_EVERY)
    if isinstance(every, bool) or not isinstance(every, numbers.Integral) or every < 1:
        raise bad("record_every", "an integer >= 1 (steps between recorded rows)")
    vehicle_type = alloc.Hexacopter if name in HEXA_SCENARIOS else alloc.TiltRotorVehicle
    if o.get("vehicle") is not None and not isinstance(o["vehicle"], vehicle_type):
        raise bad("vehicle", f"an alloc.{vehicle_type.__name__} or None")
    if name not in HEXA_SCENARIOS:
        return
    if "mass" in o and not (finite_number(o["mass"]) and o["mass"] > 0):
        raise bad("mass", "a finite number > 0 (kg)")
    gains = o.get("yaw_gains")
    if isinstance(gains, str):
        if gains not in YAW_GAINS:
            raise bad(
                "yaw_gains",
                f"one of {', '.join(map(repr, YAW_GAINS))}{_did_you_mean(gains, list(YAW_GAINS))}"
                " or a pair (yaw, yaw_rate)",
            )
    elif gains is not None and not (
        isinstance(gains, (Sequence, np.ndarray))
        and len(gains) == 2
        and all(finite_number(g) and g >= 0 for g in gains)
    ):
        raise bad("yaw_gains", "a name or a pair (yaw, yaw_rate) of finite gains >= 0")
    if "wind" in o and not callable(getattr(o["wind"], "at", None)):
        raise bad("wind", "a Wind (anything whose .at(t) is the air velocity, m/s)")
    # Each rotor number and Failure is checked by Failure itself.
    if not isinstance(o.get("failures", ()), (Sequence, np.ndarray)):
        raise bad("failures", "a tuple of rotor numbers (1 to 6) or Failure objects")
    if "yaw_steps" in o and not isinstance(o["yaw_steps"], bool):
        raise bad("yaw_steps", "True or False")


def _hexa(name: str, allocator: Any, o: dict[str, Any]) -> SimResult:
    hexa = o.get("vehicle") or alloc.Hexacopter.ducard_hua_2023()
    label, allocator = _hexa_allocator(allocator, hexa)
    yaw_gains = o.get("yaw_gains", "tuned")
    yaw, yaw_rate = YAW_GAINS[yaw_gains] if isinstance(yaw_gains, str) else yaw_gains
    failures = tuple(
        f if isinstance(f, Failure) else Failure(f, FAILURE_TIME) for f in o.get("failures", ())
    )
    mass = o.get("mass", 2.8)
    plant = HexacopterPlant(hexa, mass=mass, wind=o.get("wind", CALM), failures=failures)
    # The vehicle is trimmed for its total mass, so a payload changes only what the motors
    # must deliver (Section VII-A3), not the controller's model.
    controller = CascadedController(Gains(yaw=yaw, yaw_rate=yaw_rate), mass=mass)
    start = (0.0, 0.0, -HOVER_ALTITUDE)
    steps = o.get("yaw_steps", False)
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
        o.get("dt", DT),
        o.get("record_every", RECORD_EVERY),
        upward_z=False,
        tilt=False,
    )


def _tilt(name: str, allocator: Any, o: dict[str, Any]) -> SimResult:
    vehicle = o.get("vehicle") or alloc.TiltRotorVehicle.nery_bezerra_santos()
    label, allocator = _tilt_allocator(allocator, vehicle)
    plant = TiltPlant(vehicle)
    target = (10.0, 10.0, HOVER_ALTITUDE + 10.0)
    attitude = (math.radians(-30.0), math.radians(30.0), math.radians(30.0))
    start = (0.0, 0.0, HOVER_ALTITUDE)
    return _run(
        name,
        label,
        allocator,
        plant,
        WrenchController(),
        plant.initial_state(start),
        lambda t: target,
        lambda t: attitude,
        o["duration"],
        o.get("dt", DT),
        o.get("record_every", RECORD_EVERY),
        upward_z=True,
        tilt=True,
    )
