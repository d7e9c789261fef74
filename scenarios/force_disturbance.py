#!/usr/bin/env python3
"""Figures 10-11: trapezoidal force reference with Gaussian-windowed disturbance (``seasim run force_disturbance``)."""

import sys

from seasim.scenarios import main

if __name__ == "__main__":
    sys.exit(main("force_disturbance", prog="force_disturbance.py"))
