"""The lower-limb exoskeleton: six SEAs on a human-worn exo, built from a URDF (:mod:`seasim.urdf`).

One job per sub-package:

* :mod:`.model`: the person (:mod:`.model.anthropometry`, Winter 2009; :mod:`.model.person` the
  human tree and the cuffs), the exo's options and model (:mod:`.model.options`), the exo = the URDF
  robot + the person (:mod:`.model.build`), poses (:mod:`.model.poses`), the shipped exo
  (:mod:`.model.shipped`: ``models/exo/exo.urdf``, its mounts, the one function that builds it) and an
  ``import-urdf`` folder as ``--model DIR`` (:mod:`.model.model_dir`);
* :mod:`.control`: the impedance cascade (:mod:`.control.cascade`), the force loops
  (:mod:`.control.loops`, their native fields :mod:`.control.native`), the safety monitor
  (:mod:`.control.monitor`), the CPG gait reference (:mod:`.control.gait`), the controller stack of a
  run (:mod:`.control.stack`), its safety limits (:mod:`.control.limits`), drives
  (:mod:`.control.drives`) and the cuffs' forces and torques (:mod:`.control.cuffs`);
* :mod:`.checks`: locked-joint response and static torque (:mod:`.checks.locked`), end stops
  (:mod:`.checks.joint_limits`), the energy balance (:mod:`.checks.energy`), floor contacts
  (:mod:`.checks.floor`) and MuJoCo warnings (:mod:`.checks.warnings`);
* :mod:`.walking`: free walking with a ZMP plan.
"""

from __future__ import annotations

from .model.shipped import EXO_DIR, EXO_URDF, load_exo, write_exo_models

__all__ = ["EXO_DIR", "EXO_URDF", "load_exo", "write_exo_models"]
