"""``seasim reproduce``: every test of the paper's section 5, in MuJoCo, with claim verdicts.

For each weight set (``paper`` = Table 1 literally, ``tuned`` = seasim's documented set) it
designs the controllers, runs the scenarios with the controllers in the control callback,
and writes into the output folder

- ``figures/``: PNGs numbered as the paper's figures (5, 7, 8, 9, 10, 11, 12, 13);
- ``traces/``: one trace per time-domain run, and the Monte Carlo rows as CSV tables;
- ``metrics.json``: ``metrics[W][T][C][M]``, the impedance metrics, the MuJoCo-against-LTI
  agreement of every scenario, the step and disturbance metrics with each real-device fault on
  (``metrics[W]["faults"]``, full runs only: :func:`seasim.reproduce.fault_table.fault_table`), and ``claims``
  judged from those numbers (:mod:`seasim.reproduce.claims`);
- ``report.md``: the claims table, the figures, the assumptions and the agreement.

With ``sea_params`` (``seasim reproduce --sea-params FILE.toml``) every stage runs on that SEA, with
controllers designed for it: the tests are the paper's, the verdicts then concern the user's SEA (the
report and ``metrics["sea"]`` say so). Without it, the paper's SEA (section 5).
"""

from __future__ import annotations

import platform
import time
from pathlib import Path

from tqdm import tqdm

from .. import __version__
from ..atomic import write_json, write_text
from ..design.weights import WEIGHT_SETS
from ..errors import check
from ..scenarios import closed_loop_bode, force_disturbance, impedance_trapezoid, impedance_zero_ref, step_uncertainty
from .claims import THRESHOLDS, judge
from .design_summary import design_report_for_reproduce
from .fault_table import fault_table

__all__ = ["reproduce", "parse_weights", "QUICK", "FULL", "REPRODUCE_RATE_HZ"]

FULL = {"samples": 200, "frequencies": 20}
QUICK = {"samples": 16, "frequencies": 15}


def parse_weights(text: str) -> list[str]:
    names = [w.strip() for w in text.split(",") if w.strip()]
    for w in names:
        check(w in WEIGHT_SETS, "--weights", text, "a comma-separated list of " + ", ".join(WEIGHT_SETS))
    check(
        len(names) > 0 and len(set(names)) == len(names),
        "--weights",
        text,
        "a non-empty comma-separated list without repeats of " + ", ".join(WEIGHT_SETS),
    )
    return names


def _save_traces(result, traces_dir: Path, prefix: str) -> None:
    for name, trace in result.traces.items():
        trace.save(traces_dir / f"{prefix}_{name}.npz")
    for name, text in result.tables.items():
        write_text(traces_dir / f"{prefix}_{name}.csv", text)


IMPEDANCE = {"impedance_trapezoid": impedance_trapezoid, "impedance_zero_ref": impedance_zero_ref}
"""The impedance stages and their scenario modules."""

REPRODUCE_RATE_HZ = 10000.0
"""Control rate of the reproduction, Hz. The paper's results are continuous-time; at 10 kHz the sampled
loop (with its one-sample delay) stays within 5 % of the continuous design for both weight sets, at 2 kHz
the tuned force design does not (docs/design.md, section 5)."""


