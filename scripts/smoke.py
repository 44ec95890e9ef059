"""A few seconds of every code path a CPU could reject: import, every allocator once, one
batch per kernel (WCA in both modes and CCA through the eight-lane batch path, the tilt
allocators). CI runs it under an emulated pre-AVX2 CPU against the built wheel."""

import numpy as np

import alloc

hexa = alloc.Hexacopter.ducard_hua_2023()
V = np.column_stack([np.linspace(5, 90, 37), np.linspace(-6, 6, 37), np.zeros(37), np.zeros(37)])
for allocator in (alloc.WCA(hexa, yaw_reserve=0.05), alloc.WCA(hexa, mode="edge"), alloc.CCA(hexa)):
    batch = allocator.allocate_batch(V)
    for i in (0, 17, 36):
        np.testing.assert_array_equal(batch.omega[i], allocator.allocate(V[i]).omega)
    assert np.all((batch.omega >= hexa.omega_min) & (batch.omega <= hexa.omega_max))
veh = alloc.TiltRotorVehicle.nery_bezerra_santos()
U = np.array([[0.0, 0.0, 4.905, 0.0, 0.0, 0.0], [0.0, 0.0, 60.0, 1.0, 1.0, 1.0]])
for make in (alloc.TiltAllocator, alloc.TiltRelaxed, alloc.TiltPseudoInverse):
    statuses = list(make(veh).allocate_batch(U).status)
    assert statuses[0] == "solved", (make, statuses)
print("smoke test passed on this CPU:", alloc.__version__)
