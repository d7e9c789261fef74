"""Options shared by the force-control scenarios."""

from __future__ import annotations

from ..controllers import DEFAULT_RATE_HZ, WEIGHT_SETS

__all__ = ["add_force_options"]


def add_force_options(parser) -> None:
    parser.add_argument("--weights", choices=WEIGHT_SETS, default="paper",
                        help="H-infinity weight set (paper: Table 1 literally; tuned: see docs/design.md)")
    parser.add_argument("--rate", type=float, default=DEFAULT_RATE_HZ, help="control rate, Hz (default 2000)")
    parser.add_argument("--delay", type=int, choices=(0, 1), default=1, help="computation delay, samples")
