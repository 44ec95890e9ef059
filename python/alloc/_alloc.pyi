"""Type stubs of the compiled extension `alloc._alloc`."""

from collections.abc import Sequence
from typing import Literal, final

import numpy as np
import numpy.typing as npt

__version__: str
__all__ = [
    "CCA",
    "LIMIT_TOLERANCE",
    "MAX_ROTORS",
    "WCA",
    "WLS",
    "AllocError",
    "Allocation",
    "BatchAllocation",
    "ClampedCCA",
    "Hexacopter",
    "InvalidInputError",
    "InvalidParameterError",
    "Multirotor",
    "MultirotorAllocation",
    "MultirotorBatch",
    "NonFiniteInputError",
    "Prioritized",
    "PriorityMixer",
    "PseudoInverse",
    "Reachable",
    "Rotor",
    "SequentialDesaturation",
    "TiltAllocation",
    "TiltAllocator",
    "TiltBatchAllocation",
    "TiltPseudoInverse",
    "TiltRelaxed",
    "TiltRotorVehicle",
    "WcaPlan",
    "__version__",
    "rate_bounds",
    "reachable",
]

#: The most rotors a TiltRotorVehicle may have.
MAX_ROTORS: int
#: Relative tolerance of the hexacopter limit flags (times each axis's reach).
LIMIT_TOLERANCE: float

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
    def paper_yaw_reserve(self) -> float:
        """The WCA paper's yaw reserve `(κ/μ) 0.05 T_max`, N·m: WCA's default."""
    @property
    def axis_reach(self) -> npt.NDArray[_Float]:
        """Largest `|T|, |L|, |M|, |N|` one axis at a time, shape (4,)."""
    @property
    def allocation_matrix(self) -> npt.NDArray[_Float]:
        """`A`, shape (4, 6): `[T, L, M, N] = A Ω`."""
    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, float]]: ...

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
    def thrust_limited(self) -> bool:
        """The thrust `T` was not delivered (beyond tolerance)."""
    @property
    def torque_limited(self) -> bool:
        """The roll/pitch torque `(L, M)` was not delivered (beyond tolerance)."""
    @property
    def yaw_limited(self) -> bool:
        """The yaw torque `N` was not delivered (beyond tolerance)."""
    @property
    def saturated(self) -> bool:
        """`thrust_limited or torque_limited or yaw_limited`."""

@final
class WcaPlan:
    """What WCA decides for a command before mixing."""

    @property
    def weights(self) -> npt.NDArray[_Float]:
        """The weights `[a, b, c]`, shape (3,)."""
    @property
    def command(self) -> npt.NDArray[_Float]:
        """The command `[T, L, M, N]` WCA produces, shape (4,)."""
    @property
    def reduced(self) -> bool:
        """Whether thrust clamping, torque scaling or yaw limiting acted."""

_Field = Literal[
    "omega",
    "omega_sq",
    "achieved",
    "weights",
    "thrust_limited",
    "torque_limited",
    "yaw_limited",
    "saturated",
]

@final
class BatchAllocation:
    """Allocations of a batch, one row per command; an output not asked for is None."""

    @property
    def omega(self) -> npt.NDArray[_Float] | None:
        """Shape (k, 6)."""
    @property
    def omega_sq(self) -> npt.NDArray[_Float] | None:
        """Shape (k, 6)."""
    @property
    def achieved(self) -> npt.NDArray[_Float] | None:
        """Shape (k, 4)."""
    @property
    def weights(self) -> npt.NDArray[_Float] | None:
        """Shape (k, 3)."""
    @property
    def thrust_limited(self) -> npt.NDArray[np.bool_] | None:
        """Shape (k,)."""
    @property
    def torque_limited(self) -> npt.NDArray[np.bool_] | None:
        """Shape (k,)."""
    @property
    def yaw_limited(self) -> npt.NDArray[np.bool_] | None:
        """Shape (k,)."""
    @property
    def saturated(self) -> npt.NDArray[np.bool_] | None:
        """Shape (k,)."""
    def __len__(self) -> int: ...

