"""Bad simulator input raises `alloc.InvalidParameterError` naming it, before the run."""

import math

import pytest

import alloc
from alloc.sim.hexacopter import Failure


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
