"""`sweep`: variants in lockstep give the runs `run_scenario` gives one by one, here or on
any executor; a crashed variant leaves the others alone."""

import math
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import pytest

import alloc
from alloc import sim
from alloc.sim import progress
from alloc.sim.hexacopter import Failure

ARRAYS = ("time", "position", "position_ref", "attitude", "attitude_ref", "rotor_speed")
ARRAYS += ("command", "achieved")


def assert_same_run(a, b, rtol=1e-9, atol=1e-9):
    assert (a.scenario, a.allocator) == (b.scenario, b.allocator)
    for name in ARRAYS:
        x, y = getattr(a, name), getattr(b, name)
        assert x.shape == y.shape, name
        np.testing.assert_allclose(x, y, rtol=rtol, atol=atol, err_msg=name)
    assert a.metrics.keys() == b.metrics.keys()
    for key, value in a.metrics.items():
        if isinstance(value, float):
            assert value == pytest.approx(b.metrics[key], rel=rtol, abs=atol), key
        else:
            assert value == b.metrics[key], key


def assert_identical(results, others):
    assert len(results) == len(others)
    for a, b in zip(results, others):
        assert_same_run(a, b, rtol=0, atol=0)


COMMON = {"duration": 0.3, "dt": 2e-3, "record_every": 5, "failure_time": 0.1}
VARIANTS = [
    {},
    {"mass": 3.3, "drag_linear": 0.6, "drag_quadratic": 0.0},
    {"failures": (1,)},
    {"failures": (1, Failure(4, 0.2, 0.5), Failure(4, 0.3, 0.2))},
    {"yaw_gains": "detuned", "yaw_steps": True, "rotor_time_constant": 0.05},
    {"wind_amplitude": (2.0, 4.0), "wind_frequency": 1.0, "wind_start": (0.0, 0.2)},
    {"gust_velocity": (3.0, -2.0, 1.0), "gust_start": 0.05, "gust_shape": "1-cosine"},
    {"yaw_reserve_fraction": 0.2, "yaw_reserve_reading": "hover-thrust"},
    {"position_gain": 2.0, "attitude_gain": 9.0, "max_tilt": 0.4, "max_speed": 1.0},
    {"sensor_delay": 0.004, "actuator_delay": 0.002},  # a lockstep group of its own
    {"dt": 1e-3},  # another time grid
    {"vehicle": alloc.Hexacopter(mu=2.5e-5, kappa=4e-7, arm=0.3, omega_min=100, omega_max=900)},
]


@pytest.mark.parametrize("allocator", ["wca", "cca"])
def test_sweep_is_run_scenario_one_by_one(allocator):
    variants = [v for v in VARIANTS if allocator == "wca" or "yaw_reserve_fraction" not in v]
    results = sim.sweep("failure-1-4", allocator, variants, **COMMON)
    for v, r in zip(variants, results):
        assert_same_run(r, sim.run_scenario("failure-1-4", allocator, **{**COMMON, **v}))


class RowByRow:
    """An allocator with only `allocate` (no batch)."""

    def __init__(self):
        self.inner = alloc.CCA(alloc.Hexacopter.ducard_hua_2023())

    def allocate(self, u):
        return self.inner.allocate(u)


def test_objects_with_only_allocate_are_called_row_by_row():
    variants = VARIANTS[:3]
    results = sim.sweep("wind", RowByRow(), variants, **COMMON)
    assert {r.allocator for r in results} == {"RowByRow"}
    for v, r in zip(variants, results):
        assert_same_run(r, sim.run_scenario("wind", RowByRow(), **{**COMMON, **v}))
        assert_same_run(r, sim.run_scenario("wind", "cca", **{**COMMON, **v}) | _label("RowByRow"))


def _label(name):
    class Relabel:
        def __ror__(self, r):
            r.allocator = name
            return r

    return Relabel()