@final
class WCA:
    """The weighted pseudo-inverse allocator of Ducard & Hua."""

    def __new__(
        cls,
        vehicle: Hexacopter | Multirotor,
        yaw_reserve: float | None = None,
        mode: Literal["interpolated", "edge"] | None = "interpolated",
    ) -> WCA:
        """`vehicle`: a Hexacopter, or a Multirotor made by `Multirotor.from_hexacopter`."""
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
    def plan(self, command: _ArrayLike) -> WcaPlan:
        """Weights and produced command before mixing."""
    def allocate(self, command: _ArrayLike) -> Allocation: ...
    def allocate_batch(
        self,
        commands: _ArrayLike,
        out: BatchAllocation | None = None,
        fields: Sequence[_Field] | None = None,
    ) -> BatchAllocation:
        """One row per command; with `out` (a result of as many rows) its arrays are
        overwritten in place and it is returned, so repeated batches allocate nothing;
        `fields` limits the outputs computed (the others are None)."""
    def __getnewargs_ex__(self) -> tuple[tuple[Hexacopter], dict[str, object]]: ...

@final
class CCA:
    """The classical allocator: pseudo-inverse, then clipping."""

    def __new__(cls, vehicle: Hexacopter | Multirotor) -> CCA:
        """`vehicle`: a Hexacopter, or a Multirotor made by `Multirotor.from_hexacopter`."""
    @property
    def vehicle(self) -> Hexacopter: ...
    def allocate(self, command: _ArrayLike) -> Allocation: ...
    def allocate_batch(
        self,
        commands: _ArrayLike,
        out: BatchAllocation | None = None,
        fields: Sequence[_Field] | None = None,
    ) -> BatchAllocation:
        """One row per command; with `out` (a result of as many rows) its arrays are
        overwritten in place and it is returned, so repeated batches allocate nothing;
        `fields` limits the outputs computed (the others are None)."""
    def __getnewargs__(self) -> tuple[Hexacopter]: ...

@final
class ClampedCCA:
    """CCA behind WCA's thrust clamp and yaw limit: the ablation of WCA's weight laws."""

    def __new__(
        cls, vehicle: Hexacopter | Multirotor, yaw_reserve: float | None = None
    ) -> ClampedCCA:
        """`vehicle`: a Hexacopter, or a Multirotor made by `Multirotor.from_hexacopter`."""
    @property
    def vehicle(self) -> Hexacopter: ...
    @property
    def yaw_reserve(self) -> float:
        """`N_max`, N·m."""
    @property
    def thrust_min(self) -> float:
        """`T̄_min`, N."""
    @property
    def thrust_max(self) -> float:
        """`T̄_max`, N."""
    def allocate(self, command: _ArrayLike) -> Allocation: ...
    def allocate_batch(
        self,
        commands: _ArrayLike,
        out: BatchAllocation | None = None,
        fields: Sequence[_Field] | None = None,
    ) -> BatchAllocation:
        """One row per command; with `out` (a result of as many rows) its arrays are
        overwritten in place and it is returned, so repeated batches allocate nothing;
        `fields` limits the outputs computed (the others are None)."""
    def __getnewargs_ex__(self) -> tuple[tuple[Hexacopter], dict[str, object]]: ...

@final
class Reachable:
    """The WCA- and CCA-reachable roll/pitch torques at one thrust."""

    @property
    def thrust(self) -> float: ...
    @property
    def alpha(self) -> float:
        """WCA hexagon size `α` (eq. 40): `|L̄|, |M̄|` within `max(2|M̄|, √3|L̄|+|M̄|) ≤ 3α/2`."""
    @property
    def beta(self) -> float:
        """CCA hexagon size `β` (eqs. 24–26): `max(2|M̄|, √3|L̄|+|M̄|) ≤ β`."""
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

def reachable(
    vehicle: Hexacopter | Multirotor, thrust: float, yaw_reserve: float | None = None
) -> Reachable:
    """Reachable sets of WCA and CCA at `thrust` (0 outside `[T̄_min, T̄_max]`)."""

_ThrustSet = Literal["soc", "polytope"]
_Status = Literal["solved", "saturated", "max_iterations", "max_time", "numerical_error"]

@final
class Rotor:
    """One vectoring rotor: position, rotor frame `D^{r/b}` (rows x_r, y_r, z_r), limits."""

    def __new__(
        cls,
        position: _ArrayLike,
        *,
        kf: float,
        kt: float,
        omega_min: float,
        omega_max: float,
        tilt_max: float,
        spin: float,
        orientation: _ArrayLike | None = None,
    ) -> Rotor: ...
    @property
    def position(self) -> npt.NDArray[_Float]: ...
    @property
    def orientation(self) -> npt.NDArray[_Float]: ...
    @property
    def spin(self) -> float: ...
    @property
    def kf(self) -> float: ...
    @property
    def kt(self) -> float: ...
    @property
    def omega_min(self) -> float: ...
    @property
    def omega_max(self) -> float: ...
    @property
    def tilt_max(self) -> float: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...
    def __getnewargs_ex__(self) -> tuple[tuple[list[float]], dict[str, object]]: ...

