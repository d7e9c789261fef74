"""The contacts of the floor during a run: which geom touches it, with what force, where."""

from __future__ import annotations

from collections.abc import Iterator

import mujoco
import numpy as np

__all__ = ["floor_contacts"]


def floor_contacts(
    model: mujoco.MjModel, data: mujoco.MjData, floor: int, buf: np.ndarray | None = None
) -> Iterator[tuple[int, np.ndarray, object]]:
    """Yield ``(geom, force, contact)`` for each active contact of geom ``floor`` with another geom.

    ``force`` is the contact force on ``geom`` (the one that is not the floor) in the world frame, N,
    from :func:`mujoco.mj_contactForce` (contact frame) turned by the contact frame's rows; ``contact``
    is MuJoCo's contact struct (``pos`` the contact point, m). Read it between ``mj_step`` calls, not
    in the control callback (there ``efc_force`` is the previous step's). ``buf``: a 6-vector to reuse.
    """
    f6 = np.zeros(6) if buf is None else buf
    for c in range(data.ncon):
        con = data.contact[c]
        if floor not in (con.geom1, con.geom2):
            continue
        mujoco.mj_contactForce(model, data, c, f6)
        f = con.frame.reshape(3, 3).T @ f6[:3]  # the force on geom2, world frame
        if con.geom1 == floor:
            yield con.geom2, f, con
        else:
            yield con.geom1, -f, con
