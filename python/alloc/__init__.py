"""Control allocation for multirotor aircraft, with a Rust core.

Planar hexacopters (Ducard & Hua, IEEE Access 2023):

>>> import alloc
>>> hexa = alloc.Hexacopter.ducard_hua_2023()
>>> wca = alloc.WCA(hexa)   # the paper's yaw reserve, hexa.paper_yaw_reserve
>>> r = wca.allocate([30.0, 1.0, 0.5, 0.0])   # [T, L, M, N]
>>> r.omega.shape, r.saturated
((6,), False)

Vectoring-rotor multicopters (Nery, Bezerra & Santos):

>>> veh = alloc.TiltRotorVehicle.nery_bezerra_santos()
>>> qp = alloc.TiltAllocator(veh, thrust_set="soc")
>>> qp.allocate([0.0, 0.0, 4.905, 0.0, 0.0, 0.0]).status   # [fx, fy, fz, tx, ty, tz]
'solved'

Signs, orderings and units follow the project's conventions (SI throughout).
"""

from alloc._alloc import (
    CCA,
    LIMIT_TOLERANCE,
    WCA,
    WLS,
    Allocation,
    AllocError,
    BatchAllocation,
    ClampedCCA,
    Hexacopter,
    InvalidInputError,
    InvalidParameterError,
    Multirotor,
    MultirotorAllocation,
    MultirotorBatch,
    NonFiniteInputError,
    Prioritized,
    PriorityMixer,
    PseudoInverse,
    Reachable,
    Rotor,
    SequentialDesaturation,
    TiltAllocation,
    TiltAllocator,
    TiltBatchAllocation,
    TiltPseudoInverse,
    TiltRelaxed,
    TiltRotorVehicle,
    __version__,
    rate_bounds,
    reachable,
)

__all__ = [
    "CCA",
    "LIMIT_TOLERANCE",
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
    "__version__",
    "rate_bounds",
    "reachable",
]
