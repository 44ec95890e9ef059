"""Every setting of a flight run the papers leave unstated, with its default, as an override
of `run_scenario`: the names, the defaults and the one place their values are checked.

The defaults are read from the classes that use them (`Gains`, `HexacopterPlant`,
`TiltPlant`, `WrenchController`), so a run given its documented defaults explicitly is the
same run as one given nothing.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import numbers
from collections.abc import Sequence
from typing import Any

import numpy as np

import alloc
from alloc.sim.hexacopter import YAW_GAINS, Gains, HexacopterPlant, finite_number
from alloc.sim.tilt import TiltPlant, WrenchController
from alloc.sim.wind import GUST_SHAPES

#: How the WCA paper's "γ = 5 % of the total thrust reserved for yaw" is read (N_max, N·m):
#: `max-thrust` γ T_max κ/μ (the default), `hover-thrust` γ m g κ/μ, `max-yaw-torque`
#: γ N_max of the vehicle (eq. 8).
YAW_RESERVE_READINGS = ("max-thrust", "hover-thrust", "max-yaw-torque")


def _field_default(cls: type, name: str) -> Any:
    return next(f.default for f in dataclasses.fields(cls) if f.name == name)


#: Gains fields of the hexacopter controller, by override name (yaw gains: `yaw_gains`).
HEXA_GAINS = {
    "position_gain": "position",
    "velocity_gain": "velocity",
    "velocity_integral_gain": "velocity_integral",
    "attitude_gain": "attitude",
    "rate_gain": "rate",
    "max_speed": "max_speed",
    "max_tilt": "max_tilt",
}
TILT_GAINS = ("position_gain", "velocity_gain", "attitude_gain", "rate_gain")

COMMON_DEFAULTS: dict[str, Any] = {"dt": 1e-3, "record_every": 10, "vehicle": None}
DELAYS: dict[str, Any] = {"sensor_delay": 0.0, "actuator_delay": 0.0}
HEXA_DEFAULTS: dict[str, Any] = {
    **COMMON_DEFAULTS,
    "mass": _field_default(HexacopterPlant, "mass"),
    "yaw_gains": "tuned",
    "wind": None,
    "failures": (),
    "yaw_steps": False,
    "failure_time": 5.0,
    "drag_linear": _field_default(HexacopterPlant, "drag_linear"),
    "drag_quadratic": _field_default(HexacopterPlant, "drag_quadratic"),
    "rotor_time_constant": _field_default(HexacopterPlant, "rotor_time_constant"),
    **{name: _field_default(Gains, f) for name, f in HEXA_GAINS.items()},
    "yaw_reserve_reading": "max-thrust",
    "yaw_reserve_fraction": 0.05,
    "wind_amplitude": 0.0,
    "wind_frequency": 0.5,
    "wind_start": 0.0,
    "gust_velocity": (0.0, 0.0, 0.0),
    "gust_start": 20.0,
    "gust_duration": 3.0,
    "gust_shape": "step",
    **DELAYS,
}
TILT_DEFAULTS: dict[str, Any] = {
    **COMMON_DEFAULTS,
    "rotor_time_constant": _field_default(TiltPlant, "rotor_time_constant"),
    "servo_frequency": _field_default(TiltPlant, "servo_frequency"),
    "servo_damping": _field_default(TiltPlant, "servo_damping"),
    **{name: _field_default(WrenchController, name) for name in TILT_GAINS},
    **DELAYS,
}
#: The overrides of the flat wind description, which a `wind` object replaces.
FLAT_WIND = tuple(k for k in HEXA_DEFAULTS if k.startswith(("wind_", "gust_")))
#: Overrides that only shape the WCA allocator built by name.
YAW_RESERVE = ("yaw_reserve_reading", "yaw_reserve_fraction")


def accepted(hexacopter: bool) -> tuple[str, ...]:
    """The override names, `duration` first."""
    return ("duration", *(HEXA_DEFAULTS if hexacopter else TILT_DEFAULTS))


def did_you_mean(word: str, known: Sequence[str]) -> str:
    close = difflib.get_close_matches(word, known, n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def resolve(
    name: str, hexacopter: bool, settings: dict[str, Any], overrides: dict[str, Any]
) -> dict[str, Any]:
    """The settings of one run: defaults, then the scenario's `settings`, then `overrides`
    (each checked, and refused naming it and its value when out of its domain)."""
    names = accepted(hexacopter)
    for key in overrides:
        if key not in names:
            raise alloc.InvalidParameterError(
                f"unknown override {key!r} for scenario {name!r}{did_you_mean(key, names)};"
                f" accepted: {', '.join(names)}"
            )
    if hexacopter and overrides.get("wind") is not None:
        flat = [k for k in FLAT_WIND if k in overrides]
        if flat:
            raise alloc.InvalidParameterError(
                f"wind (a Wind object) replaces {', '.join(flat)}: give one or the other"
            )
    o = {**(HEXA_DEFAULTS if hexacopter else TILT_DEFAULTS), **settings, **overrides}
    _check(name, o, hexacopter)
    return o


def _bad(key: str, value: Any, domain: str) -> alloc.InvalidParameterError:
    return alloc.InvalidParameterError(f"{key} must be {domain}, got {value!r}")


def _number(o: dict[str, Any], key: str, low: float, unit: str, *, strict: bool = False) -> None:
    x = o[key]
    if not (finite_number(x) and (x > low if strict else x >= low)):
        raise _bad(key, x, f"a finite number {'>' if strict else '>='} {low:g} ({unit})")


def _numbers(o: dict[str, Any], key: str, unit: str) -> None:
    """A number >= 0 or a non-empty sequence of them (one per wind phase)."""
    x = o[key]
    items = x if isinstance(x, (Sequence, np.ndarray)) and not isinstance(x, str) else (x,)
    if len(items) == 0 or not all(finite_number(v) and v >= 0 for v in items):
        raise _bad(key, x, f"a finite number >= 0 ({unit}) or a sequence of them, one per phase")


def _delay_steps(o: dict[str, Any], key: str) -> None:
    _number(o, key, 0.0, "s")
    steps = o[key] / o["dt"]
    if abs(steps - round(steps)) > 1e-9 * max(1.0, steps):
        raise _bad(key, o[key], f"a whole number of time steps dt = {o['dt']!r} s")


def _check(name: str, o: dict[str, Any], hexacopter: bool) -> None:
    dt, duration = o["dt"], o["duration"]
    if not (finite_number(dt) and finite_number(duration) and 0 < dt <= duration):
        raise alloc.InvalidParameterError(
            f"need 0 < dt <= duration, both finite (s), got dt={dt!r}, duration={duration!r}"
        )
    every = o["record_every"]
    if isinstance(every, bool) or not isinstance(every, numbers.Integral) or every < 1:
        raise _bad("record_every", every, "an integer >= 1 (steps between recorded rows)")
    vehicle_type = alloc.Hexacopter if hexacopter else alloc.TiltRotorVehicle
    if o["vehicle"] is not None and not isinstance(o["vehicle"], vehicle_type):
        raise _bad("vehicle", o["vehicle"], f"an alloc.{vehicle_type.__name__} or None")
    _delay_steps(o, "sensor_delay")
    _delay_steps(o, "actuator_delay")
    _number(o, "rotor_time_constant", 0.0, "s", strict=True)
    if not hexacopter:
        for key in TILT_GAINS:
            _number(o, key, 0.0, "1/s or 1/s²")
        _number(o, "servo_frequency", 0.0, "rad/s", strict=True)
        _number(o, "servo_damping", 0.0, "1")
        return
    _number(o, "mass", 0.0, "kg", strict=True)
    gains = o["yaw_gains"]
    if isinstance(gains, str):
        if gains not in YAW_GAINS:
            raise _bad(
                "yaw_gains",
                gains,
                f"one of {', '.join(map(repr, YAW_GAINS))}{did_you_mean(gains, list(YAW_GAINS))}"
                " or a pair (yaw, yaw_rate)",
            )
    elif not (
        isinstance(gains, (Sequence, np.ndarray))
        and len(gains) == 2
        and all(finite_number(g) and g >= 0 for g in gains)
    ):
        raise _bad("yaw_gains", gains, "a name or a pair (yaw, yaw_rate) of finite gains >= 0")
    if o["wind"] is not None and not callable(getattr(o["wind"], "at", None)):
        raise _bad("wind", o["wind"], "a Wind (anything whose .at(t) is the air velocity, m/s)")
    # Each rotor number and Failure is checked by Failure itself.
    if not isinstance(o["failures"], (Sequence, np.ndarray)) or isinstance(o["failures"], str):
        raise _bad(
            "failures", o["failures"], "a tuple of rotor numbers (1 to 6) or Failure objects"
        )
    if not isinstance(o["yaw_steps"], bool):
        raise _bad("yaw_steps", o["yaw_steps"], "True or False")
    _number(o, "failure_time", 0.0, "s")
    _number(o, "drag_linear", 0.0, "N·s/m")
    _number(o, "drag_quadratic", 0.0, "N·s²/m²")
    for key in ("position_gain", "velocity_gain", "velocity_integral_gain"):
        _number(o, key, 0.0, "1/s or 1/s²")
    _number(o, "attitude_gain", 0.0, "1/s")
    _number(o, "rate_gain", 0.0, "1/s")
    _number(o, "max_speed", 0.0, "m/s", strict=True)
    tilt = o["max_tilt"]
    if not (finite_number(tilt) and 0 < tilt < math.pi / 2):
        raise _bad("max_tilt", tilt, "an angle in (0, π/2) (rad)")
    if o["yaw_reserve_reading"] not in YAW_RESERVE_READINGS:
        raise _bad(
            "yaw_reserve_reading", o["yaw_reserve_reading"], f"one of {YAW_RESERVE_READINGS}"
        )
    fraction = o["yaw_reserve_fraction"]
    if not (finite_number(fraction) and 0 <= fraction <= 1):
        raise _bad("yaw_reserve_fraction", fraction, "a number in [0, 1]")
    _numbers(o, "wind_amplitude", "m/s")
    _numbers(o, "wind_frequency", "Hz")
    _numbers(o, "wind_start", "s")
    phases = {len(phases_of(o[k])) for k in ("wind_amplitude", "wind_frequency", "wind_start")}
    if len(phases - {1}) > 1:
        raise alloc.InvalidParameterError(
            "wind_amplitude, wind_frequency and wind_start must have one value or the same"
            f" number of phases, got {o['wind_amplitude']!r}, {o['wind_frequency']!r},"
            f" {o['wind_start']!r}"
        )
    velocity = o["gust_velocity"]
    if not (
        isinstance(velocity, (Sequence, np.ndarray))
        and len(velocity) == 3
        and all(finite_number(v) for v in velocity)
    ):
        raise _bad("gust_velocity", velocity, "3 finite numbers (m/s, world NED axes)")
    _number(o, "gust_start", 0.0, "s")
    _number(o, "gust_duration", 0.0, "s", strict=True)
    if o["gust_shape"] not in GUST_SHAPES:
        raise _bad("gust_shape", o["gust_shape"], f"one of {GUST_SHAPES}")


def phases_of(x: Any) -> tuple[float, ...]:
    """A number or a sequence of numbers as a tuple of floats."""
    if isinstance(x, (Sequence, np.ndarray)):
        return tuple(float(v) for v in x)
    return (float(x),)


def delay_steps(o: dict[str, Any], key: str) -> int:
    return round(o[key] / o["dt"])
