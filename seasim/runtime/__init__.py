"""The runtime: discrete controllers in MuJoCo's control callback.

Read in this order: :mod:`.channels` (where the SEAs are, what a controller may read),
:mod:`.protocol` (the controller contract), :mod:`.linear` (LTI controllers in fusable form), :mod:`.loop` with :mod:`.hot_path` and :mod:`.loop_trace` (the callback: one update per
sample instant, zero-order hold, computation delay, committed states under RK4),
:mod:`.divergence` (diagnosis) and :mod:`.simulate` (run for a duration, with observers).
"""

from .channels import MEASUREMENTS, REF_UNITS, SEAChannels, element_id, element_ids, sensor_addresses
from .divergence import diagnose, mechanical_energy
from .linear import LinearController, LinearCore
from .loop import ControllerError, ControlLoop
from .protocol import ConditionedLaw, Controller, ControllerBase, ControllerWrapper
from .simulate import native_default, simulate

__all__ = [
    "MEASUREMENTS",
    "REF_UNITS",
    "SEAChannels",
    "element_id",
    "element_ids",
    "sensor_addresses",
    "Controller",
    "ControllerBase",
    "ControllerWrapper",
    "ConditionedLaw",
    "LinearCore",
    "LinearController",
    "ControlLoop",
    "ControllerError",
    "diagnose",
    "mechanical_energy",
    "simulate",
    "native_default",
]