def test_a_crashed_variant_freezes_and_leaves_the_others_alone():
    # Every rotor out at 0 s and no drag: free fall from 10 m, ground contact at
    # sqrt(2 h / g) = 1.428 s (seen at the first recorded step after it).
    fall = {"failures": (1, 2, 3, 4, 5, 6), "failure_time": 0.0, "drag_linear": 0.0}
    fall["drag_quadratic"] = 0.0
    calm = [{"duration": 1.5, "dt": 5e-3, "record_every": 1}, {"mass": 3.0}]
    calm[1] = {**calm[0], **calm[1]}
    results = sim.sweep("wind", "wca", [calm[0], {**calm[0], **fall}, calm[1]])
    fallen = results[1].metrics
    assert fallen["crashed"] and fallen["crash_reason"] == "ground contact"
    assert 0 <= fallen["crash_time"] - math.sqrt(2 * 10 / 9.81) < 5e-3 + 1e-9
    assert results[1].time[-1] == fallen["crash_time"]
    assert_same_run(results[1], sim.run_scenario("wind", "wca", **{**calm[0], **fall}))
    assert_identical([results[0], results[2]], sim.sweep("wind", "wca", calm))
    assert not results[0].metrics["crashed"] and not results[2].metrics["crashed"]


def test_tilt_variants_run_one_by_one():
    variants = [{"rate_gain": 6.0}, {"servo_damping": 0.5}]
    results = sim.sweep("tilt-pose", None, variants, duration=0.05)
    for v, r in zip(variants, results):
        assert_same_run(r, sim.run_scenario("tilt-pose", **v, duration=0.05), rtol=0, atol=0)


SHORT = {"duration": 0.1, "dt": 2e-3}
SMALL = [{"mass": 2.6}, {"mass": 3.0}, {"failures": (2,), "failure_time": 0.05}]


def test_thread_and_process_pools_give_the_local_results():
    local = sim.sweep("wind", "wca", SMALL, **SHORT)
    with ThreadPoolExecutor(2) as pool:
        assert_identical(sim.sweep("wind", "wca", SMALL, executor=pool, **SHORT), local)
    with ProcessPoolExecutor(2) as pool:
        wca = alloc.WCA(alloc.Hexacopter.ducard_hua_2023(), yaw_reserve=0.05)
        mine = sim.sweep("wind", wca, SMALL, **SHORT)
        assert_identical(sim.sweep("wind", "wca", SMALL, executor=pool, **SHORT), local)
        assert_identical(sim.sweep("wind", wca, SMALL, executor=pool, **SHORT), mine)


def test_a_local_dask_cluster_gives_the_local_results():
    distributed = pytest.importorskip("dask.distributed")  # the `dask` extra (in `test`)
    local = sim.sweep("wind", "wca", SMALL, **SHORT)
    with (
        distributed.LocalCluster(
            n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        remote = sim.sweep("wind", "wca", SMALL, executor=client.get_executor(), **SHORT)
    assert_identical(remote, local)


@pytest.mark.parametrize(
    ("args", "kwargs", "match"),
    [
        (([{}, {"colour": 1}],), {}, r"variant 1: unknown override 'colour'"),
        (([{}, {"mass": -1.0}],), {}, r"variant 1: mass must be a finite number > 0"),
        (([{}],), {"mass": "heavy"}, r"variant 0: mass must be"),
        (({"mass": 3.0},), {}, r"variants must be a list of dicts"),
        (([3.0],), {}, r"variant 0 must be a dict of overrides, got 3.0"),
        (([{}],), {"executor": "pool"}, r"executor must be a concurrent.futures.Executor"),
    ],
)
def test_bad_variants_are_named_before_anything_runs(args, kwargs, match):
    with pytest.raises(alloc.InvalidParameterError, match=match):
        sim.sweep("wind", "wca", *args, **kwargs)


def test_progress_bar_only_where_asked(monkeypatch, capsys):
    monkeypatch.setenv("CI", "true")
    assert not progress.wanted(None)
    assert progress.wanted(True) and not progress.wanted(False)
    pytest.importorskip("rich")
    with progress.bar(3, "test", enabled=True) as advance:
        for _ in range(3):
            advance(1)
    r = sim.sweep("wind", "wca", [{}], progress=True, duration=0.01)
    assert len(r) == 1 and capsys.readouterr().out == ""
