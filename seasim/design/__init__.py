"""H-infinity force and impedance controller design (paper sections 3-4), from weights to a
discrete controller file.

Typical use::

    from seasim.params import PAPER_SEA
    from seasim.design import design_force, design_impedance, runtime_ss
    d = design_force(PAPER_SEA, weights="tuned", rate_hz=10000, analyse=False)
    k = runtime_ss(d)          # discrete StateSpace, inputs (F_ref, F_l) -> F_m, no delay inside
    z = runtime_ss(design_impedance(PAPER_SEA, "tuned", 10000, analyse=False))  # (x_ref, x_l, F_l) -> F_m

See ``docs/design.md`` for the choices and the numbers.
"""

from .analysis import corners
from .controller import RUNTIME_INPUTS, ControllerDesign, runtime_ss
from .ctrlfile import load_controller, save_controller
from .evaluation import force_report, impedance_report
from .impedance import IMPEDANCE_SPECS, PAPER_IMPEDANCE, TUNED_IMPEDANCE, ImpedanceSpec, free_load_plant
from .implement import CONTROL_RATES_HZ, DISCRETISATION_METHOD, discretize, reduce_controller
from .pipeline import DESIGN_RATE_HZ, design, design_force, design_impedance
from .plant import augw_plant, force_tf, paper_augmented_plant, sea_state_space
from .synthesis import InfeasibleDesign, synthesize
from .weights import (
    IMPEDANCE_WEIGHT_SETS,
    PAPER_WEIGHTS,
    TUNED_IMPEDANCE_WEIGHTS,
    TUNED_WEIGHTS,
    WEIGHT_SETS,
    Weights,
    weight_set,
)

__all__ = [
    "ControllerDesign",
    "runtime_ss",
    "RUNTIME_INPUTS",
    "design",
    "design_force",
    "design_impedance",
    "DESIGN_RATE_HZ",
    "Weights",
    "PAPER_WEIGHTS",
    "TUNED_WEIGHTS",
    "TUNED_IMPEDANCE_WEIGHTS",
    "WEIGHT_SETS",
    "IMPEDANCE_WEIGHT_SETS",
    "weight_set",
    "ImpedanceSpec",
    "PAPER_IMPEDANCE",
    "TUNED_IMPEDANCE",
    "IMPEDANCE_SPECS",
    "free_load_plant",
    "force_tf",
    "sea_state_space",
    "paper_augmented_plant",
    "augw_plant",
    "synthesize",
    "InfeasibleDesign",
    "reduce_controller",
    "discretize",
    "CONTROL_RATES_HZ",
    "DISCRETISATION_METHOD",
    "corners",
    "force_report",
    "impedance_report",
    "save_controller",
    "load_controller",
]
