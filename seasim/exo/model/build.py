"""The exo model: the URDF robot with its SEAs (:func:`seasim.urdf.robot.build_robot`) and the person.

The person and the cuffs come in through :class:`PersonHooks`, at the robot builder's fixed places:
their default classes after the robot's, a cuff in each cuffed link and the human tree under the
root link (after that link's SEA pins and chains), their equalities, servos and sensors after the
SEAs'. Without a person the exo is the plain robot.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import fields

import mujoco

from ...urdf.kinematics import Kinematics
from ...urdf.mount import SEAMount
from ...urdf.robot import RobotHooks, build_robot
from .options import ExoModel, ExoOptions
from .person import (
    CUFFS,
    check_layout,
    cuff_body,
    human_tree,
    person_actuators,
    person_defaults,
    person_equalities,
    person_sensors,
)

__all__ = ["PersonHooks", "build"]


class PersonHooks(RobotHooks):
    """The person (``options.person``) and the cuffs added to the robot of ``kin``."""

    def __init__(self, kin: Kinematics, options: ExoOptions) -> None:
        self.kin, self.options = kin, options

    def defaults(self, spec: mujoco.MjSpec) -> None:
        person_defaults(spec, self.options)

    def body(self, spec: mujoco.MjSpec, body: mujoco.MjsBody, link: str, is_root: bool) -> None:
        if link.rsplit("_", 1)[0] in CUFFS:
            cuff_body(spec, body, self.kin, link, self.options.cuff)
        if is_root:
            assert self.options.person is not None
            human_tree(spec, body, self.kin, self.options.person, self.options.knee_misalignment)

    def equalities(self, spec: mujoco.MjSpec) -> None:
        person_equalities(spec, self.options.cuff)

    def actuators(self, spec: mujoco.MjSpec) -> None:
        person_actuators(spec)

    def sensors(self, spec: mujoco.MjSpec) -> None:
        person_sensors(spec, self.options.cuff)


def build(
    kin: Kinematics,
    mounts: Iterable[SEAMount],
    options: ExoOptions | None = None,
    meshes: dict | None = None,
    assets: dict | None = None,
    primitives: dict | None = None,
    files: dict | None = None,
) -> ExoModel:
    """The exo of ``kin`` with an SEA on each mount and, with ``options.person``, the person and cuffs.

    The arguments are :func:`~seasim.urdf.robot.build_robot`'s (``options`` None: the defaults); a
    person needs the shipped exo's link layout (:func:`~seasim.exo.model.person.check_layout`).

    Raises
    ------
    SeasimError
        Naming the mount, joint or link at fault.
    """
    options = (options or ExoOptions()).validate()
    hooks = None
    if options.person is not None:
        check_layout(kin)
        hooks = PersonHooks(kin, options)
    robot = build_robot(kin, mounts, options, meshes, assets, primitives, files, hooks)
    return ExoModel(**{f.name: getattr(robot, f.name) for f in fields(robot)})
