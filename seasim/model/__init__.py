"""The model layer: the SEA chain, its classes and the scene, built once with :class:`mujoco.MjSpec`.

One concept per module: :mod:`.names` (element names and sensor suffixes), :mod:`.spec`
(a new spec, compiling, text), :mod:`.classes` (the ``sea`` default classes), :mod:`.sea` (the
chain's bodies), :mod:`.sea_elements` (equalities, tendon, disturbance inputs, sensors), :mod:`.actuators`
(the registry of actuator kinds: what drives the nut), :mod:`.scene`
(floor, light, cameras, keyframe) and :mod:`.files` (the text of a model folder). The bench
(:mod:`seasim.rig.model`), any URDF with SEAs (:mod:`seasim.urdf.robot`) and the exoskeleton
(:mod:`seasim.exo.model.build`) build on it.
"""

from __future__ import annotations

from . import names
from .actuators import ACTUATOR_KINDS, DEFAULT_ACTUATOR, ActuatorKind, actuator_kind, add_motor, register_actuator
from .classes import EXACT_SOLIMP, add_sea_classes, exact_solref
from .files import scene_text
from .scene import BENCH_SCENE, EXO_SCENE, SceneStyle, add_home_key, add_scene, scene_spec
from .sea import Inertial, Part, RodEye, SEABodies, SEAGeometry, add_part, add_sea
from .sea_elements import (
    add_disturbance,
    add_ee_tendon,
    add_fixture,
    add_load_force,
    add_rod_pin,
    add_screw,
    add_sea_sensors,
    add_sensor,
)
from .spec import compile_spec, mat2quat, new_spec, set_inertial, set_xyaxes, set_zaxis, spec_text

__all__ = [
    "names",
    "ActuatorKind",
    "ACTUATOR_KINDS",
    "DEFAULT_ACTUATOR",
    "actuator_kind",
    "register_actuator",
    "EXACT_SOLIMP",
    "exact_solref",
    "add_sea_classes",
    "scene_text",
    "SceneStyle",
    "BENCH_SCENE",
    "EXO_SCENE",
    "add_scene",
    "add_home_key",
    "scene_spec",
    "Part",
    "Inertial",
    "RodEye",
    "SEAGeometry",
    "SEABodies",
    "add_part",
    "add_sea",
    "add_screw",
    "add_rod_pin",
    "add_fixture",
    "add_ee_tendon",
    "add_motor",
    "add_disturbance",
    "add_load_force",
    "add_sea_sensors",
    "add_sensor",
    "new_spec",
    "compile_spec",
    "spec_text",
    "set_inertial",
    "set_zaxis",
    "set_xyaxes",
    "mat2quat",
]
