"""The CCA examples of Section III-G (Figs. 7, 8, 10) on the Table 1 vehicle.

Each test asserts what we compute and then the paper's printed values, with the gap
stated where the figure's numbers differ from ours.
"""

import numpy as np
import pytest

import alloc
from alloc import reference


def cca_and_wca(hexa, veh, v):
    r = alloc.CCA(hexa).allocate(v)
    np.testing.assert_allclose(r.achieved, reference.cca(veh, v).achieved, rtol=1e-12, atol=1e-12)
    assert r.saturated
    return r.achieved, alloc.WCA(hexa, yaw_reserve=0.05).allocate(v).achieved


def test_fig_7_unachievable_roll(hexa, veh):
    (t, l, m, n), wca = cca_and_wca(hexa, veh, [45, 6, 0, 0])
    # Paper: [39.3 N, 4.63 N·m, 0, 0]. We get [39.38, 4.651, 0, 0]: thrust and roll within
    # 0.1 N and 0.03 N·m of the printed values (the figure truncates).
    assert t == pytest.approx(39.377, abs=1e-3) and l == pytest.approx(4.651, abs=1e-3)
    assert abs(t - 39.3) < 0.1 and abs(l - 4.63) < 0.03
    assert m == pytest.approx(0, abs=1e-12) and n == pytest.approx(0, abs=1e-12)
    # WCA keeps the thrust.
    assert wca[0] == pytest.approx(45.0, rel=1e-12)


def test_fig_8_wrong_sign_pitch(hexa, veh):
    (t, l, m, n), wca = cca_and_wca(hexa, veh, [45, 4, 1, 0.65])
    # Paper: [39 N, 0.7 N·m, -0.2 N·m, 0.44 N·m] (text: 40 N). We get
    # [39.83, 1.082, -0.187, 0.415]: thrust, pitch and yaw agree to the figure's precision,
    # the roll torque does not (1.08 vs 0.7 N·m). The paper's point stands: pitch has the
    # wrong sign, thrust is ~5 N short and yaw ~1/3 low.
    assert t == pytest.approx(39.829, abs=1e-3)
    assert l == pytest.approx(1.082, abs=1e-3)
    assert m == pytest.approx(-0.187, abs=1e-3)
    assert n == pytest.approx(0.415, abs=1e-3)
    assert m < 0  # the request is +1 N·m: CCA reverses the pitch torque
    assert abs(t - 39.5) < 0.5 and abs(m + 0.2) < 0.02 and abs(n - 0.44) < 0.03
    assert wca[2] > 0  # WCA keeps the sign (and direction) of the torque.


def test_fig_10_large_yaw(hexa, veh):
    (t, l, m, n), wca = cca_and_wca(hexa, veh, [45, 6, 0, 1.2])
    # Paper: [36 N, 0.3 N·m, -0.2 N·m, 0.5 N·m]. We get [36.05, 0.283, -0.163, 0.498]:
    # almost no roll and the maximum yaw torque. The paper calls 36 N "the mean thrust";
    # for Table 1, T_mid = 34.88 N (Section VII's 34.8 N): the thrust lands 1.2 N above it.
    t_mid = (hexa.thrust_min + hexa.thrust_max) / 2
    assert t == pytest.approx(36.054, abs=1e-3) and abs(t - t_mid) < 1.5
    assert l == pytest.approx(0.283, abs=1e-3) and m == pytest.approx(-0.163, abs=1e-3)
    assert n == pytest.approx(0.498, abs=1e-3) and n <= hexa.yaw_torque_max
    assert abs(l - 0.3) < 0.02 and abs(m + 0.2) < 0.04 and abs(n - 0.5) < 0.005
    assert wca[0] == pytest.approx(45.0, rel=1e-12)
