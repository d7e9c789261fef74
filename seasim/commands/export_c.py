"""``seasim export-c CONTROLLER.json --out DIR [--float32] [--prefix NAME]``: the controller as C99.

Writes ``NAME.h``, ``NAME.c`` (the runtime law: discrete state space at its rate, saturation at
the design's F_max, the anti-windup chosen), ``NAME_test.c`` (replays an input trace and prints
the commands), ``NAME_ref.csv`` (a reference input trace with the Python controller's commands)
and ``NAME_export.json`` (what was checked). The reference trace is the controller's inputs
recorded in a closed-loop MuJoCo run on the rig with the design's own SEA (force: a 50 N step
then a 20 N, 20 Hz sine; impedance: a 5 mm trapezoid), followed by an open-loop stretch whose
first input is pushed until the command saturates, so the clip and the anti-windup are replayed
too. With a C compiler the module is compiled with ``cc -std=c99 -Wall -Wextra -Werror
-pedantic``, its test program replays the trace, and the commands must match the Python
controller's to 1e-12 relative (else exit 1); with ``--float32`` the written module computes in
float and the report gives its deviation from the float64 Python controller.
"""

from __future__ import annotations

import datetime
import hashlib
import json
import sys
from pathlib import Path

import numpy as np

__all__ = ["register", "TOLERANCE", "reference_inputs", "python_commands", "claw_from_design"]

TOLERANCE = 1e-12
"""Relative tolerance (max |C - Python| / max |Python|) of the float64 module on the reference trace."""


def register(sub) -> None:
    p = sub.add_parser("export-c", help="export a controller file as a C99 module for a drive, with a test program")
    p.add_argument("controller", metavar="CONTROLLER.json", help="a controller file from seasim design --out")
    p.add_argument("--out", required=True, metavar="DIR", help="folder for NAME.h, NAME.c, NAME_test.c, ...")
    p.add_argument(
        "--prefix",
        default=None,
        metavar="NAME",
        help="C name prefix and file stem (default seasim_force or seasim_impedance)",
    )
    p.add_argument("--float32", action="store_true", help="float arithmetic (drives without double precision)")
    p.add_argument(
        "--anti-windup",
        choices=("none", "hanus"),
        default="none",
        help="none: clip only, as the rig runtime (default); hanus: self-conditioning, as the exo's "
        "force loops (force controllers only)",
    )
    p.add_argument("--json", action="store_true", help="print the export report as JSON")
    p.set_defaults(func=_handler)


def claw_from_design(d, path: Path, anti_windup: str = "none"):
    """The :class:`~seasim.native.codegen.CLaw` of a loaded controller file (``d``: ControllerDesign)."""
    from .. import __version__
    from ..errors import check
    from ..native.codegen import CLaw

    check(
        anti_windup == "none" or d.kind == "force",
        "--anti-windup",
        anti_windup,
        "none for an impedance controller (hanus conditions a force law on its error)",
    )
    K = d.runtime
    units = ("N", "N") if d.kind == "force" else ("m", "m", "N")
    w = d.weights.to_dict()
    prov = {
        "controller file": f"{path.name} (sha256 {hashlib.sha256(path.read_bytes()).hexdigest()[:16]})",
        "kind": f"H-infinity {d.kind} controller",
        "gamma": f"{d.gamma!r}",
        "weights": json.dumps(w, sort_keys=True),
        "SEA params": json.dumps(d.params.to_dict(), sort_keys=True),
        "exported": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "seasim version": __version__,
    }
    if d.spec is not None:
        prov["impedance"] = json.dumps(d.spec.to_dict(), sort_keys=True)
    return CLaw(
        np.asarray(K.A, float),
        np.asarray(K.B, float),
        np.asarray(K.C, float),
        np.asarray(K.D, float),
        tuple(d.inputs),
        units,
        d.rate_hz,
        float(d.params.f_max),
        anti_windup,
        prov,
    ).validate()


def reference_inputs(d) -> np.ndarray:
    """The controller's inputs (n_samples, n_inputs) from a closed-loop rig run, then a saturating stretch."""
    from ..controllers.laws import ForceLaw, ImpedanceLaw

    rate = d.rate_hz
    n = int(round(0.1 * rate))
    t = np.arange(n) / rate
    if d.kind == "force":
        from ..rig.force_run import run_force

        F_ref = np.where(t >= 0.005, 50.0, 0.0) + np.where(t >= 0.05, 20.0 * np.sin(2 * np.pi * 20 * (t - 0.05)), 0.0)
        law = ForceLaw("hinf", "file", rate, d.runtime)
        tr = run_force(law, d.params, F_ref, predict_lti=False)
        names = ("sea/F_ref_N", "sea/F_l_N")
    else:
        from ..rig.impedance_run import run_impedance

        x_ref = 0.005 * np.clip(np.minimum(t / 0.02, (0.1 - t) / 0.02), 0.0, 1.0)
        law = ImpedanceLaw("hinf", "file", rate, d.runtime, d.spec)
        tr = run_impedance(law, x_ref, p=d.params)
        names = ("sea/x_ref_m", "sea/x_l_m", "sea/F_l_N")
    v = np.column_stack([tr[c] for c in names])
    # open loop: push the first input until the feedthrough alone exceeds 1.5 F_max, then release
    push = v[-1].copy()
    push[0] += 1.5 * d.params.f_max / max(abs(float(np.asarray(d.runtime.D)[0, 0])), 1e-300)
    return np.vstack([v, np.repeat(push[None], 40, 0), np.repeat(v[-1:], 40, 0)])


