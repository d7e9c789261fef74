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

from ..atomic import atomic_path, check_target, write_text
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

    def __init__(self, path: os.PathLike, fingerprint: str, fresh: bool = False, n_rows: int | None = None):
        self.path = check_target(path, "journal")
        self.fingerprint = fingerprint
        self.n_rows = n_rows
        self.rows: dict[int, dict] = {}
        self._file = None
        try:
            self._file = open(self.path, "a+b")
        except OSError as exc:
            raise SeasimError(
                "--out", str(self.path), f"a folder where the journal can be written ({exc.strerror})"
            ) from None
        try:
            self._lock()
            if fresh:
                self._file.truncate(0)
            self._file.seek(0)
            data = self._file.read()
            if not self._load(data):
                self._file.truncate(0)
                header = {"seasim_sweep_journal": JOURNAL_VERSION, "fingerprint": fingerprint}
                self._file.write((json.dumps(header) + "\n").encode())
                self._file.flush()
                os.fsync(self._file.fileno())
        except BaseException:
            self._file.close()
            raise
        self._synced = time.monotonic()

    def _lock(self) -> None:
        """Hold an exclusive lock on the journal while the sweep runs: a second sweep on it is refused."""
        try:
            import fcntl
        except ImportError:  # pragma: no cover - not POSIX
            return
        try:
            fcntl.flock(self._file.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise SeasimError(
                "--out",
                str(self.path),
                "a results file no other running sweep writes (another "
                "seasim sweep holds this journal: wait for it or pick another --out)",
            ) from None

    def _bad(self, n: int, why: str) -> SeasimError:
        return SeasimError(
            "journal",
            str(self.path),
            f"a seasim sweep journal: line {n + 1} {why} (delete the journal or rerun with --fresh)",
        )

    def _load(self, data: bytes) -> bool:
        """Read the finished rows; False if the journal is empty (or only a torn header)."""
        lines = data.split(b"\n")
        if len(lines) < 2:  # nothing, or a header cut by a kill
            return False
        good = 0
        for n, line in enumerate(lines[:-1]):  # the part after the last newline is torn
            try:
                obj = json.loads(line)
            except (ValueError, RecursionError):
                raise self._bad(n, "is not JSON") from None
            if n == 0:
                if not isinstance(obj, dict) or obj.get("seasim_sweep_journal") != JOURNAL_VERSION:
                    raise SeasimError("journal", str(self.path), "a seasim sweep journal (delete it or use --fresh)")
                if obj.get("fingerprint") != self.fingerprint:
                    raise SeasimError(
                        "sweep file",
                        str(self.path),
                        "the same spec as the one that started this journal: the spec changed, "
                        "so rerun with --fresh (or another --out) to start over",
                    )
            else:
                index = obj.get("index") if isinstance(obj, dict) else None
                if not (
                    isinstance(index, int)
                    and not isinstance(index, bool)
                    and index >= 0
                    and (self.n_rows is None or index < self.n_rows)
                    and isinstance(obj.get("status"), str)
                ):
                    raise self._bad(n, "is not a row of this sweep (an object with index and status)")
                self.rows[index] = obj
            good += len(line) + 1
        if good < len(data):
            self._file.truncate(good)  # drop the torn tail before appending
        return True

    def append(self, row: dict) -> None:
        """Record a finished row durably (flushed now; fsync at most every 2 s and at close)."""
        line = json.dumps(row, allow_nan=True)
        try:
            self._file.write((line + "\n").encode())
            self._file.flush()
            now = time.monotonic()
            if now - self._synced > _FSYNC_EVERY_S:
                os.fsync(self._file.fileno())
                self._synced = now
        except OSError as exc:  # full disk, file too large: the rows before are kept
            raise SeasimError(
                "journal",
                str(self.path),
                f"a journal on a disk with room for the rows "
                f"({exc.strerror}; the rows written so far are kept: rerun to resume)",
            ) from None
        self.rows[int(row["index"])] = json.loads(line)  # exactly what a resumed sweep reads back

    def close(self) -> None:
        if self._file is not None and not self._file.closed:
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
        return "nan" if math.isnan(value) else repr(value)  # repr round-trips exactly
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
