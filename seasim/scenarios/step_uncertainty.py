"""``step_uncertainty`` (paper Figure 8): 10 N force step under +-50 % parametric uncertainty.

The nominal SEA (the paper's, or that of ``--sea-params FILE``), the 8 corners of +-50 % in m_m, b_m
and K_s around it, and a seeded Monte Carlo (uniform in [0.5, 1.5] for each factor), each a MuJoCo run
of a model rebuilt with the perturbed parameters; the controllers stay the nominal designs (for that
nominal SEA). H-infinity against the PID.
"""

from __future__ import annotations

import numpy as np

from ..design.analysis import corner_scales
from ..errors import check
from ..rig.force_run import step_task
from ..sweep import run_many
from ..viz.plotting import plt, save_figure
from .base import MAX_CONTROL_SAMPLES, Scenario, ScenarioResult, check_samples, prepare
from .cli_options import check_finite, opt, options_class
from .force_options import ForceOptions, safety_metrics

__all__ = ["CORNERS", "MAX_SAMPLES", "StepUncertaintyOptions", "mc_scales", "summarise", "rows_csv", "run", "SCENARIO"]

CORNERS = corner_scales()
MAX_SAMPLES = 10000
"""Most Monte Carlo samples of one run."""


@options_class
class StepUncertaintyOptions(ForceOptions):
    """Options of ``step_uncertainty``."""

    CONTROLLER_KIND = None

    samples: int = opt(200, f"Monte Carlo samples, an integer in [0, {MAX_SAMPLES}]")
    seed: int = opt(0, "Monte Carlo seed, an integer >= 0")
    duration: float = opt(0.5, "simulated time per run, s, in (0, 10]")
    workers: int | None = opt(None, "worker processes, >= 1 (default: all cores)")

    def validate(self):
        super().validate()
        for flag, value, low in (("--samples", self.samples, 0), ("--seed", self.seed, 0)):
            check(
                isinstance(value, int) and not isinstance(value, bool) and value >= low,
                flag,
                value,
                f"an integer >= {low}",
            )
        check(self.samples <= MAX_SAMPLES, "--samples", self.samples, f"an integer in [0, {MAX_SAMPLES}]")
        check(
            self.workers is None
            or (isinstance(self.workers, int) and not isinstance(self.workers, bool) and self.workers >= 1),
            "--workers",
            self.workers,
            "an integer >= 1",
        )
        check_finite(self, "duration")
        check(0 < self.duration <= 10, "--duration", self.duration, "seconds in (0, 10]")
        check_samples("--duration", self.duration, self.duration, self.rate)
        runs = 2 * (1 + len(CORNERS) + self.samples)
        check_samples("--samples", self.samples, runs * self.duration, self.rate, 100 * MAX_CONTROL_SAMPLES)
        return self


def mc_scales(samples: int, seed: int) -> list[tuple[float, float, float]]:
    rng = np.random.default_rng(seed)
    return [tuple(float(x) for x in row) for row in rng.uniform(0.5, 1.5, size=(samples, 3))]


def _map(tasks, workers):
    return run_many(_star_step, tasks, workers=workers, desc="step runs")


def _star_step(args):
    return step_task(*args)


def summarise(nominal: dict, corners: list[dict], mc: list[dict]) -> dict:
    def med(key):
        vals = np.array([r[key] for r in mc if r["stable"]], float)
        return float(np.nanmedian(vals)) if vals.size else float("nan")

    return {
        "rise_time_s": nominal["rise_time_s"],
        "overshoot_pct": nominal["overshoot_pct"],
        "settling_time_s": nominal["settling_time_s"],
        "stable": nominal["stable"],
        "corners_stable": bool(all(c["stable"] for c in corners)),
        "corners_stable_count": int(sum(c["stable"] for c in corners)),
        "corners_overshoot_pct_max": float(max(c["overshoot_pct"] for c in corners)),
        "corners_rise_time_s_max": float(np.nanmax([c["rise_time_s"] for c in corners])),
        "mc_samples": len(mc),
        "mc_stable": int(sum(r["stable"] for r in mc)),
        "mc_overshoot_pct_median": med("overshoot_pct"),
        "mc_rise_time_s_median": med("rise_time_s"),
        "mc_settling_time_s_median": med("settling_time_s"),
        "peak_motor_force_N": nominal["peak_motor_force_N"],
        "agreement_pct": nominal["agreement_pct"],
        "corners_agreement_pct_max": float(max(c["agreement_pct"] for c in corners)),
    }


