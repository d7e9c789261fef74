"""Check the simulated bench of your own SEA against its transfer function (eq. 5), from Python.

    python examples/own_sea_validate.py [--sea-params FILE.toml] [--k-s 150000]

The same measurement as ``seasim validate --sea-params FILE``: frequency response F_l/F_m of the
MuJoCo rig against the LTI model of the SEA, and the mass, damping and stiffness identified from it.
"""

import argparse
from pathlib import Path

import seasim  # noqa: F401
from seasim.drive.params_file import load_sea_file
from seasim.rig.validate import measure_frf

ROOT = Path(__file__).resolve().parent.parent


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sea-params", type=Path, default=ROOT / "examples" / "sea" / "paper.toml")
    ap.add_argument("--k-s", type=float, default=None, help="override the spring stiffness, N/m")
    args = ap.parse_args(argv)
    sea, _ = load_sea_file(args.sea_params)
    if args.k_s is not None:
        sea = sea.replace(k_s=args.k_s).validate()
    r = measure_frf(sea)
    print(
        f"K_s = {sea.k_s:g} N/m: max error {r.frf_max_err_db:.3f} dB, {r.frf_max_err_deg:.2f} deg "
        f"up to {r.err_band_rad_s:g} rad/s; identified k = {r.k_identified_N_per_m:.1f} N/m"
    )
    return r


if __name__ == "__main__":
    main()
