#!/usr/bin/env python3
"""Figure 12: impedance control, trapezoidal position reference, disturbance (``seasim run impedance_trapezoid``)."""

import sys

from seasim.scenarios import main

if __name__ == "__main__":
    sys.exit(main("impedance_trapezoid", prog="impedance_trapezoid.py"))
