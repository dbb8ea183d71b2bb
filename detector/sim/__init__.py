"""The encounter simulator: synthetic below-horizon encounters with pixel-exact ground truth.

``simulate(params)`` yields frames on the fly; ``detector simulate`` writes them to a directory that
:func:`detector.sim.io.read_scenario` reads back. No torch, no asyncio, no sockets (see docs/simulator.md).
"""

from detector.sim.encounter import SimFrame, Simulation, simulate
from detector.sim.errors import GeometryError, SimError
from detector.sim.params import SimParams, load_suite, make_params

__all__ = [
    "SimFrame",
    "Simulation",
    "simulate",
    "SimParams",
    "make_params",
    "load_suite",
    "SimError",
    "GeometryError",
]
