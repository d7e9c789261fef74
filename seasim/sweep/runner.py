"""Run a sweep file: rows -> :func:`~seasim.sweep.engine.run_many` -> journal -> results file."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from ..atomic import check_target
from ..errors import SeasimError, check
from ..runtime.mjlog import log_into
from .engine import run_many
from .spec import SweepSpec
from .store import RESULT_FORMATS, RowStore, journal_path, write_results
from .studies import get_study, run_row

__all__ = ["SweepResult", "run_sweep", "result_columns"]


@dataclass
class SweepResult:
    """What :func:`run_sweep` did."""

    path: Path
    """The results file (written only when ``complete``)."""
    journal: Path
    """The journal of finished rows."""
    n_rows: int
    """Rows of the sweep."""
    n_done: int
    """Rows finished (this run and earlier ones)."""
    n_run: int
    """Rows run by this call."""
    rows: list
    """The finished rows, in index order."""

    @property
    def complete(self) -> bool:
        return self.n_done == self.n_rows


def result_columns(spec: SweepSpec) -> list[str]:
    """Columns of the results file: row index, grid point, sample, parameters, metrics, status."""
    return ["index", "grid", "sample", *spec.parameter_names, *spec.metrics, "status"]


def run_sweep(
    spec: SweepSpec,
    out: os.PathLike,
    workers: int | None = None,
    dask=None,
    progress: bool = True,
    fresh: bool = False,
    limit: int | None = None,
) -> SweepResult:
    """Run the rows of ``spec`` that are not finished yet and write the results file ``out``.

    Parameters
    ----------
    spec : SweepSpec
    out : path
        Results file, ``.csv`` or ``.parquet``; its journal is ``<out>.rows.jsonl``.
    workers, dask, progress
        As for :func:`~seasim.sweep.engine.run_many`.
    fresh : bool
        Forget finished rows (delete the journal) and start over.
    limit : int, optional
        Run at most this many of the missing rows now (the rest on a later call).

    Returns
    -------
    SweepResult
        The results file exists (and holds every row) when ``result.complete``.
    """
    out = Path(out)
    check(out.suffix in RESULT_FORMATS, "--out", str(out), "a file name ending in " + " or ".join(RESULT_FORMATS))
    if limit is not None:
        check(isinstance(limit, int) and limit >= 0, "--limit", limit, "an integer >= 0")
    check_target(out, "--out")  # a directory, symlink or device: refused before any row runs
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SeasimError("--out", str(out), f"a path whose folder exists or can be made ({exc.strerror})") from None
    check(out.parent.is_dir(), "--out", str(out), f"a path in a folder ({out.parent} is not one)")
    check(os.access(out.parent, os.W_OK | os.X_OK), "--out", str(out), "a path in a writable folder")
    rows = spec.rows()
    study = get_study(spec.scenario)
    if study.prepare is not None:
        study.prepare(spec.options)
    with RowStore(journal_path(out), spec.fingerprint, fresh=fresh, n_rows=len(rows)) as store, log_into(out.parent):
        if fresh and out.exists():
            out.unlink()
        todo = [r for r in rows if r["index"] not in store.rows]
        if limit is not None:
            todo = todo[:limit]
        params = spec.parameter_names
        tasks = [(spec.scenario, {p: r[p] for p in params}, spec.options, spec.metrics) for r in todo]

        def save(j: int, result: dict) -> None:
            store.append({**todo[j], **result})

        run_many(
            run_row, tasks, workers=workers, dask=dask, progress=progress, desc=f"sweep {spec.scenario}", on_result=save
        )
        done = [store.rows[r["index"]] for r in rows if r["index"] in store.rows]
    result = SweepResult(out, journal_path(out), len(rows), len(done), len(todo), done)
    if result.complete:
        write_results(out, done, result_columns(spec))
    return result
