"""Write a generated controller module, compile it strictly, run its test program on a trace.

Used by ``seasim export-c`` (:mod:`seasim.commands.export_c`) and its tests: the module of
:func:`seasim.native.codegen.generate` is written atomically into the output folder, compiled with
:data:`seasim.native.build.STRICT_FLAGS` into its test program (in the build cache), and the
program replays a reference input trace; :func:`compare` measures how far its commands are from
the Python controller's.
"""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import numpy as np

from ..atomic import write_text
from .build import STRICT_FLAGS, build, find_compiler
from .codegen import CLaw, generate

__all__ = ["write_module", "write_trace", "run_test_program", "compare"]


def write_module(files: dict, out_dir: os.PathLike) -> list:
    """Write ``files`` (``{name: text}``) into ``out_dir`` atomically; returns the paths."""
    out = Path(out_dir)
    paths = [write_text(out / name, text) for name, text in files.items()]
    for p, text in zip(paths, files.values()):
        if p.read_text() != text:  # verified before anyone uses it
            raise OSError(f"{p} does not hold what was written")
    return paths


def write_trace(
    path: os.PathLike, inputs: np.ndarray, names, expected: np.ndarray | None = None, header: str = ""
) -> Path:
    """A reference trace file the test program reads: one sample per line, 17 significant digits."""
    inputs = np.atleast_2d(np.asarray(inputs, float))
    cols = list(names) + (["F_m_cmd_python_N"] if expected is not None else [])
    lines = [f"# {line}" for line in header.splitlines()] + ["# " + ",".join(cols)]
    data = inputs if expected is None else np.column_stack([inputs, expected])
    lines += [",".join(format(float(v), ".17g") for v in row) for row in data]
    return write_text(path, "\n".join(lines) + "\n")


def run_test_program(
    law: CLaw, inputs: np.ndarray, prefix: str = "seasim_ctrl", real: str = "double", cc: str | None = None
) -> np.ndarray:
    """Compile ``law``'s module with the strict flags and replay ``inputs`` (n_samples, n_inputs).

    Returns ``(n_samples, 2)``: the saturated and the unsaturated command of each sample, N.
    """
    files = generate(law, prefix, real)
    exe = build(files, f"{prefix}_test", kind="program", flags=STRICT_FLAGS, cc=cc or find_compiler())
    text = "\n".join(",".join(format(float(v), ".17g") for v in row) for row in np.atleast_2d(inputs)) + "\n"
    res = subprocess.run([str(exe)], input=text, capture_output=True, text=True, timeout=120)
    if res.returncode != 0:
        raise RuntimeError(f"{exe.name} failed ({res.returncode}): {res.stderr.strip()}")
    out = np.array([[float(v) for v in line.split(",")] for line in res.stdout.splitlines() if line])
    if out.shape != (len(np.atleast_2d(inputs)), 2):
        raise RuntimeError(f"{exe.name} printed {out.shape} values for {len(inputs)} samples")
    return out


def compare(a: np.ndarray, b: np.ndarray) -> dict:
    """``max |a - b|`` (N) and that divided by ``max |b|`` (the relative deviation on the trace)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    diff = float(np.max(np.abs(a - b))) if a.size else 0.0
    scale = float(np.max(np.abs(b))) if b.size else 0.0
    return {"max_abs_diff_N": diff, "max_rel_diff": diff / scale if scale > 0 else diff}
