"""Progress bars: tqdm.auto's, on a terminal or in a Jupyter kernel, never in logs."""

import io
import sys
import types

from seasim.viz import progress


class _Shell:
    config = {"IPKernelApp": {}}


def test_a_notebook_gets_a_bar_and_a_log_gets_none(monkeypatch):
    monkeypatch.setattr(sys, "stderr", io.StringIO())
    assert not progress.in_notebook() and progress.progress_observers("x") == []
    fake = types.ModuleType("IPython")
    fake.get_ipython = lambda: _Shell()  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "IPython", fake)
    assert progress.in_notebook()
    [bar] = progress.progress_observers("x")
    assert isinstance(bar, progress.ProgressBar)
    assert progress.progress_observers("x", io.StringIO()) == []  # an explicit stream is taken at its word
    fake.get_ipython = lambda: None  # type: ignore[attr-defined]  # IPython imported, no kernel: a terminal IPython
    assert not progress.in_notebook()


def test_the_bar_is_tqdm_auto(monkeypatch):
    import tqdm.auto

    made = []

    class _Bar(tqdm.auto.tqdm):
        def __init__(self, *a, **k):
            made.append(k["desc"])
            super().__init__(*a, **k)

    monkeypatch.setattr(tqdm.auto, "tqdm", _Bar)
    loop = types.SimpleNamespace(n_log=100, rate_hz=1000.0)
    bar = progress.ProgressBar("demo", stream=io.StringIO())
    bar(None, types.SimpleNamespace(time=0.05), loop)
    bar.close()
    assert made == ["demo run 1"]
