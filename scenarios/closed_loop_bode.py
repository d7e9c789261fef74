#!/usr/bin/env python3
"""Figure 9: closed-loop F_l/F_ref by multisine excitation in MuJoCo (``seasim run closed_loop_bode``)."""

import sys

from seasim.scenarios import main

if __name__ == "__main__":
    sys.exit(main("closed_loop_bode", prog="closed_loop_bode.py"))
