"""Any URDF with SEAs on named joints, as a MuJoCo model (:class:`mujoco.MjSpec` on :mod:`seasim.model`).

One concept per module: reading (:mod:`.reader` with yourdfpy into the dataclasses of
:mod:`.kinematics`; raw-XML checks and xacro in :mod:`.raw`, frame links merged by
:mod:`.fixed_links`), meshes (:mod:`.meshes`), where each SEA is pinned (:mod:`.mount`) and its
moment arm r(q) (:mod:`.moment_arm`), the robot builder (:mod:`.robot`: the links of :mod:`.tree`,
the SEA chains of :mod:`.sea_chain`, the ``<mujoco>`` block of :mod:`.mjcf`, a caller's additions
through :class:`~seasim.urdf.robot.RobotHooks`), the scene and poses (:mod:`.scene`), the floor
check (:mod:`.floor`) and ``seasim import-urdf`` (:mod:`.importer`; SEA files:
:mod:`seasim.drive.params_file`). The exoskeleton (:mod:`seasim.exo`) is one such robot, with a
person inside.
"""

__all__: list[str] = []
