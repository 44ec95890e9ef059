"""Type stubs of the compiled extension `alloc._alloc`."""

from typing import Literal, final

import numpy as np
import numpy.typing as npt

__version__: str
__all__ = [
    "CCA",
    "WCA",
    "AllocError",
    "Allocation",
    "BatchAllocation",
    "Hexacopter",
    "InvalidInputError",
    "InvalidParameterError",
    "NonFiniteInputError",
    "Reachable",
    "__version__",
    "reachable",
]

_Float = np.float64
_ArrayLike = npt.ArrayLike

class AllocError(ValueError):
    """Base of every error alloc raises."""

class InvalidParameterError(AllocError):
    """A vehicle or allocator parameter is out of its domain."""

class InvalidInputError(AllocError):
    """A command has the wrong shape or a dtype that cannot be read as float64."""

class NonFiniteInputError(InvalidInputError):
    """A command holds NaN or an infinity."""

@final
class Hexacopter:
    """A planar hexacopter (Fig. 1 of the WCA paper): rotor 1 on the nose arm."""

    def __new__(
        cls, *, mu: float, kappa: float, arm: float, omega_min: float, omega_max: float
    ) -> Hexacopter: ...
    @staticmethod
    def ducard_hua_2023() -> Hexacopter:
        """The vehicle of Table 1 of the WCA paper."""
    @property
    def mu(self) -> float: ...
    @property
    def kappa(self) -> float: ...
    @property
    def arm(self) -> float: ...
    @property
    def omega_min(self) -> float: ...
    @property
    def omega_max(self) -> float: ...
    @property
    def thrust_min(self) -> float:
        """`6 μ ω_min²`, N."""
    @property
    def thrust_max(self) -> float:
        """`6 μ ω_max²`, N."""
    @property
    def yaw_torque_max(self) -> float:
        """Largest producible yaw torque, eq. (8), N·m."""
    @property
    def allocation_matrix(self) -> npt.NDArray[_Float]:
        """`A`, shape (4, 6): `[T, L, M, N] = A Ω`."""
    def __eq__(self, value: object, /) -> bool: ...

@final
class Allocation:
    """One allocation."""

    @property
    def omega(self) -> npt.NDArray[_Float]:
        """Rotor speeds, rad/s, shape (6,)."""
    @property
    def omega_sq(self) -> npt.NDArray[_Float]:
        """Squared rotor speeds, shape (6,)."""
    @property
    def achieved(self) -> npt.NDArray[_Float]:
        """The wrench `[T, L, M, N]` the speeds produce, shape (4,)."""
    @property
    def weights(self) -> npt.NDArray[_Float]:
        """The weights `[a, b, c]`, shape (3,)."""
    @property
    def saturated(self) -> bool:
        """Whether the command was reduced to what the method can produce."""

@final
class BatchAllocation:
    """Allocations of a batch, one row per command."""

    @property
    def omega(self) -> npt.NDArray[_Float]:
        """Shape (k, 6)."""
    @property
    def omega_sq(self) -> npt.NDArray[_Float]:
        """Shape (k, 6)."""
    @property
    def achieved(self) -> npt.NDArray[_Float]:
        """Shape (k, 4)."""
    @property
    def weights(self) -> npt.NDArray[_Float]:
        """Shape (k, 3)."""
    @property
    def saturated(self) -> npt.NDArray[np.bool_]:
        """Shape (k,)."""
    def __len__(self) -> int: ...

@final
class WCA:
    """The weighted pseudo-inverse allocator of Ducard & Hua."""

    def __new__(
        cls,
        vehicle: Hexacopter,
        yaw_reserve: float | None = None,
        mode: Literal["interpolated", "edge"] | None = None,
    ) -> WCA: ...
    @property
    def vehicle(self) -> Hexacopter: ...
    @property
    def yaw_reserve(self) -> float:
        """`N_max`, N·m."""
    @property
    def mode(self) -> Literal["interpolated", "edge"]: ...
    @property
    def thrust_min(self) -> float:
        """`T̄_min`, N."""
    @property
    def thrust_max(self) -> float:
        """`T̄_max`, N."""
    def allocate(self, command: _ArrayLike) -> Allocation: ...
    def allocate_batch(self, commands: _ArrayLike) -> BatchAllocation: ...

@final
class CCA:
    """The classical allocator: pseudo-inverse, then clipping."""

    def __new__(cls, vehicle: Hexacopter) -> CCA: ...
    @property
    def vehicle(self) -> Hexacopter: ...
    def allocate(self, command: _ArrayLike) -> Allocation: ...
    def allocate_batch(self, commands: _ArrayLike) -> BatchAllocation: ...

@final
class Reachable:
    """The WCA- and CCA-reachable roll/pitch torques at one thrust."""

    @property
    def thrust(self) -> float: ...
    @property
    def alpha(self) -> float: ...
    @property
    def beta(self) -> float: ...
    @property
    def wca_l_max(self) -> float: ...
    @property
    def wca_m_max(self) -> float: ...
    @property
    def cca_l_max(self) -> float: ...
    @property
    def cca_m_max(self) -> float: ...
    @property
    def wca_vertices(self) -> npt.NDArray[_Float]:
        """Shape (6, 2): `(L, M)` in N·m, counter-clockwise from +L."""
    @property
    def cca_vertices(self) -> npt.NDArray[_Float]:
        """Shape (6, 2): `(L, M)` in N·m, counter-clockwise from +L."""

def reachable(vehicle: Hexacopter, thrust: float, yaw_reserve: float | None = None) -> Reachable:
    """Reachable sets of WCA and CCA at `thrust` (0 outside `[T̄_min, T̄_max]`)."""
