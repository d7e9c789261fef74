"""Walking: the exo with the person freed from the world, on the floor, with body-weight support.

Post-processes the built exo (never the builder): one concept per module.

- :mod:`.hat`: the head, arms and trunk (Winter 2009) that ride on the pelvis;
- :mod:`.model`: the MjSpec edit (pelvis free in the sagittal plane, BWS force, sole contact);
- :mod:`.ik`: sagittal leg geometry and inverse kinematics;
- :mod:`.steps`: step timing from the CPG and the footholds;
- :mod:`.zmp`: the ZMP of a planned motion from the full model's dynamics, the support polygon;
- :mod:`.plan`: the ZMP-planned walking reference and its feed-forward torque;
- :mod:`.control`: the walking controller (joint impedance with stance/swing gains);
- :mod:`.contact`: GRF, centre of pressure, feet and falls recorded during the run;
- :mod:`.metrics`: the exo_walk metrics;
- :mod:`.run`: one walk from its setup to the metrics (used by ``exo_walk``).
"""

from .contact import FALL_HEIGHT, GroundRecorder
from .control import WalkController, WalkGains
from .model import BWSParams, ContactParams, WalkModel, walking_model
from .plan import WalkPlan, plan_walk
from .run import WalkRun, WalkSetup, walk, walking_exo
from .steps import GaitParams, step_schedule

__all__ = [
    "FALL_HEIGHT",
    "GroundRecorder",
    "WalkController",
    "WalkGains",
    "BWSParams",
    "ContactParams",
    "WalkModel",
    "walking_model",
    "WalkPlan",
    "plan_walk",
    "WalkRun",
    "WalkSetup",
    "walk",
    "walking_exo",
    "GaitParams",
    "step_schedule",
]
