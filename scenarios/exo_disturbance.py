#!/usr/bin/env python3
"""The ``exo_disturbance`` exoskeleton scenario (``seasim run exo_disturbance``)."""

import sys

from seasim.scenarios import main

if __name__ == "__main__":
    sys.exit(main("exo_disturbance", prog="exo_disturbance.py"))
