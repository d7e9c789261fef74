"""The drive's winding temperature, integrated at the policy rate from the drive's logged current.

:class:`~seasim.controllers.drive.DriveController` integrates its two-node thermal model after a run
(its :meth:`~seasim.controllers.drive.DriveController.thermal`); an environment needs the temperature
while it runs. :class:`WindingThermal` steps the same model once per policy period with the period's
mean copper loss ``R(T_w) mean(i**2)`` (the current of every control sample of the period, from the
drive's log): explicit Euler with the policy period (10 ms at 100 Hz) against thermal time constants
of seconds to minutes.
"""

from __future__ import annotations

import numpy as np

from ..controllers.drive import DriveController
from ..drive.model import COPPER_ALPHA_PER_K

__all__ = ["WindingThermal"]


class WindingThermal:
    """Winding and housing temperatures of the drives of ``drive``, stepped per policy period.

    Parameters
    ----------
    drive : DriveController
        The drive whose current log (``log_i``) and thermal parameters are read.
    """

    def __init__(self, drive: DriveController) -> None:
        self.drive = drive
        self.reset()

    def reset(self) -> None:
        """Both nodes at ambient temperature."""
        self.winding_C = self.drive.t_amb.copy()
        self.housing_C = self.drive.t_amb.copy()

    def step(self, k0: int, k1: int, dt: float) -> np.ndarray:
        """Advance ``dt`` s with the mean copper loss of the drive's samples ``k0:k1``; the current (n,) of the last."""
        dr = self.drive
        i = dr.log_i[k0:k1]
        if not len(i):
            return np.zeros(dr.n)
        i2 = np.mean(i * i, axis=0)
        tw, th = self.winding_C, self.housing_C
        p = dr.R * (1.0 + COPPER_ALPHA_PER_K * (tw - 25.0)) * i2
        q = (tw - th) / dr.rth1
        self.winding_C = tw + dt * (p - q) / dr.cw
        self.housing_C = th + dt * (q - (th - dr.t_amb) / dr.rth2) / dr.ch
        return i[-1]
