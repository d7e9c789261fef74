"""seasim: MuJoCo simulation of series elastic actuators under robust H-infinity control."""

from .errors import SeasimError, SimulationDiverged
from .params import PAPER_SEA, SEAParams

__all__ = ["SeasimError", "SimulationDiverged", "SEAParams", "PAPER_SEA", "__version__"]
__version__ = "0.1.0"
