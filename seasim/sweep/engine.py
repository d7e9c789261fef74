"""A deterministic parallel map: in-process, a local process pool, or Dask distributed.

:func:`run_many` is the one engine every study of many simulations uses (``seasim sweep``,
the Monte Carlo of ``seasim reproduce``). Results come back in task order and do not depend
on how they were computed: each task carries everything it needs, its random seed included,
and no random state is shared between tasks.

MuJoCo's control callback is process-global, so a process runs one simulation at a time:
pool workers are single-threaded processes, a ``LocalCluster`` is started with one thread per
worker, and on any other Dask cluster the tasks of one worker process take turns (a lock), so
a cluster whose workers have several threads is still correct; give it one thread per worker
(``dask worker --nthreads 1``, dask-jobqueue's ``processes=cores``) to use every core.

Dask exchanges pickled tasks and results, and unpickling runs code: connect only to a scheduler
and workers you trust (your own machines or allocation, ideally over ``tls://``).
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import sys
import threading
from typing import Any, Callable, Iterable

from ..errors import SeasimError, check

__all__ = ["run_many", "default_workers", "LOCAL"]

LOCAL = "local"
"""``dask=LOCAL`` starts a ``distributed.LocalCluster`` on this machine for the call."""

_TASK_LOCK = threading.Lock()


def default_workers() -> int:
    """Worker processes used when none is asked for: the CPUs this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def _worker_exit(signum, frame):
    raise SystemExit(128 + signum)


def _worker_init() -> None:
    """Pool worker start: SIGTERM ends the worker (the parent's CLI turns it into an interrupt, and
    ``Pool.terminate`` sends it to stop the workers) and Ctrl-C is left to the parent (a terminal
    sends SIGINT to the whole process group): no worker prints a traceback.

    SIGTERM raises ``SystemExit`` rather than killing outright: a worker killed while it waits for
    its next task dies holding the task queue's lock, and the parent's ``Pool.terminate`` then waits
    for that lock forever (2 hangs in 12 SIGTERMs to a loaded 2-worker sweep); unwinding releases it.
    """
    signal.signal(signal.SIGTERM, _worker_exit)
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _indexed(args):
    """Pool worker: ``(i, func, task) -> (i, func(task))``."""
    i, func, task = args
    return i, func(task)


def _locked(func, task):
    """Dask worker: one simulation at a time per process (the control callback is global)."""
    with _TASK_LOCK:
        return func(task)


def _progress(total: int, progress: bool, desc: str):
    from tqdm import tqdm

    return tqdm(
        total=total,
        desc=desc or None,
        disable=not progress,
        file=sys.stderr,
        unit="run",
        dynamic_ncols=True,
        leave=False,
    )


def _pool_context():
    """``fork`` on Linux (workers inherit the imported modules and what the parent computed: no
    start-up import), else ``spawn`` (macOS's system libraries are not fork-safe)."""
    fork = sys.platform.startswith("linux") and "fork" in multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("fork" if fork else "spawn")


