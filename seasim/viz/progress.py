"""A progress bar for long simulations (on a terminal or in a notebook, only after a couple of seconds).

:class:`ProgressBar` is an observer of :func:`seasim.runtime.simulate`: every ``period_s`` of
simulated time it advances a ``tqdm`` bar of the current simulation (a scenario that runs several
gets one bar each). It reads ``data.time`` only, so traces are bit-identical with and without it.
The bar is ``tqdm.auto``'s: a text bar on a terminal, a widget in a Jupyter notebook (a text bar
there without ipywidgets). :func:`progress_observers` gives it only when stderr is a terminal or
the code runs in a Jupyter kernel: logs and CI stay quiet.
"""

from __future__ import annotations

import sys

__all__ = ["ProgressBar", "progress_observers", "in_notebook", "SHOW_AFTER_S"]

SHOW_AFTER_S = 2.0
"""Wall-clock seconds a simulation runs before its bar appears (short runs show none)."""


class ProgressBar:
    """Observer drawing a bar of simulated seconds of each simulation; ``close()`` ends the last one.

    Parameters
    ----------
    label : str
        Text in front of the bar (the scenario name).
    period_s : float
        Simulated seconds between updates.
    stream : file, optional
        Where the bar goes (default ``sys.stderr``).
    """

    def __init__(self, label: str, period_s: float = 0.01, stream=None):
        self.label, self.period_s = label, float(period_s)
        self.stream = stream if stream is not None else sys.stderr
        self.loop = self.bar = None
        self.runs = 0
        self._t0 = 0.0

    def __call__(self, model, data, loop) -> None:
        if loop is not self.loop:
            from tqdm.auto import tqdm

            self.close()
            self.loop, self._t0 = loop, float(data.time)
            self.runs += 1
            total = loop.n_log / loop.rate_hz
            self.bar = tqdm(
                total=round(total, 3),
                unit="sim s",
                desc=f"{self.label} run {self.runs}",
                file=self.stream,
                delay=SHOW_AFTER_S,
                leave=False,
                bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.2f}/{total:.2f} s [{elapsed}<{remaining}]",
            )
        self.bar.n = round(float(data.time) - self._t0, 3)
        self.bar.refresh() if self.bar.n >= self.bar.total else self.bar.update(0)

    def close(self) -> None:
        """End the current bar (idempotent)."""
        if self.bar is not None:
            self.bar.close()
            self.bar = None


def in_notebook() -> bool:
    """Whether this runs in a Jupyter kernel (the test tqdm.auto makes; IPython is never imported here)."""
    ipython = sys.modules.get("IPython")
    shell = ipython.get_ipython() if ipython is not None else None
    return shell is not None and "IPKernelApp" in getattr(shell, "config", {})


def progress_observers(label: str, stream=None) -> list:
    """``[ProgressBar(label)]`` when ``stream`` (default stderr) is a terminal, or, with no ``stream``
    given, in a Jupyter notebook (its stderr is no terminal); else ``[]``."""
    if stream is None and in_notebook():
        return [ProgressBar(label)]
    stream = stream if stream is not None else sys.stderr
    isatty = getattr(stream, "isatty", None)
    return [ProgressBar(label, stream=stream)] if isatty is not None and isatty() else []
