"""Outputs are atomic, traces round-trip, an interrupted run keeps its partial trace."""

import mujoco
import numpy as np
import pytest

from seasim import SeasimError
from seasim.atomic import atomic_path, write_text
from seasim.controllers.pid import PIDController
from seasim.rig.model import load_rig
from seasim.runtime import simulate
from seasim.trace import Trace, load_trace


def test_atomic_write_keeps_the_old_file_on_failure(tmp_path):
    target = tmp_path / "metrics.json"
    write_text(target, "old")
    with pytest.raises(RuntimeError):
        with atomic_path(target) as tmp:
            tmp.write_text("half-writ")
            raise RuntimeError("crash while writing")
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["metrics.json"]


@pytest.mark.parametrize("suffix", [".npz", ".csv"])
def test_trace_round_trip(tmp_path, suffix):
    tr = Trace(
        {"t_s": np.arange(5) * 0.1, "sea/F_l_N": np.array([0, 1.5, 2.25, 1e-17, -3.0])},
        {"scenario": "x", "complete": False, "stop_reason": "interrupted"},
    )
    back = load_trace(tr.save(tmp_path / f"run{suffix}"))
    assert back.meta == tr.meta and not back.complete
    for k in tr.columns:
        assert back[k].tobytes() == tr[k].tobytes()


def test_bad_trace_name_and_column(tmp_path):
    tr = Trace({"t_s": np.zeros(2)})
    with pytest.raises(SeasimError, match="trace file"):
        tr.save(tmp_path / "x.hdf5")
    with pytest.raises(SeasimError, match="trace column"):
        tr["F_l"]


def test_ctrl_c_keeps_the_partial_trace():
    m = load_rig()

    class Interrupt:
        period_s = 0.05

        def __init__(self):
            self.calls = 0

        def __call__(self, model, data, loop):
            self.calls += 1
            if self.calls == 4:
                raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt) as info:
        simulate(m, PIDController(1, 5e-4, 2600.0), 1.0, 2000.0, {"F_ref": np.ones(2000)}, observers=[Interrupt()])
    tr = info.value.trace
    assert not tr.complete and tr.meta["stop_reason"] == "interrupted"
    assert len(tr) == 300  # 0.15 s at 2 kHz: the observer fired at 0, 0.05, 0.10, 0.15 s
    assert mujoco.get_mjcb_control() is None


def _trace(n=50_000, channels=7):
    t = np.arange(n) * 1e-3
    cols = {"t_s": t} | {f"sea/ch{i}_N": np.sin(t + i) for i in range(channels)}
    return Trace(cols, {"scenario": "demo", "rate_hz": 1000.0})


def test_trace_repr_is_short():
    r = repr(_trace())
    assert r.startswith("<Trace 50000 samples") and "7 channels" in r
    assert "sea/ch0_N" in r and "(+3)" in r and "scenario" in r and "rate_hz" in r
    assert len(r) < 300 and "[0." not in r and "array" not in r
    assert "incomplete" in repr(Trace({"t_s": np.zeros(0)}, {"complete": False, "stop_reason": "ctrl-c"}))


def test_trace_to_pandas(monkeypatch):
    pd = pytest.importorskip("pandas")
    tr = _trace(n=10, channels=2)
    df = tr.to_pandas()
    assert isinstance(df, pd.DataFrame) and df.index.name == "t_s"
    assert list(df.columns) == ["sea/ch0_N", "sea/ch1_N"]
    np.testing.assert_array_equal(df.index.to_numpy(), tr.t)
    np.testing.assert_array_equal(df["sea/ch1_N"].to_numpy(), tr["sea/ch1_N"])
    assert df.attrs["scenario"] == "demo"
    monkeypatch.setitem(__import__("sys").modules, "pandas", None)
    with pytest.raises(ImportError, match="pip install pandas"):
        tr.to_pandas()
