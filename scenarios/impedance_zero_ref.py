#!/usr/bin/env python3
"""Figure 13: impedance control, zero reference, end-effector follows Z(s) F_l (``seasim run impedance_zero_ref``)."""

import sys

from seasim.scenarios import main

if __name__ == "__main__":
    sys.exit(main("impedance_zero_ref", prog="impedance_zero_ref.py"))
