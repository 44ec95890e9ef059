"""Weights along continuous paths, and Approach 2 inside the CCA hexagon."""

import math

import numpy as np
import pytest

import alloc


def path(hexa, k=40001):
    """Thrust over its whole range, torque spiralling in and out across both hexagons'
    edges (never through the origin)."""
    s = np.linspace(0, 1, k)
    t = hexa.thrust_min + (hexa.thrust_max - hexa.thrust_min) * (0.02 + 0.96 * s)
    reach = np.array([alloc.reachable(hexa, x).wca_l_max for x in t])
    radius = reach * (0.4 + 0.9 * (1 + np.sin(14 * math.pi * s)) / 2)
    angle = 9 * math.pi * s
    return np.column_stack([t, radius * np.cos(angle), radius * np.sin(angle), np.zeros(k)])


@pytest.mark.parametrize("mode", ["interpolated", "edge"])
def test_weights_vary_continuously(hexa, mode):
    V = path(hexa)
    w = alloc.WCA(hexa, mode=mode).allocate_batch(V).weights
    steps = np.abs(np.diff(w, axis=0)).max(axis=1)
    # A jump would be O(0.1); smooth variation at this resolution stays far below.
    assert steps.max() < 2e-3, steps.argmax()
    # The path really crosses thrust ranges and edges: the weights move a lot overall.
    assert np.ptp(w, axis=0).min() > 0.1


def test_interpolated_is_exactly_one_third_inside_cca(hexa):
    rng = np.random.default_rng(5)
    wca = alloc.WCA(hexa)
    for t in np.linspace(hexa.thrust_min * 1.01, hexa.thrust_max * 0.99, 25):
        reach = alloc.reachable(hexa, t)
        # Random points of the CCA hexagon: convex combinations of its vertices.
        pts = rng.dirichlet(np.ones(6), 200) @ reach.cca_vertices
        V = np.column_stack([np.full(200, t), pts, np.zeros(200)])
        assert np.all(wca.allocate_batch(V).weights == 1 / 3)


def test_edge_mode_moves_weights_inside_cca(hexa):
    t = 20.0
    r = alloc.WCA(hexa, mode="edge").allocate([t, 0.3 * alloc.reachable(hexa, t).cca_l_max, 0, 0])
    assert not np.allclose(r.weights, 1 / 3)
    assert r.weights[1] == pytest.approx(r.weights[2])  # pure roll: b = c (eq. 37)