def python_commands(d, inputs: np.ndarray, anti_windup: str = "none") -> np.ndarray:
    """The runtime controller's commands on ``inputs``: (n_samples, 2) saturated, unsaturated, N."""
    from ..runtime import LinearController

    f_max = float(d.params.f_max)
    if anti_windup == "hanus":
        from ..exo.control.loops import ConditionedForceLoop

        ctrl = ConditionedForceLoop(d.runtime, 1, f_max)
    else:
        ctrl = LinearController(d.runtime, tuple(d.inputs), 1)
    out, u = np.zeros((len(inputs), 2)), np.zeros(1)
    for k, row in enumerate(inputs):
        ctrl.update(row[None, :], u)
        out[k, 1] = u[0]
        out[k, 0] = min(max(u[0], -f_max), f_max)  # what ControlLoop applies
    if anti_windup == "hanus":
        out[:, 1] = np.nan  # the conditioned loop keeps no raw command
    return out


FLOAT32_MAX = float(np.finfo(np.float32).max)
"""Largest finite float32 (3.4e38): a larger number in a ``--float32`` module is ``inf`` and does not compile."""


def generate_names(prefix: str) -> list[str]:
    """The names of the module files :func:`seasim.native.codegen.generate` writes for ``prefix``."""
    return [f"{prefix}.h", f"{prefix}.c", f"{prefix}_test.c"]


def check_float32(d, path: Path) -> None:
    """Every number a ``--float32`` module holds fits a float; else one line naming the file and entry."""
    from ..errors import check

    K = d.runtime
    for name in ("A", "B", "C", "D"):
        m = np.atleast_2d(np.asarray(getattr(K, name), float))
        if m.size == 0:
            continue
        i, j = np.unravel_index(int(np.argmax(np.abs(m))), m.shape)
        check(
            abs(float(m[i, j])) <= FLOAT32_MAX,
            f"{path.name}: runtime.{name}[{i}][{j}] (--float32)",
            float(m[i, j]),
            f"a number of magnitude at most {FLOAT32_MAX:.4g} (float), or export without --float32",
        )
    check(
        float(d.params.f_max) <= FLOAT32_MAX,
        f"{path.name}: params.f_max (--float32)",
        float(d.params.f_max),
        f"a number of magnitude at most {FLOAT32_MAX:.4g} (float)",
    )


def _handler(args) -> int:
    from ..atomic import check_target, write_json
    from ..design.ctrlfile import load_controller
    from ..native.build import STRICT_FLAGS, find_compiler
    from ..native.c_text import c_identifier
    from ..native.codegen import generate
    from ..native.export import compare, run_test_program, write_module, write_trace

    # validate everything, compile and replay before anything is written: a refused export leaves nothing
    if args.prefix is not None:
        c_identifier(args.prefix, "--prefix")  # before anything is read or written
    path = Path(args.controller)
    d = load_controller(path)
    prefix = args.prefix or f"seasim_{d.kind}"
    real = "float" if args.float32 else "double"
    if args.float32:
        check_float32(d, path)
    out = Path(args.out)
    names = [*generate_names(prefix), f"{prefix}_ref.csv", f"{prefix}_export.json"]
    for name in names:
        check_target(out / name, "--out")
    law = claw_from_design(d, path, args.anti_windup)
    files = generate(law, prefix, real)
    inputs = reference_inputs(d)
    ref = python_commands(d, inputs, args.anti_windup)
    report = {
        "prefix": prefix,
        "real": real,
        "anti_windup": args.anti_windup,
        "rate_hz": d.rate_hz,
        "samples": len(inputs),
        "files": [*files, f"{prefix}_ref.csv"],
        "compiler": find_compiler() and Path(find_compiler()).name,
        "flags": " ".join(STRICT_FLAGS),
        "tolerance": TOLERANCE,
    }
    ok = True
    if report["compiler"] is None:
        report["checked"] = False
        report["note"] = "no C compiler found: the module was written but not compiled or checked"
    else:
        # a compiler that fails is one line, exit 2 (seasim.errors.guarded), and nothing is written
        c64 = run_test_program(law, inputs, prefix, "double")
        c32 = run_test_program(law, inputs, prefix, "float") if args.float32 else None
        report["float64_vs_python"] = compare(c64[:, 0], ref[:, 0])
        report["checked"] = True
        ok = report["float64_vs_python"]["max_rel_diff"] <= TOLERANCE
        if c32 is not None:
            report["float32_vs_python_float64"] = compare(c32[:, 0], ref[:, 0])
        report["passed"] = ok
    written = write_module(files, out)
    written.append(
        write_trace(
            out / f"{prefix}_ref.csv",
            inputs,
            d.inputs,
            ref[:, 0],
            f"{prefix}: reference input trace (closed-loop rig run, then saturating), "
            f"{len(inputs)} samples at {d.rate_hz:g} Hz",
        )
    )
    write_json(out / f"{prefix}_export.json", report)
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        print(f"wrote {', '.join(p.name for p in written)}, {prefix}_export.json into {out}")
        if report["checked"]:
            r = report["float64_vs_python"]
            print(
                f"  float64 C ({report['compiler']} {report['flags']}) vs the Python controller on "
                f"{len(inputs)} samples: max |diff| {r['max_abs_diff_N']:.3g} N, relative {r['max_rel_diff']:.3g} "
                f"(tolerance {TOLERANCE:g}): {'PASSED' if ok else 'FAILED'}"
            )
            if args.float32:
                r = report["float32_vs_python_float64"]
                print(
                    f"  float32 C vs float64 Python: max |diff| {r['max_abs_diff_N']:.3g} N, "
                    f"relative {r['max_rel_diff']:.3g}"
                )
        else:
            print(f"  {report['note']}", file=sys.stderr)
    return 0 if ok else 1
