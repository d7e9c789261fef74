"""Gymnasium environments of the SEA rig and the exoskeleton (the optional ``rl`` extra: ``pip install -e ".[rl]"``).

Importing this package registers them with Gymnasium:

- ``seasim/SEAForce-v0`` (:class:`~.sea_force.SEAForceEnv`): force tracking on the paper's test rig;
- ``seasim/ExoAssist-v0`` (:class:`~.exo_assist.ExoAssistEnv`): assistance torques on the six-SEA exo.

``gymnasium.make("seasim/SEAForce-v0", **options)`` passes the options to the class. docs/rl.md
describes both, their observations, rewards, options and speed.
"""

from __future__ import annotations

import gymnasium

from .exo_assist import ExoAssistEnv
from .sea_force import SEAForceEnv

__all__ = ["SEAForceEnv", "ExoAssistEnv", "ENV_IDS"]

ENV_IDS = ("seasim/SEAForce-v0", "seasim/ExoAssist-v0")
"""The registered environment ids."""

if "seasim/SEAForce-v0" not in gymnasium.registry:
    gymnasium.register("seasim/SEAForce-v0", entry_point="seasim.envs.sea_force:SEAForceEnv")
if "seasim/ExoAssist-v0" not in gymnasium.registry:
    gymnasium.register("seasim/ExoAssist-v0", entry_point="seasim.envs.exo_assist:ExoAssistEnv")
