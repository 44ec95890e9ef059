import numpy as np
import pytest
from hypothesis import settings

import alloc
from alloc import reference


@pytest.fixture(scope="session")
def hexa() -> alloc.Hexacopter:
    return alloc.Hexacopter.ducard_hua_2023()


@pytest.fixture(scope="session")
def veh(hexa: alloc.Hexacopter) -> reference.Vehicle:
    return reference.Vehicle.of(hexa)


def wild_commands(rng: np.random.Generator, k: int) -> np.ndarray:
    """Producible, saturating, tiny and absurd commands in one mix."""
    typical = np.column_stack(
        [rng.uniform(0, 70, k), rng.normal(0, 4, k), rng.normal(0, 4, k), rng.normal(0, 0.4, k)]
    )
    scale = 10.0 ** rng.uniform(-12, 12, (k, 4)) * rng.choice([-1.0, 1.0], (k, 4))
    return np.where(rng.random((k, 1)) < 0.8, typical, scale)


# Hypothesis: the same examples on every run (CI stays deterministic), nothing written.
settings.register_profile("deterministic", derandomize=True, database=None, print_blob=True)
settings.load_profile("deterministic")
