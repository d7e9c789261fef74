"""Walk the six-SEA exoskeleton with the person, then look at the knee.

    python examples/exo_gait.py [--cycles 2] [--out out/example_exo]

Typed options instead of argparse namespaces: ``ExoGaitOptions`` (every field documented with its
unit; ``seasim run exo_gait --help`` lists the same options).
"""

import argparse
from pathlib import Path

import numpy as np

import seasim  # noqa: F401
from seasim.scenarios import run
from seasim.scenarios.exo_gait import ExoGaitOptions


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cycles", type=float, default=2.0)
    ap.add_argument("--out", type=Path, default=Path("out/example_exo"))
    args = ap.parse_args(argv)

    options = ExoGaitOptions(cycles=args.cycles, rtf_s=0.0, stiffness=(400.0, 400.0, 200.0))
    result = run("exo_gait", options, out=args.out)
    name = next(iter(result.traces))
    tr = result.traces[name]
    knee = [c for c in tr.columns if "knee" in c and c.endswith("F_l_N")]
    print(f"trace {name}: {len(tr)} samples, columns like {knee[:2]}")
    for c in knee:
        print(f"  {c}: peak |F_l| = {np.max(np.abs(tr[c])):.1f} N")
    print("  joint angle RMS error, deg:", result.metrics["rms_error_deg"])
    print(
        f"  peak cuff force {result.metrics['peak_cuff_force_N_max']:.1f} N, "
        f"real-time factor {result.metrics['real_time_factor_with_controllers']:.2f}"
    )
    return result


if __name__ == "__main__":
    main()
