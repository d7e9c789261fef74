"""The SEA test bench as a :class:`mujoco.MjSpec`, built from :class:`~seasim.params.SEAParams`.

The bench is the model layer's SEA chain (:func:`seasim.model.add_sea`) with the bench's parts
drawn, a load on the end-effector and a fixture weld, so every number comes from the dataclass
(parameters and model can never disagree). The committed ``models/sea_bench/`` files are
:func:`rig_xml` and :func:`scene_xml` of the paper's SEA (``MjSpec.to_xml`` text), a test checks
that they are still what the generator writes, and ``models/sea_bench/README.md`` derives every
number.

Kinematic chain (all motion along the world x axis)::

    world -- motor (hinge, rotor inertia J, damping b_m c^2)
          \\- nut (slide x_m)   coupled to the rotor by the screw equality x_m = c * theta
                \\- end_effector (slide "spring" q_s = x_l - x_m, stiffness K_s)
                      `-- load (mass, only felt when the fixture weld is off)

The load is *fixed* (the paper's x_l = 0) when the ``fixture`` weld is active and
*free* otherwise. F_l = -K_s * q_s (eq. 2).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import mujoco

from ..atomic import write_text
from ..errors import check
from ..model import (
    BENCH_SCENE,
    DEFAULT_ACTUATOR,
    Part,
    SEAGeometry,
    actuator_kind,
    add_disturbance,
    add_ee_tendon,
    add_fixture,
    add_home_key,
    add_load_force,
    add_part,
    add_scene,
    add_screw,
    add_sea,
    add_sea_classes,
    add_sea_sensors,
    compile_spec,
    new_spec,
    scene_text,
    set_inertial,
    spec_text,
)
from ..params import PAPER_SEA, SEAParams

__all__ = [
    "RigOptions",
    "rig_spec",
    "rig_xml",
    "scene_xml",
    "load_rig",
    "write_default_models",
    "model_files",
    "BENCH_GEOMETRY",
    "MODELS_DIR",
    "LOADS",
    "INTEGRATORS",
    "DEFAULT_TIMESTEP",
]

MODELS_DIR = Path(__file__).resolve().parents[2] / "models"
"""The repository's ``models/`` folder (Menagerie layout, one folder per model)."""
LOADS = ("fixed", "free")
INTEGRATORS = ("Euler", "implicitfast", "implicit", "RK4")
DEFAULT_TIMESTEP = 1e-4
"""Physics timestep, s. 1e-4 keeps the F_l/F_m error below 0.1 dB / 0.5 deg up to 1000 rad/s."""


@dataclass(frozen=True)
class RigOptions:
    """How the bench is simulated (not what it is: that is :class:`SEAParams`)."""

    load: str = "fixed"
    """``"fixed"`` (paper, x_l = 0: the fixture weld is active) or ``"free"`` (load mass moves)."""

    timestep: float = DEFAULT_TIMESTEP
    """Physics timestep, s."""

    integrator: str = "implicitfast"
    """MuJoCo integrator, one of :data:`INTEGRATORS`."""

    actuator: str = DEFAULT_ACTUATOR
    """What drives the nut: a kind of :data:`seasim.model.ACTUATOR_KINDS` (default: the paper's ideal motor force)."""

    def validate(self) -> "RigOptions":
        actuator_kind(self.actuator, "actuator")
        check(self.load in LOADS, "load", self.load, "one of " + ", ".join(LOADS))
        check(self.integrator in INTEGRATORS, "integrator", self.integrator, "one of " + ", ".join(INTEGRATORS))
        check(
            isinstance(self.timestep, float) and 1e-6 <= self.timestep <= 2e-3,
            "timestep",
            self.timestep,
            "a number of seconds in [1e-6, 2e-3]",
        )
        return self


_X = (1.0, 0.0, 0.0)
_GREY = (0.5, 0.5, 0.5, 1.0)
"""MuJoCo's default site colour: the bench's plain sites."""

