"""Flight simulation of both papers' vehicles through the public allocator API.

>>> from alloc import sim
>>> r = sim.run_scenario("wind", allocator="wca", duration=2.0)
>>> sorted(k for k in r.metrics if k.endswith("rmse"))
['altitude_rmse', 'position_rmse', 'yaw_rmse']
"""

from alloc.sim.lockstep import sweep
from alloc.sim.scenarios import SCENARIOS, SimResult, run_scenario, wca_yaw_reserve

__all__ = ["SCENARIOS", "SimResult", "run_scenario", "sweep", "wca_yaw_reserve"]
