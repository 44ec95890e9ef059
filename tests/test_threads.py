"""Allocators shared between threads: hexacopter allocators are immutable and run
concurrently; a tilt allocator serialises its calls. Nothing raises 'Already borrowed' or
panics on a borrow conflict; a long batch honours Ctrl-C."""

import subprocess
import sys
import textwrap
import threading

import numpy as np
import pytest

import alloc
from conftest import wild_commands


def run_threads(target, count=4):
    errors = []

    def guarded(i):
        try:
            target(i)
        except BaseException as e:
            errors.append(e)

    threads = [threading.Thread(target=guarded, args=(i,)) for i in range(count)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return errors


@pytest.mark.parametrize("make", [alloc.TiltAllocator, alloc.TiltRelaxed, alloc.TiltPseudoInverse])
def test_a_shared_tilt_allocator_serialises_and_gives_the_sequential_results(make):
    veh = alloc.TiltRotorVehicle.nery_bezerra_santos()
    rng = np.random.default_rng(11)
    U = rng.normal(0, 1, (4, 20, 6)) + np.array([0, 0, 5.0, 0, 0, 0])
    expected = [[make(veh).allocate(u).thrust for u in chunk] for chunk in U]
    shared = make(veh)
    got = [[None] * 20 for _ in range(4)]

    def work(i):
        for j, u in enumerate(U[i]):
            got[i][j] = shared.allocate(u).thrust
        shared.allocate_batch(U[i])

    assert run_threads(work) == []
    # Without smoothing the optimum does not depend on the allocator's history; two solves
    # of it agree to the interior-point tolerance (1e-8 on the gap; 1.6e-9 N seen).
    for i in range(4):
        for j in range(20):
            np.testing.assert_allclose(got[i][j], expected[i][j], rtol=0, atol=1e-6)


def test_hexa_batches_into_one_out_from_many_threads():
    """Concurrent writers of one `out` either run or get a typed error, never a panic."""
    wca = alloc.WCA(alloc.Hexacopter.ducard_hua_2023(), yaw_reserve=0.05)
    V = wild_commands(np.random.default_rng(12), 50_000)
    out = wca.allocate_batch(V)
    outcomes = []

    def work(i):
        for _ in range(20):
            try:
                wca.allocate_batch(V, out=out)
                outcomes.append("ok")
            except alloc.InvalidInputError as e:
                assert "in use by another call" in str(e)
                outcomes.append("busy")
            # The commands of one call being the out of another is refused too.
            try:
                wca.allocate_batch(out.achieved, out=wca.allocate_batch(V))
            except alloc.InvalidInputError:
                pass

    assert run_threads(work) == []
    assert "ok" in outcomes
    fresh = wca.allocate_batch(V)
    np.testing.assert_array_equal(out.omega, fresh.omega)


def test_a_long_tilt_batch_honours_ctrl_c_and_stays_usable():
    program = textwrap.dedent(
        """
        import os, signal, threading, time
        import numpy as np, alloc
        veh = alloc.TiltRotorVehicle.nery_bezerra_santos()
        qp = alloc.TiltAllocator(veh)
        U = np.tile([0.0, 0.0, 60.0, 1.0, 1.0, 1.0], (2_000_000, 1))  # all saturating
        threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        start = time.monotonic()
        try:
            qp.allocate_batch(U)
        except KeyboardInterrupt:
            print("interrupted after", round(time.monotonic() - start, 2))
        else:
            raise SystemExit("the batch ran to its end")
        assert qp.allocate([0, 0, 4.905, 0, 0, 0]).status == "solved"
        print("OK")
        """
    )
    done = subprocess.run(
        [sys.executable, "-c", program], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.strip().endswith("OK")
    seconds = float(done.stdout.split("interrupted after")[1].split()[0])
    # 2·10⁶ saturating solves take minutes; the interrupt lands within a stretch (20 ms)
    # after the signal, plus start-up noise.
    assert seconds < 5.0, done.stdout