ROW_KEYS = (
    "scale_m",
    "scale_b",
    "scale_k",
    "rise_time_s",
    "overshoot_pct",
    "settling_time_s",
    "final_value",
    "stable",
    "peak_motor_force_N",
)


def rows_csv(rows: list[dict]) -> str:
    """Corner and Monte Carlo rows (corners first) as CSV text, one row per run."""
    lines = [",".join(ROW_KEYS)]
    lines += [",".join(repr(float(r[k])) if k != "stable" else str(bool(r[k])) for k in ROW_KEYS) for r in rows]
    return "\n".join(lines) + "\n"


def run(options: StepUncertaintyOptions | None = None, out=None, observers=()) -> ScenarioResult:
    """Nominal, corner and Monte Carlo step runs of both laws; writes Figure 8 into ``out``."""
    options, out = prepare(options, StepUncertaintyOptions, out, "step_uncertainty")
    laws = [("hinf", options.weights), ("pid", None)]
    scales = [(1.0, 1.0, 1.0)] + CORNERS
    mc = mc_scales(options.samples, options.seed)
    faults = options.sensor_faults()
    safety = options.safety  # limits of each run's own SEA (step_task)
    sea = options.sea_setup()[1] if options.sea_params is not None else None  # None: the paper's
    tasks = [
        (kind, w, options.rate, s, options.duration, 10.0, True, faults, safety, sea)
        for kind, w in laws
        for s in scales
    ]
    tasks += [
        (kind, w, options.rate, s, options.duration, 10.0, False, faults, safety, sea) for kind, w in laws for s in mc
    ]
    results = _map(tasks, options.workers)
    traces, metrics, tables = {}, {}, {}
    per_law = len(scales)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for i, (kind, _) in enumerate(laws):
        det = results[i * per_law : (i + 1) * per_law]
        rnd = results[len(laws) * per_law + i * len(mc) : len(laws) * per_law + (i + 1) * len(mc)]
        metrics[kind] = summarise(det[0], det[1:], rnd)
        tables[f"step_mc_{kind}"] = rows_csv(det[1:] + rnd)
        traces[f"step_{kind}_nominal"] = det[0]["trace"]
        for s, r in zip(CORNERS, det[1:]):
            traces[f"step_{kind}_m{s[0]:g}_b{s[1]:g}_k{s[2]:g}"] = r["trace"]
        ax = axes[i]
        for r in det[1:]:
            ax.plot(r["t_s"], r["F_l_N"], color="0.6", lw=0.8)
        ax.plot(det[0]["t_s"], det[0]["F_l_lti_N"], "C1:", lw=2.5, label="nominal, LTI prediction")
        ax.plot(det[0]["t_s"], det[0]["F_l_N"], "C0", lw=1.5, label="nominal, MuJoCo")
        ax.plot([], [], color="0.6", lw=0.8, label="8 corners of +-50 %, MuJoCo")
        ax.axhline(10.0, color="k", ls="--", lw=0.8)
        label = "PID" if kind == "pid" else f"H-infinity ({options.weights} weights)"
        m = metrics[kind]
        ax.set_title(f"{label}: overshoot {m['overshoot_pct']:.1f} %, rise {1000 * m['rise_time_s']:.1f} ms")
        ax.set_xlabel("time [s]")
        ax.set_xscale("log")
        ax.set_xlim(1e-3, options.duration)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    axes[0].set_ylabel("load force F_l [N]")
    fig.suptitle("Figure 8: closed-loop 10 N step under +-50 % parametric uncertainty")
    fig_path = save_figure(fig, out / f"figure8_step_{options.weights}.png")
    metrics["weights"] = options.weights
    metrics["mc_seed"] = options.seed
    metrics["faults"] = faults.to_dict() if faults is not None else None
    if safety:
        trips = [r.get("safety_trip") for r in results]
        metrics["safety_trip"] = safety_metrics(traces)
        metrics["safety_trips_count"] = int(sum(t is not None for t in trips))
    return ScenarioResult(traces, metrics, [fig_path], tables=tables)


SCENARIO = Scenario(
    "step_uncertainty",
    "Figure 8: 10 N force step, nominal, 8 corners and Monte Carlo of +-50 %",
    StepUncertaintyOptions,
    run,
    headline=(
        "weights",
        "*.overshoot_pct",
        "*.rise_time_s",
        "*.settling_time_s",
        "*.corners_stable_count",
        "*.corners_overshoot_pct_max",
        "*.mc_stable",
        "*.mc_overshoot_pct_median",
        "*.agreement_pct",
    ),
)
