#!/usr/bin/env python3
"""Figure 8: 10 N force step, nominal, 8 corners and Monte Carlo of +-50 % (``seasim run step_uncertainty``)."""

import sys

from seasim.scenarios import main

if __name__ == "__main__":
    sys.exit(main("step_uncertainty", prog="step_uncertainty.py"))
