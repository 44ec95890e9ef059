"""Every unstated setting is an override of `run_scenario`: read, checked, defaulted once."""

import math
import re

import numpy as np
import pytest

import alloc
from alloc import sim
from alloc.sim import overrides as ov
from alloc.sim import scenarios
from alloc.sim.wind import Gust, Wind

SHORT = {"duration": 0.3, "dt": 2e-3}


def _same(a, b):
    for name in ("time", "position", "attitude", "rotor_speed", "command", "achieved"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    assert a.metrics == b.metrics


@pytest.mark.parametrize("name", ["wind", "failure-1-4", "yaw-tuned", "payload-3.4", "tilt-pose"])
def test_documented_defaults_given_explicitly_are_the_default_run(name):
    hexacopter = name in scenarios.HEXA_SCENARIOS
    defaults = ov.HEXA_DEFAULTS if hexacopter else ov.TILT_DEFAULTS
    settings = scenarios.HEXA_SCENARIOS.get(name) or scenarios.TILT_SCENARIOS[name]
    explicit = {**defaults, **settings, "duration": 0.6}
    explicit["vehicle"] = (
        alloc.Hexacopter.ducard_hua_2023()
        if hexacopter
        else alloc.TiltRotorVehicle.nery_bezerra_santos()
    )
    if name == "failure-1-4":
        explicit["failure_time"] = 0.2  # so that the failures happen within the run
    nothing = {"duration": 0.6, "failure_time": 0.2} if name == "failure-1-4" else {"duration": 0.6}
    _same(sim.run_scenario(name, **nothing), sim.run_scenario(name, **explicit))


# Each override with a value that must change a short run (the run reads it).
CHANGES = [
    ("wind", "drag_linear", 0.6),
    ("wind", "drag_quadratic", 0.3),
    ("wind", "rotor_time_constant", 0.05),
    ("wind", "position_gain", 2.0),
    ("wind", "velocity_gain", 2.0),
    ("wind", "velocity_integral_gain", 1.0),
    ("wind", "attitude_gain", 4.0),
    ("wind", "rate_gain", 30.0),
    ("wind", "max_speed", 0.01),
    ("wind", "max_tilt", 0.01),
    ("wind", "wind_amplitude", 3.0),
    ("wind", "wind_frequency", (0.2, 0.4)),
    ("wind", "wind_start", 0.1),
    ("wind", "sensor_delay", 0.01),
    ("wind", "actuator_delay", 0.01),
    ("wind", "mass", 3.0),
    ("failure-1", "yaw_gains", "slow", {"failure_time": 0.0}),
    ("failure-1", "gust_start", 0.1),
    ("failure-1", "failure_time", 0.1),
    ("tilt-pose", "rotor_time_constant", 0.05),
    ("tilt-pose", "position_gain", 2.0),
    ("tilt-pose", "velocity_gain", 3.0),
    ("tilt-pose", "attitude_gain", 8.0),
    ("tilt-pose", "rate_gain", 4.0),
    ("tilt-pose", "servo_frequency", 50.0),
    ("tilt-pose", "servo_damping", 0.3),
    ("tilt-pose", "sensor_delay", 0.01),
    ("tilt-pose", "actuator_delay", 0.01),
]


@pytest.mark.parametrize("change", CHANGES, ids=lambda c: f"{c[0]}-{c[1]}")
def test_every_override_is_read(change):
    name, key, value, *extra = change
    base = sim.run_scenario(name, **SHORT, **(extra[0] if extra else {}))
    changed = sim.run_scenario(name, **SHORT, **(extra[0] if extra else {}), **{key: value})
    assert not np.array_equal(base.position, changed.position) or not np.array_equal(
        base.attitude, changed.attitude
    )


def test_gust_overrides_shape_the_wind():
    early = {"gust_start": 0.0, "gust_duration": 0.2, "failures": ()}
    step = scenarios.hexacopter_wind({**ov.HEXA_DEFAULTS, **early, "gust_velocity": (4, 2, 0)})
    cosine = scenarios.hexacopter_wind(
        {**ov.HEXA_DEFAULTS, **early, "gust_velocity": (4, 2, 0), "gust_shape": "1-cosine"}
    )
    assert step.at(0.05) == (4.0, 2.0, 0.0) == step.at(0.0)
    np.testing.assert_allclose(cosine.at(0.05), (2.0, 1.0, 0.0), atol=1e-12)  # a quarter in
    np.testing.assert_allclose(cosine.at(0.1), (4.0, 2.0, 0.0), atol=1e-12)  # the peak
    assert cosine.at(0.0) == (0.0, 0.0, 0.0) and step.at(0.2) == (0.0, 0.0, 0.0)
    base = dict(SHORT, gust_start=0.05)
    runs = [
        sim.run_scenario("failure-1", **base, **extra)
        for extra in ({}, {"gust_shape": "1-cosine"}, {"gust_duration": 0.1})
    ]
    for other in runs[1:]:
        assert not np.array_equal(runs[0].position, other.position)


def test_the_wind_scenario_is_eq_50():
    wind = scenarios.hexacopter_wind({**ov.HEXA_DEFAULTS, **scenarios.HEXA_SCENARIOS["wind"]})
    for t in (0.3, 19.9, 20.0, 33.3):
        v, f = (7.0, 0.5) if t < 20 else (7.5, 0.4)
        np.testing.assert_allclose(
            wind.at(t), (v * math.sin(2 * math.pi * f * t), v * math.cos(2 * math.pi * f * t), 0)
        )


def test_yaw_reserve_readings():
    hexa = alloc.Hexacopter.ducard_hua_2023()
    max_thrust = scenarios.yaw_reserve(hexa, "max-thrust", 0.05, 2.8)
    assert max_thrust == pytest.approx(0.0552, abs=5e-5)  # the value the docs state
    hover = scenarios.yaw_reserve(hexa, "hover-thrust", 0.05, 2.8)
    assert hover / max_thrust == pytest.approx(2.8 * 9.81 / hexa.thrust_max)
    torque = scenarios.yaw_reserve(hexa, "max-yaw-torque", 0.05, 2.8)
    assert torque == pytest.approx(0.05 * hexa.yaw_torque_max)
    # A larger reserve lets WCA follow the yaw steps more closely.
    runs = {
        f: sim.run_scenario(
            "yaw-tuned", "wca", duration=6.0, dt=2e-3, yaw_reserve_fraction=f
        ).metrics["yaw_rmse"]
        for f in (0.02, 0.2)
    }
    assert runs[0.2] < runs[0.02]


@pytest.mark.parametrize(
    ("overrides", "match"),
    [
        ({"drag_linear": -0.1}, r"drag_linear must be a finite number >= 0 \(N·s/m\), got -0.1"),
        ({"drag_quadratic": math.nan}, r"drag_quadratic must be a finite number >= 0"),
        ({"rotor_time_constant": 0.0}, r"rotor_time_constant must be a finite number > 0 \(s\)"),
        ({"rate_gain": "high"}, r"rate_gain must be a finite number >= 0 .*got 'high'"),
        ({"max_speed": 0}, r"max_speed must be a finite number > 0 \(m/s\)"),
        ({"max_tilt": 2.0}, r"max_tilt must be an angle in \(0, π/2\) \(rad\), got 2.0"),
        ({"yaw_reserve_fraction": 1.5}, r"yaw_reserve_fraction must be a number in \[0, 1\]"),
        ({"yaw_reserve_reading": "torque"}, r"yaw_reserve_reading must be one of"),
        ({"wind_amplitude": -7.0}, r"wind_amplitude must be a finite number >= 0 \(m/s\)"),
        ({"wind_frequency": ()}, r"wind_frequency must be"),
        ({"wind_amplitude": (1, 2), "wind_start": (0, 1, 2)}, r"the same number of phases"),
        ({"gust_velocity": (1.0, 2.0)}, r"gust_velocity must be 3 finite numbers"),
        ({"gust_duration": 0.0}, r"gust_duration must be a finite number > 0"),
        ({"gust_shape": "square"}, r"gust_shape must be one of \('step', '1-cosine'\)"),
        ({"sensor_delay": 0.0015}, r"sensor_delay must be a whole number of time steps"),
        ({"actuator_delay": -1e-3}, r"actuator_delay must be a finite number >= 0 \(s\)"),
        ({"failure_time": math.inf}, r"failure_time must be a finite number >= 0"),
        ({"wind": Wind(), "wind_amplitude": 3.0}, r"wind \(a Wind object\) replaces wind_ampl"),
        ({"allocator": "cca", "yaw_reserve_fraction": 0.1}, r"allocator built by name \"wca\""),
    ],
)
def test_bad_overrides_are_named(overrides, match, monkeypatch):
    def started(*args, **kwargs):
        raise AssertionError("the run started before the overrides were checked")

    monkeypatch.setattr(scenarios, "_run", started)
    with pytest.raises(alloc.InvalidParameterError, match=match):
        sim.run_scenario("wind", **overrides)


def test_tilt_overrides_are_checked_and_hexacopter_ones_unknown():
    with pytest.raises(alloc.InvalidParameterError, match=r"servo_damping must be"):
        sim.run_scenario("tilt-pose", servo_damping=-1.0)
    with pytest.raises(alloc.InvalidParameterError) as info:
        sim.run_scenario("tilt-pose", drag_linear=0.1)
    accepted = re.search(r"accepted: (.*)$", str(info.value)).group(1).split(", ")
    assert accepted == list(ov.accepted(False)) and "drag_linear" not in accepted


def test_gust_factor_is_zero_outside_and_one_inside_for_a_step():
    g = Gust((1.0, 0.0, 0.0), 1.0, 2.0)
    assert [g.factor(t) for t in (0.99, 1.0, 1.5, 2.0)] == [0.0, 1.0, 1.0, 0.0]