@final
class TiltRotorVehicle:
    """A fully actuated multicopter with n one-axis vectoring rotors."""

    def __new__(cls, rotors: Sequence[Rotor]) -> TiltRotorVehicle: ...
    @staticmethod
    def regular(
        n: int,
        arm: float,
        kf: float,
        kt: float,
        omega_min: float,
        omega_max: float,
        tilt_max: float,
    ) -> TiltRotorVehicle: ...
    @staticmethod
    def nery_bezerra_santos() -> TiltRotorVehicle:
        """The hexacopter of Section 4 of the tilt paper."""
    @property
    def n(self) -> int: ...
    @property
    def rotors(self) -> list[Rotor]: ...
    @property
    def effectiveness_matrix(self) -> npt.NDArray[_Float]:
        """`Γ`, shape (6, 2n): `[f; τ] = Γ x`, x = (f_y, f_z) per rotor in rotor axes."""
    @property
    def max_wrench(self) -> npt.NDArray[_Float]:
        """`|Γ| T_max`, shape (6,): a bound on each wrench component, the flags' scale."""
    def __len__(self) -> int: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __getnewargs__(self) -> tuple[list[Rotor]]: ...

@final
class TiltAllocation:
    """One vectoring-rotor allocation."""

    @property
    def omega(self) -> npt.NDArray[_Float]:
        """Rotor speeds, rad/s, shape (n,)."""
    @property
    def tilt(self) -> npt.NDArray[_Float]:
        """Tilt angles, rad, shape (n,)."""
    @property
    def thrust(self) -> npt.NDArray[_Float]:
        """Planar thrust (f_y, f_z) per rotor, shape (n, 2)."""
    @property
    def achieved(self) -> npt.NDArray[_Float]:
        """The wrench produced, shape (6,)."""
    @property
    def status(self) -> _Status: ...
    @property
    def cost(self) -> float:
        """The objective of the program that ran (differs per method)."""
    @property
    def wrench_error(self) -> float:
        """`|W (Γx − u)|`, the same for every method."""
    @property
    def iterations(self) -> int: ...
    @property
    def violations(self) -> int:
        """Bounds the raw output violated before the final clip."""
    @property
    def thrust_limited(self) -> bool:
        """The force `[fx, fy, fz]` was not delivered (beyond tolerance)."""
    @property
    def torque_limited(self) -> bool:
        """The roll/pitch torque `[tx, ty]` was not delivered."""
    @property
    def yaw_limited(self) -> bool:
        """The yaw torque `tz` was not delivered."""
    @property
    def saturated(self) -> bool:
        """`thrust_limited or torque_limited or yaw_limited`."""
    @property
    def speed_bound(self) -> npt.NDArray[np.bool_]:
        """Rotors on a speed bound, shape (n,)."""
    @property
    def tilt_bound(self) -> npt.NDArray[np.bool_]:
        """Rotors on their tilt bound, shape (n,)."""

@final
class TiltBatchAllocation:
    """Vectoring-rotor allocations of a batch, one row per command."""

    @property
    def omega(self) -> npt.NDArray[_Float]: ...
    @property
    def tilt(self) -> npt.NDArray[_Float]: ...
    @property
    def thrust(self) -> npt.NDArray[_Float]: ...
    @property
    def achieved(self) -> npt.NDArray[_Float]: ...
    @property
    def status(self) -> npt.NDArray[np.str_]: ...
    @property
    def cost(self) -> npt.NDArray[_Float]: ...
    @property
    def wrench_error(self) -> npt.NDArray[_Float]: ...
    @property
    def iterations(self) -> npt.NDArray[np.uint32]: ...
    @property
    def violations(self) -> npt.NDArray[np.uint32]: ...
    @property
    def thrust_limited(self) -> npt.NDArray[np.bool_]: ...
    @property
    def torque_limited(self) -> npt.NDArray[np.bool_]: ...
    @property
    def yaw_limited(self) -> npt.NDArray[np.bool_]: ...
    @property
    def saturated(self) -> npt.NDArray[np.bool_]: ...
    @property
    def speed_bound(self) -> npt.NDArray[np.bool_]:
        """Shape (k, n)."""
    @property
    def tilt_bound(self) -> npt.NDArray[np.bool_]:
        """Shape (k, n)."""
    def __len__(self) -> int: ...

