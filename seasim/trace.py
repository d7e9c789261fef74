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

__all__ = ["Trace", "load_trace", "meta_path", "parquet_available"]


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

    def __repr__(self) -> str:
        """Short: samples, duration, channel count, a few channel names, meta keys (never the arrays)."""
        names = [n for n in self.columns if n != "t_s"]
        shown = ", ".join(names[:4]) + (f", ... (+{len(names) - 4})" if len(names) > 4 else "")
        t = self.columns["t_s"]
        span = f", {float(t[-1] - t[0]):.4g} s" if len(t) else ""
        keys = list(self.meta)
        meta = ", ".join(keys[:6]) + (", ..." if len(keys) > 6 else "")
        state = "" if self.complete else f", incomplete: {self.meta.get('stop_reason')}"
        return f"<Trace {len(self)} samples{span}, {len(names)} channels [{shown}]; meta: {meta}{state}>"

    def to_pandas(self):
        """The columns as a ``pandas.DataFrame`` indexed by ``t_s`` (meta in ``df.attrs``); needs pandas."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("Trace.to_pandas needs pandas: pip install pandas") from None
        index = pd.Index(np.asarray(self.columns["t_s"]), name="t_s")
        df = pd.DataFrame({k: np.asarray(v) for k, v in self.columns.items() if k != "t_s"}, index=index)
        df.attrs.update(self.meta)
        return df

    @property
    def t(self) -> np.ndarray:
        return self.columns["t_s"]

    @property
    def complete(self) -> bool:
        return bool(self.meta.get("complete", True))

    def save(self, path: os.PathLike) -> Path:
        """Write atomically as ``.npz`` (columns + JSON meta), ``.csv`` or ``.parquet``.

        A CSV is plain: a header row of the column names and one row of numbers per sample
        (``pandas.read_csv`` reads it as it is); the metadata goes into the sidecar
        ``<stem>.meta.json`` (:func:`meta_path`). Parquet (needs pyarrow) keeps the metadata in the
        file's schema metadata under ``seasim``.
        """
        path = Path(path)
        if path.suffix == ".npz":
            with atomic_path(path) as tmp:
                np.savez_compressed(tmp, **self.columns, __meta__=np.array(json.dumps(self.meta)))
        elif path.suffix == ".csv":
            names = list(self.columns)
            buf = io.StringIO()
            buf.write(",".join(names) + "\n")
            np.savetxt(buf, np.column_stack([self.columns[n] for n in names]), delimiter=",", fmt="%.17g")
            write_text(meta_path(path), json.dumps(self.meta, indent=1) + "\n")
            write_text(path, buf.getvalue())
        elif path.suffix == ".parquet":
            pa, pq = _arrow("trace file", path)
            table = pa.table({k: np.asarray(v) for k, v in self.columns.items()})
            table = table.replace_schema_metadata({"seasim": json.dumps(self.meta)})
            with atomic_path(path, suffix=".parquet") as tmp:
                pq.write_table(table, tmp)
        else:
            raise SeasimError("trace file", str(path), "a name ending in .npz, .csv or .parquet")
        return path


def meta_path(path: os.PathLike) -> Path:
    """The sidecar JSON of a CSV trace: ``run.csv`` -> ``run.meta.json``."""
    path = Path(path)
    return path.with_name(path.stem + ".meta.json")


def parquet_available() -> bool:
    """Whether pyarrow is installed (Parquet traces are optional; seasim does not require pyarrow)."""
    try:
        import pyarrow  # noqa: F401
        import pyarrow.parquet  # noqa: F401
    except ImportError:
        return False
    return True


def _arrow(field: str, path):
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise SeasimError(
            field, str(path), "a .npz or .csv name (Parquet needs pyarrow: pip install pyarrow)"
        ) from None
    return pa, pq


def load_trace(path: os.PathLike) -> Trace:
    """Read a trace written by :meth:`Trace.save` (also CSVs of older versions, metadata in a ``#`` line)."""
    path = Path(path)
    if path.suffix == ".npz":
        with np.load(path) as z:
            meta = json.loads(str(z["__meta__"]))
            cols = {k: z[k] for k in z.files if k != "__meta__"}
        return Trace(cols, meta)
    if path.suffix == ".csv":
        with open(path) as f:
            first = f.readline()
            meta = json.loads(first[2:]) if first.startswith("#") else None
            names = (f.readline() if meta is not None else first).strip().split(",")
            data = np.loadtxt(f, delimiter=",", ndmin=2)
        if meta is None:
            side = meta_path(path)
            meta = json.loads(side.read_text()) if side.is_file() else {}
        return Trace({n: data[:, i] for i, n in enumerate(names)}, meta)
    if path.suffix == ".parquet":
        _, pq = _arrow("trace file", path)
        table = pq.read_table(path)
        meta = json.loads((table.schema.metadata or {}).get(b"seasim", b"{}"))
        return Trace({n: table.column(n).to_numpy() for n in table.column_names}, meta)
    raise SeasimError("trace file", str(path), "a name ending in .npz, .csv or .parquet")
