#!/usr/bin/env python3
"""The ``exo_gait`` exoskeleton scenario (``seasim run exo_gait``)."""

import sys

from seasim.scenarios import main

if __name__ == "__main__":
    sys.exit(main("exo_gait", prog="exo_gait.py"))
