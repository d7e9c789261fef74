"""The SEA test rig: one SEA on a fixed or free load, as in the paper's section 5.

:mod:`.model` generates the MJCF (``models/sea_bench/``) from :class:`~seasim.params.SEAParams`;
:mod:`.validate` checks its physics against eq. 5; :mod:`.force_run` and :mod:`.impedance_run` run
a force or impedance law on it and compare with the LTI prediction of the same sampled loop.
"""

from .model import DEFAULT_TIMESTEP, INTEGRATORS, LOADS, MODELS_DIR, RigOptions, load_rig, rig_spec, rig_xml, scene_xml

__all__ = [
    "DEFAULT_TIMESTEP",
    "INTEGRATORS",
    "LOADS",
    "MODELS_DIR",
    "RigOptions",
    "load_rig",
    "rig_spec",
    "rig_xml",
    "scene_xml",
]
