"""A simulation trace: time plus named signal columns with units in their names.

Column names follow ``<sea>/<signal>_<unit>`` (``sea/F_l_N``, ``sea/x_l_m``); ``t_s`` is
time in seconds. A trace knows whether it is complete: a run stopped by divergence or
Ctrl-C keeps its partial trace with ``complete = False`` and a ``stop_reason``.
"""

from __future__ import annotations

import io
import json
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .atomic import atomic_path, write_text
from .errors import SeasimError

__all__ = ["Trace", "load_trace"]


@dataclass
class Trace:
    """Time series of one run."""

    columns: dict[str, np.ndarray]
    """Column name -> 1-D array; every column has the length of ``columns["t_s"]``."""

    meta: dict = field(default_factory=dict)
    """Scenario name, parameters, rates, ``complete`` and ``stop_reason``."""

    def __post_init__(self):
        n = len(self.columns["t_s"])
        for name, col in self.columns.items():
            if len(col) != n:
                raise ValueError(f"column {name} has {len(col)} rows, t_s has {n}")
        self.meta.setdefault("complete", True)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.columns[name]
        except KeyError:
            raise SeasimError("trace column", name, "one of " + ", ".join(self.columns)) from None

    def __len__(self) -> int:
        return len(self.columns["t_s"])

    @property
    def t(self) -> np.ndarray:
        return self.columns["t_s"]

    @property
    def complete(self) -> bool:
        return bool(self.meta.get("complete", True))

    def save(self, path: os.PathLike) -> Path:
        """Write atomically as ``.npz`` (columns + JSON meta) or ``.csv`` (meta in a ``#`` line)."""
        path = Path(path)
        if path.suffix == ".npz":
            with atomic_path(path) as tmp:
                np.savez_compressed(tmp, **self.columns, __meta__=np.array(json.dumps(self.meta)))
        elif path.suffix == ".csv":
            names = list(self.columns)
            buf = io.StringIO()
            buf.write("# " + json.dumps(self.meta) + "\n")
            buf.write(",".join(names) + "\n")
            np.savetxt(buf, np.column_stack([self.columns[n] for n in names]), delimiter=",", fmt="%.17g")
            write_text(path, buf.getvalue())
        else:
            raise SeasimError("trace file", str(path), "a name ending in .npz or .csv")
        return path


def load_trace(path: os.PathLike) -> Trace:
    """Read a trace written by :meth:`Trace.save`."""
    path = Path(path)
    if path.suffix == ".npz":
        with np.load(path) as z:
            meta = json.loads(str(z["__meta__"]))
            cols = {k: z[k] for k in z.files if k != "__meta__"}
        return Trace(cols, meta)
    if path.suffix == ".csv":
        with open(path) as f:
            meta = json.loads(f.readline()[2:])
            names = f.readline().strip().split(",")
            data = np.loadtxt(f, delimiter=",", ndmin=2)
        return Trace({n: data[:, i] for i, n in enumerate(names)}, meta)
    raise SeasimError("trace file", str(path), "a name ending in .npz or .csv")
