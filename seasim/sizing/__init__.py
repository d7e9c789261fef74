"""Actuator sizing for gait (``seasim size``): what a gait asks of each SEA and whether a drive can give it.

:mod:`.requirement` (inverse dynamics of the exo with the person through r(q)), :mod:`.margins`
(force, speed, force-speed envelope, thermal and spring margins), :mod:`.proposal` (the smallest
feasible change), :mod:`.figure` (requirement against the envelopes).
"""

from .margins import MARGINS, assess, joint_margins
from .proposal import propose
from .requirement import DEFAULT_BWS, GaitCase, JointDemand, joint_demand, load_description, sea_requirement

__all__ = [
    "MARGINS",
    "assess",
    "joint_margins",
    "propose",
    "DEFAULT_BWS",
    "GaitCase",
    "JointDemand",
    "joint_demand",
    "load_description",
    "sea_requirement",
]
