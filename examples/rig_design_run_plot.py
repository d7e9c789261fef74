"""Design an H-infinity force controller for your SEA, run it on the test rig, plot the result.

    python examples/rig_design_run_plot.py [--sea-params examples/sea/paper.toml] [--duration 12] [--out out/example_rig]

Steps: the SEA from a parameter file; ``design`` (python-control + slycot); the controller file;
the ``force_disturbance`` scenario (the paper's Figure 10 run) with that file; a figure of F_l
against F_ref from the returned trace.
"""

import argparse
from pathlib import Path

import seasim  # noqa: F401  (first: picks the OpenGL platform before mujoco loads)
from seasim.design.ctrlfile import save_controller
from seasim.design.pipeline import design
from seasim.drive.params_file import load_sea_file
from seasim.scenarios import run
from seasim.scenarios.force_disturbance import ForceDisturbanceOptions
from seasim.viz.plotting import plt, save_figure

ROOT = Path(__file__).resolve().parent.parent


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sea-params", type=Path, default=ROOT / "examples" / "sea" / "paper.toml")
    ap.add_argument("--duration", type=float, default=12.0, help="simulated time, s (> 2)")
    ap.add_argument("--out", type=Path, default=Path("out/example_rig"))
    args = ap.parse_args(argv)

    sea, drive = load_sea_file(args.sea_params)  # SEAParams, DriveParams
    d = design("force", sea, "paper", rate_hz=10000)  # H-infinity synthesis
    print(f"designed: order {d.order}, gamma {d.gamma:.3f}, {d.rate_hz:g} Hz")
    ctrl = save_controller(d, args.out / "force.json")

    options = ForceDisturbanceOptions(controller=ctrl, sea_params=args.sea_params, duration=args.duration)
    result = run("force_disturbance", options, out=args.out)  # traces, metrics, figures
    tr = result.traces["disturbance_hinf"]
    print("H-infinity peak error in the disturbance window:", f"{result.metrics['hinf']['peak_error_N']:.3f} N")

    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(tr.t, tr["sea/F_ref_N"], "k--", lw=1, label="F_ref")
    ax.plot(tr.t, tr["sea/F_l_N"], lw=1.5, label="F_l (H-infinity from force.json)")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("force [N]")
    ax.set_title("Example: your controller on your SEA, under the Gaussian-sine disturbance")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))
    print("wrote", save_figure(fig, args.out / "example_rig.png"))
    return result


if __name__ == "__main__":
    main()