BENCH_GEOMETRY = SEAGeometry(
    housing_geoms=(
        Part("housing_base", "housing", (0.16, 0.04, 0.005), (0.0, 0.0, -0.045)),
        Part("housing_rear", "housing", (0.005, 0.04, 0.04), (-0.125, 0.0, 0.0)),
        Part("housing_front", "housing", (0.005, 0.04, 0.04), (0.125, 0.0, 0.0)),
        Part("guide_upper", "screw", (0.004, 0.125), (0.0, 0.0, 0.03), _X),
        Part("guide_lower", "screw", (0.004, 0.125), (0.0, 0.0, -0.03), _X),
    ),
    housing_sites=(Part("spring_anchor", "sea", (0.001,), rgba=_GREY, group=0),),
    nested=False,
    rotor_pos=(-0.16, 0.0, 0.0),
    rotor_geoms=(
        Part("motor_can", "rotor", (0.025, 0.03), zaxis=_X),
        Part("screw_shaft", "screw", (0.006, 0.125), (0.16, 0.0, 0.0), _X),
        Part("motor_mark", "rotor", (0.031, 0.003, 0.02), type="box", rgba=(0.1, 0.1, 0.1, 1.0)),
    ),
    nut_geoms=(Part("nut_platform", "nut", (0.01, 0.035, 0.04)),),
    nut_sites=(
        Part("nut_spring_upper", "spring", (0.004,), (0.01, 0.0, 0.015)),
        Part("nut_spring_lower", "spring", (0.004,), (0.01, 0.0, -0.015)),
        Part("potentiometer", "sea", (0.003,), (0.0, 0.036, 0.0), rgba=_GREY, group=0),
    ),
    ee_pos=(0.06, 0.0, 0.0),
    ee_geoms=(
        Part("ee_platform", "end_effector", (0.006, 0.035, 0.04)),
        Part("ee_rod", "end_effector", (0.006, 0.05), (0.05, 0.0, 0.0), _X, type="cylinder"),
    ),
    ee_sites=(
        Part("ee_spring_upper", "spring", (0.004,), (-0.006, 0.0, 0.015)),
        Part("ee_spring_lower", "spring", (0.004,), (-0.006, 0.0, -0.015)),
        Part("ee", "sea", (0.002,), rgba=_GREY, group=0),
    ),
)
"""The bench's chain: housing with guides, rotor with the screw shaft, nut and end-effector with the
spring ends (numbers: ``models/sea_bench/README.md``)."""


def rig_spec(p: SEAParams = PAPER_SEA, opts: RigOptions = RigOptions()) -> mujoco.MjSpec:
    """The bench robot (SEA, load, fixture, home keyframe) as a spec.

    Parameters
    ----------
    p : SEAParams
    opts : RigOptions

    Returns
    -------
    mujoco.MjSpec
    """
    p.validate()
    opts.validate()
    spec = new_spec("sea_bench", opts.timestep, opts.integrator)
    add_sea_classes(spec, opts.timestep, hard_spring_stop=False)
    bodies = add_sea(spec, spec.worldbody, p, BENCH_GEOMETRY)
    load = bodies.end_effector.add_body(name="load", pos=[0.12, 0.0, 0.0])
    set_inertial(load, max(p.load_mass, 1e-6), [1e-3] * 3)
    add_part(spec, load, Part("load_block", "load", (0.02, 0.03, 0.03)))
    add_screw(spec, p)
    add_fixture(spec, active=opts.load == "fixed")
    add_ee_tendon(spec, stiffness=p.env_stiffness, damping=p.env_damping)
    spring = spec.find_default("spring")
    for side in ("upper", "lower"):
        t = spec.add_tendon(default=spring, name=f"spring_{side}")
        t.wrap_site(f"nut_spring_{side}")
        t.wrap_site(f"ee_spring_{side}")
    actuator_kind(opts.actuator).add(spec, p, "")
    add_disturbance(spec)
    add_load_force(spec)
    add_sea_sensors(spec)
    add_home_key(spec, [0.0, 0.0, 0.0])
    return spec


def rig_xml(p: SEAParams = PAPER_SEA, opts: RigOptions = RigOptions()) -> str:
    """The bench robot (SEA plus load fixture) as MJCF text (``MjSpec.to_xml`` of :func:`rig_spec`)."""
    return spec_text(rig_spec(p, opts))


def scene_xml(robot_file: str = "sea_bench.xml", width: int = 1280, height: int = 720) -> str:
    """The bench scene: includes the robot, adds floor, light, cameras, offscreen size."""
    return scene_text(BENCH_SCENE, robot_file, width, height)


def load_rig(
    p: SEAParams = PAPER_SEA, opts: RigOptions = RigOptions(), width: int = 1280, height: int = 720
) -> mujoco.MjModel:
    """Compile the bench scene for ``p`` and ``opts``; MuJoCo errors become :class:`SeasimError`."""
    spec = add_scene(rig_spec(p, opts), BENCH_SCENE, width, height)
    return compile_spec(spec, "sea_bench")


def model_files() -> dict[str, str]:
    """The committed files of ``models/sea_bench/`` (name -> text): the paper's SEA as the generator writes it."""
    return {"sea_bench.xml": rig_xml(), "scene.xml": scene_xml()}


def write_default_models(directory: os.PathLike | None = None) -> list[Path]:
    """Write the committed default files (``sea_bench.xml``, ``scene.xml``) into ``directory``."""
    directory = Path(directory) if directory is not None else MODELS_DIR / "sea_bench"
    return [write_text(directory / name, text) for name, text in model_files().items()]
