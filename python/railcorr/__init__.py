"""railcorr: rail corrugation on curved track.

A 3-D train-track model (Jin et al., the paper in ``shared/spec``): half passenger car, modal
rails on discrete sleepers and ballast, real wheel/rail profiles, Hertz + Shen-Hedrick-Elkins in
the dynamics, Kalker's non-Hertzian transient rolling contact for the frictional work, and wear
that feeds back passage after passage. The engine is Rust (``railcorr._core``); this package holds
the scenario, results, plots, the report and the command line.
"""

from railcorr import contact, geometry
from railcorr._core import __version__
from railcorr.errors import RailcorrError, ScenarioError
from railcorr.evolution import evolve
from railcorr.growth import growth
from railcorr.passage import run
from railcorr.receptance import receptance
from railcorr.scenario import Scenario, load_scenario
from railcorr.sweep import sweep

__all__ = [
    "RailcorrError",
    "Scenario",
    "ScenarioError",
    "__version__",
    "contact",
    "evolve",
    "geometry",
    "growth",
    "load_scenario",
    "receptance",
    "run",
    "sweep",
]
