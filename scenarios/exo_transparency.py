#!/usr/bin/env python3
"""The ``exo_transparency`` exoskeleton scenario (``seasim run exo_transparency``)."""

import sys

from seasim.scenarios import main

if __name__ == "__main__":
    sys.exit(main("exo_transparency", prog="exo_transparency.py"))