def run_many(
    func: Callable[[Any], Any],
    tasks: Iterable,
    workers: int | None = None,
    dask=None,
    progress: bool = True,
    desc: str = "",
    *,
    on_result: Callable[[int, Any], None] | None = None,
) -> list:
    """``[func(t) for t in tasks]``, computed in parallel, in task order.

    Parameters
    ----------
    func : callable
        A picklable (top-level) function of one argument.
    tasks : iterable
        Picklable arguments, one per call. Each task must carry its own random seed: the
        results are then identical whatever ``workers`` or ``dask`` is.
    workers : int, optional
        Processes to use; default :func:`default_workers`. ``1`` runs in this process, one task
        after the other (no pool). With ``dask``, the number of workers of a ``LocalCluster``
        (ignored for a running cluster).
    dask : str or distributed.Client, optional
        Run on Dask distributed instead of a local pool: ``"local"`` starts a ``LocalCluster``
        for this call, any other string is a scheduler address (``"tcp://host:8786"``), or pass
        a ``distributed.Client``. Needs the ``cluster`` extra (``pip install "seasim[cluster]"``).
    progress : bool
        Show a progress bar on standard error.
    desc : str
        Label of the progress bar.
    on_result : callable, optional
        Called in this process as ``on_result(i, result)`` as soon as task ``i`` finishes (in
        completion order), e.g. to save rows durably while the rest still runs.

    Returns
    -------
    list
        ``func(task)`` for each task, in the order of ``tasks``.

    Raises
    ------
    SeasimError
        For a bad ``workers`` or ``dask`` value. An exception raised by ``func`` is re-raised
        here (the remaining tasks are cancelled).
    """
    tasks = list(tasks)
    if workers is not None:
        check(
            isinstance(workers, int) and not isinstance(workers, bool) and workers >= 1,
            "workers",
            workers,
            "an integer >= 1",
        )
    if not tasks:
        return []
    if dask is not None:
        return _run_dask(func, tasks, dask, workers, progress, desc, on_result)
    workers = default_workers() if workers is None else workers
    workers = max(1, min(workers, len(tasks)))
    results: list = [None] * len(tasks)
    if workers == 1:
        with _progress(len(tasks), progress, desc) as bar:
            for i, task in enumerate(tasks):
                results[i] = func(task)
                if on_result is not None:
                    on_result(i, results[i])
                bar.update(1)
        return results
    pool = _pool_context().Pool(workers, initializer=_worker_init)  # before the progress bar starts its thread
    try:
        with _progress(len(tasks), progress, desc) as bar:
            for i, result in pool.imap_unordered(_indexed, [(i, func, t) for i, t in enumerate(tasks)]):
                results[i] = result
                if on_result is not None:
                    on_result(i, result)
                bar.update(1)
        pool.close()
    except BaseException:
        _terminate(pool)
        raise
    finally:
        pool.join()
    return results


def _terminate(pool, grace_s: float = 5.0) -> None:
    """``pool.terminate()``, with SIGKILL for a worker still alive ``grace_s`` s after its SIGTERM.

    A worker unwinds on SIGTERM (:func:`_worker_init`), but only once it runs Python again: one
    blocked inside C code (a lock inherited through ``fork``, a long library call) would keep
    ``terminate``'s join waiting forever. The pool's workers are its private ``_pool`` list.
    """
    done = threading.Event()

    def watchdog():
        if not done.wait(grace_s):
            for proc in list(getattr(pool, "_pool", ())):
                if proc.exitcode is None:
                    proc.kill()

    guard = threading.Thread(target=watchdog, name="seasim-pool-watchdog", daemon=True)
    guard.start()
    try:
        pool.terminate()
    finally:
        done.set()
        guard.join()


def _run_dask(func, tasks, dask, workers, progress, desc, on_result) -> list:
    try:
        from distributed import Client, LocalCluster, as_completed
    except ImportError:
        raise SeasimError(
            "dask", dask, 'a Dask scheduler once dask.distributed is installed (pip install "seasim[cluster]")'
        ) from None
    cluster = None
    if isinstance(dask, Client):
        client, own = dask, False
    else:
        check(
            isinstance(dask, str) and dask != "",
            "dask",
            dask,
            f"{LOCAL!r} (a LocalCluster on this machine) or a scheduler address such as tcp://host:8786",
        )
        if dask == LOCAL:
            import logging

            cluster = LocalCluster(
                n_workers=workers or default_workers(),
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
                silence_logs=logging.ERROR,
            )
            client = Client(cluster)
        else:
            try:
                client = Client(dask, timeout="10s")
            except (OSError, TimeoutError) as exc:
                raise SeasimError("dask", dask, f"the address of a running Dask scheduler ({exc})") from None
        own = True
    results: list = [None] * len(tasks)
    try:
        futures = client.map(_locked, [func] * len(tasks), tasks, pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        with _progress(len(tasks), progress, desc) as bar:
            try:
                for future in as_completed(futures):
                    i = index[future.key]
                    results[i] = future.result()
                    if on_result is not None:
                        on_result(i, results[i])
                    bar.update(1)
            except BaseException:
                client.cancel(futures)
                raise
    finally:
        if own:
            client.close()
        if cluster is not None:
            cluster.close()
    return results
