#!/usr/bin/env python3
"""10 N force step on the fixed-load SEA bench under the paper's PID (``seasim run pid_step``)."""

import sys

from seasim.scenarios import main

if __name__ == "__main__":
    sys.exit(main("pid_step", prog="pid_step.py"))
