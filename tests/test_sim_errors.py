"""Bad simulator input raises `alloc.InvalidParameterError` naming it, before the run."""

import math
import re
from types import SimpleNamespace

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


HEXA_FIELDS = ("omega", "achieved", "saturated")
TILT_FIELDS = ("omega", "tilt", "achieved", "status", "violations")


class Tampered:
    """A real allocator whose results, copied into a namespace, `change` edits: on call
    `at` only, or on every call if `at` is None."""

    def __init__(self, inner, fields, change=None, at=0):
        self.inner, self.fields, self.change, self.at = inner, fields, change, at
        self.calls = 0

    def allocate(self, u):
        r = self.inner.allocate(u)
        out = SimpleNamespace(**{name: getattr(r, name) for name in self.fields})
        if self.change and self.at in (None, self.calls):
            self.change(out)
        self.calls += 1
        return out


def _hexa(change=None, at=0):
    hexa = alloc.Hexacopter.ducard_hua_2023()
    return Tampered(alloc.WCA(hexa, yaw_reserve=sim.wca_yaw_reserve(hexa)), HEXA_FIELDS, change, at)


def _tilt(change=None, at=0):
    vehicle = alloc.TiltRotorVehicle.nery_bezerra_santos()
    return Tampered(alloc.TiltAllocator(vehicle), TILT_FIELDS, change, at)


def _set(**values):
    def change(r):
        for name, value in values.items():
            setattr(r, name, value)

    return change


def _drop(name):
    return lambda r: delattr(r, name)


OMEGA_MAX = alloc.Hexacopter.ducard_hua_2023().omega_max


@pytest.mark.parametrize(
    ("change", "match"),
    [
        (_set(omega=np.full(6, math.nan)), r"omega holds NaN or infinities"),
        (_set(omega=np.array([500.0] * 5 + [math.inf])), r"omega holds NaN or infinities"),
        (_set(omega=np.zeros(6)), r"omega .* rad/s leaves the speed limits"),
        (_set(omega=np.full(6, 2 * OMEGA_MAX)), r"omega .* rad/s leaves the speed limits"),
        (_set(omega=np.full(5, 500.0)), r"omega has shape \(5,\), expected \(6,\)"),
        (_set(omega=np.full((1, 6), 500.0)), r"omega has shape \(1, 6\), expected \(6,\)"),
        (_set(omega=["fast"] * 6), r"omega is not numeric"),
        (_set(achieved=np.zeros(6)), r"achieved has shape \(6,\), expected \(4,\)"),
        (_set(achieved=np.full(4, math.nan)), r"achieved holds NaN"),
        (_set(saturated="no"), r"saturated must be a bool, got 'no'"),
        (_drop("omega"), r"its result SimpleNamespace has no 'omega'"),
        (_drop("saturated"), r"has no 'saturated'"),
    ],
)
def test_hexa_allocator_first_result(change, match):
    allocator = _hexa(change)
    with pytest.raises(alloc.InvalidParameterError, match=match) as info:
        sim.run_scenario("wind", allocator, **SHORT)
    assert allocator.calls == 1  # refused before the run went on
    assert "allocator 'Tampered'" in str(info.value)
    assert "allocate(u) must return an object with omega (6 rotor speeds, rad/s" in str(info.value)


@pytest.mark.parametrize(
    ("change", "match"),
    [
        (_set(tilt=np.full(6, math.nan)), r"tilt holds NaN or infinities"),
        (_set(tilt=np.full(6, 2.0)), r"tilt .* rad leaves \[-tilt_max, tilt_max\]"),
        (_set(omega=np.full(6, 1e4)), r"omega .* leaves the speed limits"),
        (_set(omega=np.full(4, 300.0)), r"omega has shape \(4,\), expected \(6,\)"),
        (_set(achieved=np.zeros(4)), r"achieved has shape \(4,\), expected \(6,\)"),
        (_set(status=None), r"status must be a str, got None"),
        (_set(violations=-1), r"violations must be an int >= 0, got -1"),
        (_set(violations=0.5), r"violations must be an int >= 0, got 0.5"),
        (_drop("tilt"), r"has no 'tilt'"),
    ],
)
def test_tilt_allocator_first_result(change, match):
    allocator = _tilt(change)
    with pytest.raises(alloc.InvalidParameterError, match=match) as info:
        sim.run_scenario("tilt-pose", allocator, **SHORT)
    assert allocator.calls == 1
    assert "tilt (n angles, rad, finite, within [-tilt_max, tilt_max])" in str(info.value)


@pytest.mark.parametrize(
    ("make", "change", "scenario"),
    [
        (_hexa, _set(omega=np.full(6, math.nan)), "wind"),
        (_hexa, _set(omega=np.array([500.0] * 5 + [-math.inf])), "failure-1"),
        (_tilt, _set(tilt=np.full(6, math.nan)), "tilt-pose"),
    ],
)
def test_non_finite_later_result_names_the_step(make, change, scenario):
    allocator = make(change, at=3)
    with pytest.raises(
        alloc.InvalidParameterError, match=r"NaN or infinities at step 3 \(t = 0\.003 s\)"
    ):
        sim.run_scenario(scenario, allocator, **SHORT)
    assert allocator.calls == 4  # nothing integrated after it


def test_wrong_count_later_names_the_step():
    allocator = _hexa(_set(omega=np.full(7, 500.0)), at=2)
    with pytest.raises(alloc.InvalidParameterError, match=r"wrong count of values at step 2"):
        sim.run_scenario("wind", allocator, **SHORT)


@pytest.mark.parametrize("scenario", ["wind", "tilt-pose"])
def test_allocator_without_allocate(no_run, scenario):
    for thing in (object(), alloc.Hexacopter.ducard_hua_2023(), 3):
        _refused(
            r"allocator must be a name or an object with an allocate method",
            scenario,
            allocator=thing,
        )


def test_a_faithful_custom_allocator_flies_the_same():
    wca = sim.run_scenario("yaw-tuned", "wca", duration=0.2)
    as_lists = _hexa(lambda r: setattr(r, "omega", r.omega.tolist()), at=None)
    mine = sim.run_scenario("yaw-tuned", as_lists, duration=0.2)
    assert mine.allocator == "Tampered"
    np.testing.assert_array_equal(wca.position, mine.position)
    np.testing.assert_array_equal(wca.rotor_speed, mine.rotor_speed)
    proposed = sim.run_scenario("tilt-pose", duration=0.05)
    np.testing.assert_array_equal(
        proposed.position, sim.run_scenario("tilt-pose", _tilt(), duration=0.05).position
    )