@final
class TiltAllocator:
    """Problem 2 of Nery, Bezerra & Santos on Clarabel, with a bounded fallback."""

    def __new__(
        cls,
        vehicle: TiltRotorVehicle,
        thrust_set: _ThrustSet | None = "soc",
        facets: int | None = None,
        *,
        rotor_weights: _ArrayLike | None = None,
        smoothing: float | None = 0.0,
        wrench_weights: _ArrayLike | None = None,
        regularization: float | None = 1e-6,
        max_iter: int | None = 100,
        tolerance: float | None = 1e-8,
        time_limit: float | None = None,
        shortcut: bool | None = True,
        refinement: bool | None = False,
        active_set: bool | None = True,
    ) -> TiltAllocator: ...
    @property
    def thrust_set(self) -> _ThrustSet: ...
    @property
    def facets(self) -> int | None: ...
    @property
    def rotor_weights(self) -> npt.NDArray[_Float]: ...
    @property
    def smoothing(self) -> float: ...
    @property
    def wrench_weights(self) -> npt.NDArray[_Float]: ...
    @property
    def regularization(self) -> float: ...
    @property
    def max_iter(self) -> int: ...
    @property
    def tolerance(self) -> float: ...
    @property
    def time_limit(self) -> float | None: ...
    @property
    def shortcut(self) -> bool: ...
    @property
    def refinement(self) -> bool: ...
    @property
    def active_set(self) -> bool: ...
    @property
    def limit_tolerance(self) -> float: ...
    @property
    def vehicle(self) -> TiltRotorVehicle: ...
    def reset(self) -> None:
        """Forget the previous command."""
    def allocate(
        self,
        command: _ArrayLike,
        *,
        speed_lower: _ArrayLike | None = None,
        speed_upper: _ArrayLike | None = None,
        tilt_lower: _ArrayLike | None = None,
        tilt_upper: _ArrayLike | None = None,
    ) -> TiltAllocation:
        """Per-call bounds (rad/s, rad; None, a scalar or (n,)) inside the rotors' limits:
        speeds and tilts stay inside them; none given: as without them."""
    def allocate_batch(
        self,
        commands: _ArrayLike,
        out: TiltBatchAllocation | None = None,
        *,
        speed_lower: _ArrayLike | None = None,
        speed_upper: _ArrayLike | None = None,
        tilt_lower: _ArrayLike | None = None,
        tilt_upper: _ArrayLike | None = None,
    ) -> TiltBatchAllocation:
        """Per-call bounds as for allocate, or (k, n) for one set per row."""
    def __getnewargs_ex__(self) -> tuple[tuple[TiltRotorVehicle], dict[str, object]]: ...

@final
class TiltRelaxed:
    """The relaxed allocator: the bounded least-squares program for every command."""

    def __new__(
        cls,
        vehicle: TiltRotorVehicle,
        thrust_set: _ThrustSet | None = "soc",
        facets: int | None = None,
        *,
        rotor_weights: _ArrayLike | None = None,
        smoothing: float | None = 0.0,
        wrench_weights: _ArrayLike | None = None,
        regularization: float | None = 1e-6,
        max_iter: int | None = 100,
        tolerance: float | None = 1e-8,
        time_limit: float | None = None,
        shortcut: bool | None = True,
        refinement: bool | None = False,
        active_set: bool | None = True,
    ) -> TiltRelaxed: ...
    @property
    def thrust_set(self) -> _ThrustSet: ...
    @property
    def facets(self) -> int | None: ...
    @property
    def rotor_weights(self) -> npt.NDArray[_Float]: ...
    @property
    def smoothing(self) -> float: ...
    @property
    def wrench_weights(self) -> npt.NDArray[_Float]: ...
    @property
    def regularization(self) -> float: ...
    @property
    def max_iter(self) -> int: ...
    @property
    def tolerance(self) -> float: ...
    @property
    def time_limit(self) -> float | None: ...
    @property
    def shortcut(self) -> bool: ...
    @property
    def refinement(self) -> bool: ...
    @property
    def active_set(self) -> bool: ...
    @property
    def limit_tolerance(self) -> float: ...
    @property
    def vehicle(self) -> TiltRotorVehicle: ...
    def reset(self) -> None:
        """Forget the previous command."""
    def allocate(
        self,
        command: _ArrayLike,
        *,
        speed_lower: _ArrayLike | None = None,
        speed_upper: _ArrayLike | None = None,
        tilt_lower: _ArrayLike | None = None,
        tilt_upper: _ArrayLike | None = None,
    ) -> TiltAllocation:
        """Per-call bounds (rad/s, rad; None, a scalar or (n,)) inside the rotors' limits:
        speeds and tilts stay inside them; none given: as without them."""
    def allocate_batch(
        self,
        commands: _ArrayLike,
        out: TiltBatchAllocation | None = None,
        *,
        speed_lower: _ArrayLike | None = None,
        speed_upper: _ArrayLike | None = None,
        tilt_lower: _ArrayLike | None = None,
        tilt_upper: _ArrayLike | None = None,
    ) -> TiltBatchAllocation:
        """Per-call bounds as for allocate, or (k, n) for one set per row."""
    def __getnewargs_ex__(self) -> tuple[tuple[TiltRotorVehicle], dict[str, object]]: ...

