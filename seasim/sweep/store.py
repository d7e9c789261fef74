"""Durable sweep rows and the results file.

While a sweep runs, every finished row is appended to a journal next to the results file
(``<results>.rows.jsonl``: a header line with the spec's fingerprint, then one JSON object per
row) and flushed at once, so a killed sweep loses at most the rows in flight; a rerun reads the
journal, drops a torn last line if the kill cut one, and runs only the missing rows. The
results file (CSV, or Parquet for a ``.parquet`` name) is written atomically from the journal
once every row is there, sorted by row index: it never exists half-written, and it is the same
file however the rows were computed or how often the sweep was interrupted.
"""

from __future__ import annotations

import json
import math
import os
import time
from pathlib import Path

from ..atomic import atomic_path, write_text
from ..errors import SeasimError, check

__all__ = ["RowStore", "journal_path", "write_results", "RESULT_FORMATS", "JOURNAL_VERSION"]

RESULT_FORMATS = (".csv", ".parquet")
JOURNAL_VERSION = 1
_FSYNC_EVERY_S = 2.0


def journal_path(results: os.PathLike) -> Path:
    """The journal of the results file ``results``."""
    results = Path(results)
    return results.with_name(results.name + ".rows.jsonl")


class RowStore:
    """The journal of one sweep (see the module docstring).

    Parameters
    ----------
    path : path
        Journal file.
    fingerprint : str
        The spec's fingerprint; a journal of another spec is refused (our error naming it).
    fresh : bool
        Discard an existing journal and start over.
    """

    def __init__(self, path: os.PathLike, fingerprint: str, fresh: bool = False):
        self.path = Path(path)
        self.fingerprint = fingerprint
        self.rows: dict[int, dict] = {}
        if fresh and self.path.exists():
            self.path.unlink()
        if self.path.exists():
            self._load()
        else:
            header = {"seasim_sweep_journal": JOURNAL_VERSION, "fingerprint": fingerprint}
            write_text(self.path, json.dumps(header) + "\n")
        self._file = open(self.path, "a", encoding="utf-8")
        self._synced = time.monotonic()

    def _load(self) -> None:
        data = self.path.read_bytes()
        good = 0
        lines = data.split(b"\n")
        for n, line in enumerate(lines[:-1]):          # the part after the last newline is torn
            try:
                obj = json.loads(line)
            except ValueError:
                break
            if n == 0:
                if not isinstance(obj, dict) or obj.get("seasim_sweep_journal") != JOURNAL_VERSION:
                    raise SeasimError("journal", str(self.path), "a seasim sweep journal (delete it or use --fresh)")
                if obj.get("fingerprint") != self.fingerprint:
                    raise SeasimError("sweep file", str(self.path),
                                      "the same spec as the one that started this journal: the spec changed, "
                                      "so rerun with --fresh (or another --out) to start over")
            else:
                self.rows[int(obj["index"])] = obj
            good += len(line) + 1
        if good == 0:
            raise SeasimError("journal", str(self.path), "a seasim sweep journal with its header (delete it or use --fresh)")
        if good < len(data):
            os.truncate(self.path, good)                # drop the torn tail before appending

    def append(self, row: dict) -> None:
        """Record a finished row durably (flushed now; fsync at most every 2 s and at close)."""
        line = json.dumps(row, allow_nan=True)
        self._file.write(line + "\n")
        self._file.flush()
        now = time.monotonic()
        if now - self._synced > _FSYNC_EVERY_S:
            os.fsync(self._file.fileno())
            self._synced = now
        self.rows[int(row["index"])] = json.loads(line)   # exactly what a resumed sweep reads back

    def close(self) -> None:
        if not self._file.closed:
            self._file.flush()
            os.fsync(self._file.fileno())
            self._file.close()

    def __enter__(self) -> "RowStore":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _cell(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "nan" if math.isnan(value) else repr(value)     # repr round-trips exactly
    if isinstance(value, int):
        return str(value)
    text = str(value)
    if any(c in text for c in ',"\n\r'):
        text = '"' + text.replace('"', '""') + '"'
    return text


def write_results(path: os.PathLike, rows: list[dict], columns: list[str]) -> Path:
    """Write ``rows`` (dicts, already in order) with ``columns`` to ``path`` atomically.

    CSV: a header line, then one line per row, floats written so that they read back exactly
    (``repr``), booleans as ``true``/``false``, NaN as ``nan``. Parquet (``.parquet``): the same
    columns through pyarrow.
    """
    path = Path(path)
    check(path.suffix in RESULT_FORMATS, "--out", str(path), "a file name ending in " + " or ".join(RESULT_FORMATS))
    if path.suffix == ".csv":
        lines = [",".join(columns)] + [",".join(_cell(r.get(c, "")) for c in columns) for r in rows]
        return write_text(path, "\n".join(lines) + "\n")
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise SeasimError("--out", str(path), "a .csv file (writing Parquet needs pyarrow)") from None
    table = pa.Table.from_pylist([{c: r.get(c) for c in columns} for r in rows])
    with atomic_path(path) as tmp:
        pq.write_table(table, tmp)
    return path