def reproduce(
    out: Path,
    weights: list[str],
    quick: bool = False,
    workers: int | None = None,
    rate_hz: float = REPRODUCE_RATE_HZ,
    sea_params: Path | None = None,
) -> dict:
    """Run everything; returns the metrics dict that is also written to ``out/metrics.json``.

    ``sea_params`` is an SEA parameter file (as ``examples/sea/paper.toml``; checked with one-line
    errors before anything runs): the SEA of every stage instead of the paper's.
    """
    from ..drive.presets import resolve_sea

    label, sea = resolve_sea("paper", sea_params)[:2]
    cfg = QUICK if quick else FULL
    out = Path(out)
    figures, traces = out / "figures", out / "traces"
    figures.mkdir(parents=True, exist_ok=True)
    traces.mkdir(parents=True, exist_ok=True)
    t_start = time.perf_counter()
    metrics: dict = {
        "seasim_version": __version__,
        "quick": quick,
        "rate_hz": rate_hz,
        "thresholds": THRESHOLDS,
        "python": platform.python_version(),
        "sea": {"source": "paper" if sea_params is None else label, **sea.to_dict()},
    }
    extra = {} if sea_params is None else {"sea_params": Path(sea_params)}  # the scenarios' --sea-params
    names = ["design", "step", "bandwidth", "disturbance", "impedance_trapezoid", "impedance_zero_ref"]
    if not quick:
        names.append("faults")
    stages = [(W, s) for W in weights for s in names]
    bar = tqdm(stages, desc="reproduce", unit="stage", leave=True)
    figs: dict[str, list[Path]] = {W: [] for W in weights}
    for W, stage in bar:
        bar.set_postfix_str(f"{W}: {stage}")
        mW = metrics.setdefault(W, {"agreement": {}})
        if stage == "design":
            rep, paths = design_report_for_reproduce(
                W, int(rate_hz), figures, params=sea, mc_n=50 if quick else 1000, n_omega=12 if quick else 40
            )
            mW["design"] = rep
            figs[W] += paths
        elif stage == "step":
            res = step_uncertainty.run(
                step_uncertainty.StepUncertaintyOptions(
                    weights=W, rate=rate_hz, samples=cfg["samples"], workers=workers, **extra
                ),
                figures,
            )
            _save_traces(res, traces, W)
            mW["step"] = {c: res.metrics[c] for c in ("hinf", "pid")}
            mW["agreement"]["step_uncertainty"] = max(
                res.metrics["hinf"]["agreement_pct"], res.metrics["pid"]["agreement_pct"]
            )
            figs[W] += res.figures
        elif stage == "bandwidth":
            res = closed_loop_bode.run(
                closed_loop_bode.ClosedLoopBodeOptions(
                    weights=W, rate=rate_hz, frequencies=cfg["frequencies"], **extra
                ),
                figures,
            )
            _save_traces(res, traces, W)
            mW["bandwidth"] = {c: res.metrics[c] for c in ("hinf", "pid")}
            mW["agreement"]["closed_loop_bode_db"] = max(res.metrics[c]["max_err_db"] for c in ("hinf", "pid"))
            figs[W] += res.figures
        elif stage == "disturbance":
            res = force_disturbance.run(
                force_disturbance.ForceDisturbanceOptions(weights=W, rate=rate_hz, **extra), figures
            )
            _save_traces(res, traces, W)
            mW["disturbance"] = {c: res.metrics[c] for c in ("hinf", "pid")}
            mW["agreement"]["force_disturbance"] = max(res.metrics[c]["agreement_pct"] for c in ("hinf", "pid"))
            figs[W] += res.figures
        elif stage == "faults":
            mW["faults"] = fault_table(
                W, rate_hz, quick=False, workers=workers, sea=None if sea_params is None else sea
            )
        else:
            case = stage.removeprefix("impedance_")
            module = IMPEDANCE[stage]
            res = module.run(module.SCENARIO.options(weights=W, rate=rate_hz, **extra), figures)
            _save_traces(res, traces, W)
            mW.setdefault("impedance", {})[case] = {**res.metrics["impedance"], "pid": res.metrics["pid"]}
            mW["agreement"][stage] = res.metrics["agreement_pct"]
            figs[W] += res.figures
    metrics["claims"] = [c for W in weights for c in judge(W, metrics[W])]
    metrics["wall_time_s"] = time.perf_counter() - t_start
    write_json(out / "metrics.json", metrics)
    write_text(out / "report.md", report_markdown(metrics, weights, figs, out))
    return metrics


def report_markdown(metrics: dict, weights: list[str], figs: dict, out: Path) -> str:
    from .report import render

    return render(metrics, weights, {W: [p.relative_to(out).as_posix() for p in figs[W]] for W in weights})