@final
class TiltPseudoInverse:
    """The pseudo-inverse allocator: x = Γ⁺ u, then speeds and tilts clipped."""

    def __new__(cls, vehicle: TiltRotorVehicle) -> TiltPseudoInverse: ...
    @property
    def vehicle(self) -> TiltRotorVehicle: ...
    @property
    def wrench_weights(self) -> npt.NDArray[_Float]: ...
    @property
    def limit_tolerance(self) -> float: ...
    def reset(self) -> None:
        """Does nothing: the pseudo-inverse keeps no state."""
    def allocate(
        self,
        command: _ArrayLike,
        *,
        speed_lower: _ArrayLike | None = None,
        speed_upper: _ArrayLike | None = None,
        tilt_lower: _ArrayLike | None = None,
        tilt_upper: _ArrayLike | None = None,
    ) -> TiltAllocation:
        """Per-call bounds (rad/s, rad; None, a scalar or (n,)) inside the rotors' limits:
        speeds and tilts stay inside them; none given: as without them."""
    def allocate_batch(
        self,
        commands: _ArrayLike,
        out: TiltBatchAllocation | None = None,
        *,
        speed_lower: _ArrayLike | None = None,
        speed_upper: _ArrayLike | None = None,
        tilt_lower: _ArrayLike | None = None,
        tilt_upper: _ArrayLike | None = None,
    ) -> TiltBatchAllocation:
        """Per-call bounds as for allocate, or (k, n) for one set per row."""
    def __getnewargs__(self) -> tuple[TiltRotorVehicle]: ...

_Axis = Literal["T", "L", "M", "N"]

@final
class Multirotor:
    """A multirotor with n fixed rotors (4 ≤ n ≤ 16): v = [T, L, M, N] = A u."""

    def __new__(
        cls,
        effectiveness: _ArrayLike,
        lower: _ArrayLike,
        upper: _ArrayLike,
        *,
        squared_speeds: bool = False,
    ) -> Multirotor: ...
    @staticmethod
    def from_rotors(
        positions: _ArrayLike,
        spins: _ArrayLike,
        kf: float,
        km: float,
        omega_min: float,
        omega_max: float,
    ) -> Multirotor: ...
    @staticmethod
    def from_hexacopter(hexa: Hexacopter) -> Multirotor: ...
    @staticmethod
    def quad_x(
        *, arm: float, kf: float, km: float, omega_min: float, omega_max: float
    ) -> Multirotor: ...
    @staticmethod
    def quad_plus(
        *, arm: float, kf: float, km: float, omega_min: float, omega_max: float
    ) -> Multirotor: ...
    @staticmethod
    def hex_x(
        *, arm: float, kf: float, km: float, omega_min: float, omega_max: float
    ) -> Multirotor: ...
    @staticmethod
    def hex_plus(
        *, arm: float, kf: float, km: float, omega_min: float, omega_max: float
    ) -> Multirotor: ...
    @staticmethod
    def octo_x(
        *, arm: float, kf: float, km: float, omega_min: float, omega_max: float
    ) -> Multirotor: ...
    @staticmethod
    def coaxial_x8(
        *, arm: float, kf: float, km: float, omega_min: float, omega_max: float
    ) -> Multirotor: ...
    @property
    def n(self) -> int: ...
    @property
    def effectiveness(self) -> npt.NDArray[_Float]:
        """A, shape (4, n)."""
    @property
    def lower(self) -> npt.NDArray[_Float]: ...
    @property
    def upper(self) -> npt.NDArray[_Float]: ...
    @property
    def squared_speeds(self) -> bool: ...
    @property
    def hexacopter(self) -> Hexacopter | None:
        """The Hexacopter this vehicle came from (`from_hexacopter`, not faulted since)."""
    def with_effectiveness(self, eta: _ArrayLike) -> Multirotor: ...
    def lost_axes(self) -> tuple[_Axis, ...]: ...

