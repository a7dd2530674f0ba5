"""railwatt: energy simulation of electric railway vehicles.

>>> import railwatt
>>> r = railwatt.run()                 # plan Regional 140 (coasting) and simulate the default EMU
>>> r.simulation.summary["energy_pantograph_net_kwh"], r.plan.sections
>>> s = railwatt.simulate(season="winter", overrides=["train.vehicle.mass_t=140"])
>>> s.timeseries["pantograph_kw"].max()
"""

from ._core import __version__
from .api import compare, load_profile, load_topology, load_track, load_train, plan, run, simulate
from .errors import SimulationError, SpecError
from .io.opeus import export_opeus, import_opeus
from .io.osrd import import_osrd
from .results import Inputs, PlanResult, RunResult, SimulationResult

__all__ = [
    "__version__",
    "simulate",
    "plan",
    "run",
    "compare",
    "load_train",
    "load_topology",
    "load_track",
    "load_profile",
    "import_osrd",
    "import_opeus",
    "export_opeus",
    "Inputs",
    "PlanResult",
    "RunResult",
    "SimulationResult",
    "SpecError",
    "SimulationError",
]
