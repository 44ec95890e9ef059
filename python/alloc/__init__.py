"""Control allocation for multirotor aircraft, with a Rust core.

Planar hexacopters (Ducard & Hua, IEEE Access 2023):

>>> import alloc
>>> hexa = alloc.Hexacopter.ducard_hua_2023()
>>> wca = alloc.WCA(hexa, yaw_reserve=0.05)
>>> r = wca.allocate([30.0, 1.0, 0.5, 0.0])   # [T, L, M, N]
>>> r.omega.shape
(6,)

Vectoring-rotor multicopters (Nery, Bezerra & Santos):

>>> veh = alloc.TiltRotorVehicle.nery_bezerra_santos()
>>> qp = alloc.TiltAllocator(veh, thrust_set="soc")
>>> qp.allocate([0.0, 0.0, 4.905, 0.0, 0.0, 0.0]).status   # [fx, fy, fz, tx, ty, tz]
'solved'

Signs, orderings and units follow the project's conventions (SI throughout).
"""

from alloc._alloc import (
    CCA,
    WCA,
    WLS,
    Allocation,
    AllocError,
    BatchAllocation,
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
    "WCA",
    "WLS",
    "AllocError",
    "Allocation",
    "BatchAllocation",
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