@final
class MultirotorAllocation:
    """One allocation on a Multirotor."""

    @property
    def u(self) -> npt.NDArray[_Float]: ...
    @property
    def omega(self) -> npt.NDArray[_Float] | None: ...
    @property
    def achieved(self) -> npt.NDArray[_Float]: ...
    @property
    def saturated(self) -> bool: ...
    @property
    def thrust_limited(self) -> bool: ...
    @property
    def torque_limited(self) -> bool: ...
    @property
    def yaw_limited(self) -> bool: ...
    @property
    def lost_axes(self) -> tuple[_Axis, ...]: ...

@final
class MultirotorBatch:
    """Allocations of a batch, one row per command."""

    @property
    def u(self) -> npt.NDArray[_Float]: ...
    @property
    def omega(self) -> npt.NDArray[_Float] | None: ...
    @property
    def achieved(self) -> npt.NDArray[_Float]: ...
    @property
    def saturated(self) -> npt.NDArray[np.bool_]: ...
    @property
    def thrust_limited(self) -> npt.NDArray[np.bool_]: ...
    @property
    def torque_limited(self) -> npt.NDArray[np.bool_]: ...
    @property
    def yaw_limited(self) -> npt.NDArray[np.bool_]: ...
    def __len__(self) -> int: ...

class _GeneralAllocator:
    """What every general multirotor allocator offers (not a runtime class)."""

    @property
    def vehicle(self) -> Multirotor: ...
    @property
    def current_vehicle(self) -> Multirotor: ...
    @property
    def effectiveness(self) -> list[float]: ...
    def allocate(
        self,
        command: _ArrayLike,
        lower: _ArrayLike | None = None,
        upper: _ArrayLike | None = None,
    ) -> MultirotorAllocation: ...
    def allocate_batch(
        self,
        commands: _ArrayLike,
        lower: _ArrayLike | None = None,
        upper: _ArrayLike | None = None,
        out: MultirotorBatch | None = None,
    ) -> MultirotorBatch: ...
    def set_effectiveness(self, eta: _ArrayLike) -> None: ...
    def __getnewargs_ex__(self) -> tuple[tuple[Multirotor], dict[str, object]]: ...
    def __getstate__(self) -> list[float]: ...
    def __setstate__(self, eta: _ArrayLike) -> None: ...

@final
class PseudoInverse(_GeneralAllocator):
    """u = A⁺ v, then clipped (CCA for any vehicle); rank loss drops axes."""

    def __new__(cls, vehicle: Multirotor) -> PseudoInverse: ...

@final
class WLS(_GeneralAllocator):
    """Weighted least squares with box bounds by an active-set method (wls-alloc's law)."""

    def __new__(
        cls,
        vehicle: Multirotor,
        wv: _ArrayLike,
        wu: _ArrayLike,
        u_pref: _ArrayLike | None = None,
        gamma: float | None = None,
        max_iter: int | None = 100,
    ) -> WLS: ...

@final
class Prioritized(_GeneralAllocator):
    """The exact lexicographic optimum: thrust, then (L, M) along the command, then yaw."""

    def __new__(cls, vehicle: Multirotor) -> Prioritized: ...

@final
class PriorityMixer(_GeneralAllocator):
    """ArduPilot's AP_MotorsMatrix::output_armed_stabilizing with physical inputs."""

    def __new__(
        cls, vehicle: Multirotor, yaw_headroom: float = 0.2, throttle_avg_max: float = 0.5
    ) -> PriorityMixer: ...

_Airmode = Literal["disabled", "roll-pitch", "roll-pitch-yaw"]

@final
class SequentialDesaturation(_GeneralAllocator):
    """PX4's ControlAllocationSequentialDesaturation with physical inputs."""

    def __new__(
        cls, vehicle: Multirotor, airmode: _Airmode = "disabled"
    ) -> SequentialDesaturation: ...

def rate_bounds(
    previous: _ArrayLike,
    rate: _ArrayLike,
    dt: float,
    lower: _ArrayLike,
    upper: _ArrayLike,
) -> tuple[npt.NDArray[_Float], npt.NDArray[_Float]]: ...
