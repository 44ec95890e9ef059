"""What once hung, panicked, aborted or returned NaN: each case runs in a fresh interpreter
with a time limit, so a hang or a crash fails this test instead of the whole run."""

import math
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import alloc

TILT = "kf=2.5e-5, kt=5e-7, omega_min=100.0, omega_max=500.0, tilt_max=1.0"


def run_isolated(code: str, timeout: float = 60.0) -> subprocess.CompletedProcess:
    """`code` in a fresh interpreter; it must print OK on its last line."""
    program = "import math, numpy as np, alloc\n" + textwrap.dedent(code) + "\nprint('OK')\n"
    try:
        done = subprocess.run(
            [sys.executable, "-c", program], capture_output=True, text=True, timeout=timeout
        )
    except subprocess.TimeoutExpired:
        pytest.fail(f"hung for {timeout} s:\n{code}")
    assert done.returncode == 0, f"exit {done.returncode}:\n{done.stderr[-2000:]}"
    assert done.stdout.strip().endswith("OK"), done.stdout
    return done


def expect_error(call: str, error: str = "InvalidParameterError", match: str = "") -> str:
    return f"""
    try:
        {call}
    except alloc.{error} as e:
        assert {match!r} in str(e), str(e)
    else:
        raise SystemExit("no error from: {call}")
    """


@pytest.mark.parametrize(
    ("change", "named"),
    [
        ("kt=1e308", "kt"),
        ("kf=1e-320", "kf"),
        ("omega_max=1e200", "omega_max"),
    ],
)
def test_tilt_vehicles_that_hung_or_overflowed_are_refused(change, named):
    params = ", ".join(p for p in TILT.split(", ") if not p.startswith(change.split("=")[0]))
    call = f"alloc.TiltRotorVehicle.regular(6, 0.25, {params}, {change})"
    run_isolated(expect_error(call, match=named))


@pytest.mark.parametrize("arm", ["1e155", "1e-170", "1e308", "5e-324"])
def test_extreme_arms_never_panic(arm):
    run_isolated(
        f"""
    try:
        veh = alloc.TiltRotorVehicle.regular(6, {arm}, {TILT})
    except alloc.AllocError:
        pass
    else:
        r = alloc.TiltPseudoInverse(veh).allocate([0, 0, 1, 0, 0, 0])
        assert np.all(np.isfinite(r.omega))
    """
    )


@pytest.mark.parametrize("n", ["2**62", "10**12", "-1", "0", "1", "True", "2.0"])
def test_absurd_rotor_counts_are_parameter_errors(n):
    run_isolated(
        expect_error(
            f"alloc.TiltRotorVehicle.regular({n}, 0.25, {TILT})", match="n must be an integer"
        )
    )


@pytest.mark.parametrize(
    "kwargs",
    [
        "omega_min=1e155, omega_max=1e156",
        "omega_min=1e-200, omega_max=800.0",
    ],
)
def test_hexacopters_that_gave_inf_or_nan_are_refused(kwargs):
    with pytest.raises(alloc.InvalidParameterError, match="omega_min²"):
        eval(f"alloc.Hexacopter(mu=1.55899e-5, kappa=2.62212e-7, arm=0.277, {kwargs})")
    with pytest.raises(alloc.InvalidParameterError, match="mu"):
        alloc.Hexacopter(mu=5e-324, kappa=2.6e-7, arm=0.277, omega_min=200.0, omega_max=800.0)


def test_a_batch_too_large_for_memory_is_a_memory_error():
    """Under an address-space limit just above what the commands take, the results cannot be
    allocated: MemoryError, for the hexacopter (NumPy arrays) and the tilt batches (buffers)."""
    run_isolated(
        f"""
    import resource
    V = np.zeros((2_000_000, 4)); V[:, 0] = 30.0
    U = np.zeros((200_000, 6)); U[:, 2] = 5.0
    hexa = alloc.Hexacopter.ducard_hua_2023()
    veh = alloc.TiltRotorVehicle.regular(64, 1.0, {TILT})
    pinv = alloc.TiltPseudoInverse(veh)
    with open("/proc/self/status") as f:
        vm = next(int(l.split()[1]) for l in f if l.startswith("VmSize")) * 1024
    resource.setrlimit(resource.RLIMIT_AS, (vm + 100 * 2**20, resource.RLIM_INFINITY))
    for call in (lambda: alloc.WCA(hexa).allocate_batch(V), lambda: pinv.allocate_batch(U)):
        try:
            call()
        except MemoryError:
            pass
        else:
            raise SystemExit("no MemoryError")
    """
    )


def test_nothing_returns_nan_for_the_largest_finite_commands():
    hexa = alloc.Hexacopter.ducard_hua_2023()
    big = np.finfo(float).max
    V = np.array(
        [
            [s * big, t * big, u * big, w * big]
            for s in (-1, 1)
            for t in (-1, 0, 1)
            for u in (-1, 0, 1)
            for w in (-1, 0, 1)
        ]
    )
    for allocator in (alloc.WCA(hexa, yaw_reserve=0.05), alloc.CCA(hexa)):
        b = allocator.allocate_batch(V)
        for name in ("omega", "omega_sq", "achieved", "weights"):
            assert np.all(np.isfinite(getattr(b, name))), name
        assert np.all((b.omega >= hexa.omega_min) & (b.omega <= hexa.omega_max))
    veh = alloc.TiltRotorVehicle.nery_bezerra_santos()
    U = np.full((4, 6), big) * np.array([[1], [-1], [1e-300], [0]])
    for allocator in (
        alloc.TiltAllocator(veh),
        alloc.TiltRelaxed(veh),
        alloc.TiltPseudoInverse(veh),
    ):
        b = allocator.allocate_batch(U)
        for name in ("omega", "tilt", "thrust", "achieved"):
            assert np.all(np.isfinite(getattr(b, name))), (type(allocator).__name__, name)
        # The objective itself exceeds the float range for such wrenches: ±inf, never NaN.
        assert not np.any(np.isnan(b.cost))
        assert not math.isnan(allocator.allocate(U[0]).cost)
