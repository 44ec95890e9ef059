"""Bad simulator input raises `alloc.InvalidParameterError` naming it, before the run."""

import math
import re

import numpy as np
import pytest

import alloc
from alloc import sim
from alloc.sim import scenarios
from alloc.sim.hexacopter import Failure

SHORT = {"duration": 0.02}


@pytest.fixture
def no_run(monkeypatch):
    """The run itself must not start: every check comes before it."""

    def started(*args, **kwargs):
        raise AssertionError("the run started before the overrides were checked")

    monkeypatch.setattr(scenarios, "_run", started)


def _refused(match, scenario="wind", **overrides):
    with pytest.raises(alloc.InvalidParameterError, match=match):
        sim.run_scenario(scenario, **overrides)


@pytest.mark.parametrize("value", [0, -3, 2.5, True, "10", None])
def test_record_every(no_run, value):
    _refused(
        re.escape("record_every must be an integer >= 1") + ".*" + re.escape(repr(value)),
        record_every=value,
    )
    _refused("record_every", "tilt-pose", record_every=value)


@pytest.mark.parametrize("value", [0, 0.0, -2.8, math.nan, math.inf, "heavy", None])
def test_mass(no_run, value):
    _refused(r"mass must be a finite number > 0 \(kg\), got " + re.escape(repr(value)), mass=value)


@pytest.mark.parametrize(
    "overrides",
    [
        {"dt": math.nan},
        {"dt": 0.0},
        {"dt": -1e-3},
        {"dt": "fast"},
        {"duration": math.inf},
        {"duration": 0.0},
        {"duration": 1e-4},
    ],
)
def test_time_step_and_duration(no_run, overrides):
    _refused(r"need 0 < dt <= duration", **overrides)


@pytest.mark.parametrize("as_failure", [False, True])
@pytest.mark.parametrize("rotor", [7, 0, -1, np.int64(9), 1.0, True, "1"], ids=repr)
def test_failed_rotor_out_of_range(no_run, rotor, as_failure):
    with pytest.raises(
        alloc.InvalidParameterError,
        match=r"Failure rotor must be an integer from 1 to 6 \(rotors are numbered from 1\), "
        + re.escape(f"got {rotor!r}"),
    ):
        sim.run_scenario("failure-1", failures=(Failure(rotor, 0.0) if as_failure else rotor,))


def test_rotor_zero_is_refused_not_rotor_6():
    """Rotor 0 used to fail rotor 6 through Python's negative indexing."""
    with pytest.raises(alloc.InvalidParameterError, match="got 0"):
        Failure(0, 0.0)


@pytest.mark.parametrize(
    ("args", "match"),
    [
        ((1, -1.0), "time"),
        ((1, math.nan), "time"),
        ((1, math.inf), "time"),
        ((1, "soon"), "time"),
        ((1, 0.0, 1.5), "effectiveness"),
        ((1, 0.0, -0.1), "effectiveness"),
        ((1, 0.0, math.nan), "effectiveness"),
    ],
)
def test_failure_time_and_effectiveness(args, match):
    with pytest.raises(alloc.InvalidParameterError, match=f"Failure {match} must be .*, got"):
        Failure(*args)


@pytest.mark.parametrize("failures", [1, Failure(1, 0.0), None])
def test_failures_must_be_a_sequence(no_run, failures):
    _refused(r"failures must be a tuple of rotor numbers", failures=failures)


def test_misspelled_override_names_the_accepted_ones(no_run):
    with pytest.raises(alloc.InvalidParameterError) as info:
        sim.run_scenario("failure-1", failure=(1, 4))
    text = str(info.value)
    assert "unknown override 'failure' for scenario 'failure-1'" in text
    assert "(did you mean 'failures'?)" in text
    assert "accepted: duration, dt, record_every, vehicle, mass, yaw_gains" in text
    _refused(r"unknown override 'colour' for scenario 'wind'; accepted: ", colour="red")
    _refused(r"unknown override 'recordevery' .*did you mean 'record_every'", recordevery=5)


def test_hexacopter_overrides_are_unknown_to_the_tilt_scenario(no_run):
    _refused(r"unknown override 'mass' for scenario 'tilt-pose'", "tilt-pose", mass=0.5)
    _refused(r"unknown override 'failures'", "tilt-pose", failures=(1,))


def test_unknown_scenario_suggests_a_close_one():
    _refused(r"unknown scenario 'wnd' \(did you mean 'wind'\?\); known: wind, ", "wnd")


@pytest.mark.parametrize(
    ("value", "match"),
    [
        ("tund", r"yaw_gains must be one of 'slow', 'tuned', 'detuned' \(did you mean 'tuned'"),
        ((1.0,), "yaw_gains must be a name or a pair"),
        ((math.nan, 1.0), "yaw_gains must be a name or a pair"),
        ((-1.0, 2.0), "yaw_gains must be a name or a pair"),
        (3.0, "yaw_gains must be a name or a pair"),
    ],
)
def test_yaw_gains(no_run, value, match):
    _refused(match, yaw_gains=value)


def test_other_override_types(no_run):
    _refused(r"wind must be a Wind .*got 'strong'", wind="strong")
    _refused(r"yaw_steps must be True or False, got 'yes'", yaw_steps="yes")
    tilt_vehicle = alloc.TiltRotorVehicle.nery_bezerra_santos()
    _refused(r"vehicle must be an alloc.Hexacopter", vehicle=tilt_vehicle)
    _refused(
        r"vehicle must be an alloc.TiltRotorVehicle",
        "tilt-pose",
        vehicle=alloc.Hexacopter.ducard_hua_2023(),
    )


def test_valid_overrides_still_run():
    base = sim.run_scenario("wind", duration=0.05, record_every=5)
    same = sim.run_scenario(
        "wind", duration=0.05, record_every=np.int64(5), yaw_gains=np.array([3.0, 6.0])
    )
    np.testing.assert_array_equal(base.position, same.position)
    r = sim.run_scenario(
        "failure-1",
        duration=0.05,
        failures=(np.int64(1), Failure(4, 0.01, 0.5)),
        mass=np.float64(3.0),
        vehicle=None,
    )
    assert len(r.time) == 5 and not r.metrics["crashed"]
