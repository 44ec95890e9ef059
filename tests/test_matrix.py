"""The allocation matrix and its inverses, eqs. (6), (9), (20)."""

import numpy as np

from alloc import reference


def test_matrix_is_the_conventions(hexa, veh):
    np.testing.assert_array_equal(hexa.allocation_matrix.shape, (4, 6))
    np.testing.assert_allclose(hexa.allocation_matrix, reference.allocation_matrix(veh), rtol=1e-15)


def test_pinv_equals_eq_9(hexa, veh):
    eq9 = reference.weighted_inverse(veh, 1 / 3, 1 / 3, 1 / 3)
    pinv = np.linalg.pinv(hexa.allocation_matrix)
    np.testing.assert_allclose(pinv, eq9, rtol=1e-12, atol=1e-14 * np.abs(eq9).max())


def test_eq_20_is_the_weighted_right_inverse(hexa, veh):
    a_mat = hexa.allocation_matrix
    rng = np.random.default_rng(3)
    for a, b in rng.dirichlet([1, 1, 1], 200)[:, :2]:
        c = 1 - a - b
        eq20 = reference.weighted_inverse(veh, a, b, c)
        w = np.diag([a, b, c, a, b, c])
        general = w @ a_mat.T @ np.linalg.inv(a_mat @ w @ a_mat.T)
        np.testing.assert_allclose(eq20, general, rtol=1e-9, atol=1e-9 * np.abs(eq20).max())
        np.testing.assert_allclose(a_mat @ eq20, np.eye(4), atol=1e-12)


def test_limits_of_table_1(hexa):
    assert hexa.thrust_min == 6 * hexa.mu * hexa.omega_min**2
    assert hexa.thrust_max == 6 * hexa.mu * hexa.omega_max**2
    # Eq. (8), and the paper's "0.5 Nm" of Fig. 10.
    assert abs(hexa.yaw_torque_max - 0.5176) < 1e-4


def test_result_weights_belong_to_opposite_rotor_pairs(hexa):
    """`weights = [a, b, c]` of a WCA result weigh rotors (1, 4), (2, 5), (3, 6): with
    `W = diag(a, b, c, a, b, c)`, eq. (20) maps the achieved command onto `omega_sq`
    (the README's and the conventions' statement); another pairing does not."""
    import alloc

    a_mat = hexa.allocation_matrix
    wca = alloc.WCA(hexa, yaw_reserve=0.05)
    # Between the CCA and WCA hexagons, where the weights differ from 1/3.
    for v in ([45.0, 4.0, 1.0, 0.04], [30.0, -4.0, 0.5, -0.03], [30.0, 1.0, 3.5, 0.0]):
        r = wca.allocate(v)
        a, b, c = r.weights
        assert abs(a - b) > 1e-3 or abs(b - c) > 1e-3  # unequal weights: the pairing shows

        def through(weights, achieved=r.achieved):
            w = np.diag(weights)
            return w @ a_mat.T @ np.linalg.solve(a_mat @ w @ a_mat.T, achieved)

        scale = np.abs(r.omega_sq).max()
        assert np.abs(through([a, b, c, a, b, c]) - r.omega_sq).max() < 1e-12 * scale
        assert np.abs(through([a, a, b, b, c, c]) - r.omega_sq).max() > 1e-3 * scale
