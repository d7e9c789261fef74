"""Outputs that travel: plain CSV traces (pandas reads them as they are; metadata in a sidecar JSON),
Parquet when pyarrow is there, --figure-format, headline metrics, progress bars only on a terminal."""

import io
import json

import numpy as np
import pytest

from seasim import scenarios
from seasim.scenarios.pid_step import PidStepOptions
from seasim.scenarios.step_uncertainty import StepUncertaintyOptions
from seasim.trace import Trace, load_trace, meta_path, parquet_available
from seasim.viz import progress

pd = pytest.importorskip("pandas")


def test_csv_traces_are_plain_for_pandas(tmp_path):
    res = scenarios.run("pid_step", PidStepOptions(duration=0.2, trace_format="csv"), out=tmp_path)
    path = tmp_path / "pid_step.csv"
    assert not path.read_text().startswith("#")
    frame = pd.read_csv(path)
    assert all(np.issubdtype(t, np.number) for t in frame.dtypes) and len(frame) == len(res.traces["pid_step"])
    np.testing.assert_array_equal(frame["sea/F_l_N"].to_numpy(), res.traces["pid_step"]["sea/F_l_N"])
    meta = json.loads(meta_path(path).read_text())
    assert meta["scenario"] == "pid_step" and meta["complete"] is True
    back = load_trace(path)
    assert back.meta == meta and set(back.columns) == set(frame.columns)


def test_every_csv_table_is_plain_for_pandas(tmp_path):
    res = scenarios.run(
        "step_uncertainty", StepUncertaintyOptions(samples=2, duration=0.2, trace_format="csv"), out=tmp_path
    )
    for path in tmp_path.glob("*.csv"):
        frame = pd.read_csv(path)
        assert len(frame) > 0 and not any(str(c).startswith("#") for c in frame.columns), path.name
    assert res.tables or res.traces


def test_old_csv_with_a_comment_line_still_loads(tmp_path):
    path = tmp_path / "old.csv"
    path.write_text('# {"scenario": "x"}\nt_s,sea/F_l_N\n0,1\n0.5,2\n')
    tr = load_trace(path)
    assert tr.meta["scenario"] == "x" and list(tr["sea/F_l_N"]) == [1.0, 2.0]


@pytest.mark.skipif(not parquet_available(), reason="pyarrow not installed (Parquet is optional)")
def test_parquet_trace_round_trip(tmp_path):
    tr = Trace({"t_s": np.arange(5) * 0.1, "sea/F_l_N": np.arange(5.0) ** 2}, {"scenario": "x"})
    path = tr.save(tmp_path / "t.parquet")
    back = load_trace(path)
    assert back.meta == tr.meta and np.array_equal(back["sea/F_l_N"], tr["sea/F_l_N"])
    assert list(pd.read_parquet(path).columns) == ["t_s", "sea/F_l_N"]
    scenarios.run("pid_step", PidStepOptions(duration=0.1, trace_format="parquet"), out=tmp_path / "run")
    assert len(pd.read_parquet(tmp_path / "run" / "pid_step.parquet")) == 200


@pytest.mark.parametrize("fmt,magic", [("pdf", b"%PDF"), ("svg", b"<?xml"), ("png", b"\x89PNG")])
def test_figure_format(tmp_path, fmt, magic):
    res = scenarios.run("pid_step", PidStepOptions(duration=0.1, figure_format=fmt), out=tmp_path)
    assert [p.suffix for p in res.figures] == [f".{fmt}"]
    assert res.figures[0].read_bytes()[: len(magic)] == magic


def test_headline_prints_nested_metrics():
    lines = scenarios.headline({"a": 1.5, "hinf": {"peak_error_N": 0.25, "curve": [1, 2]}, "x": [1]})
    assert lines == ["a: 1.5", "hinf.peak_error_N: 0.25"]
    assert scenarios.headline({f"k{i}": i for i in range(40)}, limit=5)[-1] == "... 35 more in metrics.json"


def test_headline_shows_the_chosen_metrics_in_their_order():
    m = {
        "weights": "paper",
        "hinf": {"rise_time_s": 0.03, "overshoot_pct": 1.0},
        "pid": {"rise_time_s": 0.01, "overshoot_pct": 19.0},
        "curve": [1, 2],
    }
    assert scenarios.headline(m, ("*.overshoot_pct", "hinf.rise_time_s", "nothing.*")) == [
        "hinf.overshoot_pct: 1",
        "pid.overshoot_pct: 19",
        "hinf.rise_time_s: 0.03",
        "... 2 more in metrics.json",
    ]


@pytest.mark.parametrize("name", list(scenarios.SCENARIOS))
def test_every_scenario_chooses_its_headline(name):
    keys = scenarios.get(name).headline
    assert keys and len(keys) == len(set(keys)) and len(keys) <= scenarios.HEADLINE_LINES


SHORT_RIG = {
    "pid_step": ["--duration", "0.1"],
    "step_uncertainty": ["--duration", "0.1", "--samples", "2", "--workers", "1"],
    "closed_loop_bode": ["--frequencies", "15", "--settle", "0.2"],
    "force_disturbance": ["--duration", "3"],
    "impedance_trapezoid": ["--duration", "1"],
    "impedance_zero_ref": ["--duration", "1"],
}


@pytest.mark.parametrize("name", list(SHORT_RIG))
def test_the_headline_a_rig_scenario_prints_is_in_its_metrics(name, tmp_path, capsys):
    """The exo scenarios check theirs where they run (tests/scenarios/test_exo_scenarios.py, tests/exo/walking/test_exo_walk_run.py)."""
    assert scenarios.run_cli(name, ["--out", str(tmp_path), *SHORT_RIG[name]]) == 0
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert scenarios.headline_misses(name, metrics) == []
    printed = capsys.readouterr().out.splitlines()[1:]
    expected = scenarios.headline(metrics, scenarios.get(name).headline)
    assert printed[: len(expected)] == ["  " + line for line in expected]


class _Tty(io.StringIO):
    def isatty(self):
        return True


def test_progress_bar_only_on_a_terminal_and_leaves_the_trace_alone(tmp_path, monkeypatch):
    assert progress.progress_observers("x", io.StringIO()) == []
    monkeypatch.setattr(progress, "SHOW_AFTER_S", 0.0)
    stream = _Tty()
    [bar] = progress.progress_observers("pid_step", stream)
    plain = scenarios.pid_step.run(PidStepOptions(duration=0.2), tmp_path / "a").traces["pid_step"]
    shown = scenarios.pid_step.run(PidStepOptions(duration=0.2), tmp_path / "b", [bar]).traces["pid_step"]
    bar.close()
    assert "pid_step run 1" in stream.getvalue() and "100%" in stream.getvalue()
    np.testing.assert_array_equal(plain["sea/F_l_N"], shown["sea/F_l_N"])


def test_unstable_lti_prediction_is_said_not_overflowed():
    import warnings

    from seasim.design.laws import impedance_law
    from seasim.rig.impedance_run import impedance_metrics, run_impedance

    law = impedance_law("pid", "paper", 2000.0)  # its sampled LTI loop has spectral radius 1.05
    n = 2000
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no overflow warning may reach the user
        tr = run_impedance(law, np.zeros(n), 50.0 * np.ones(n))
        m = impedance_metrics(tr)
    assert "unstable" in tr.meta["lti_prediction"] and np.isnan(m["agreement_pct"])
    stable = run_impedance(impedance_law("hinf", "paper", 2000.0), np.zeros(200), np.ones(200))
    assert "lti_prediction" not in stable.meta and np.all(np.isfinite(stable["sea/x_l_lti_m"]))


def test_rerun_rate_decimates_the_signals(tmp_path):
    from seasim.viz.rerun_log import decimation, verify_recording

    assert decimation(np.arange(100) * 1e-4, 250.0) == slice(None, None, 40)
    sizes = {}
    for rate in (250.0, 100000.0):
        path = tmp_path / f"r{int(rate)}.rrd"
        scenarios.run(
            "pid_step",
            PidStepOptions(duration=0.5, rerun_save=path, rerun_rate=rate, fps=5),
            out=tmp_path / str(int(rate)),
        )
        verify_recording(path)
        sizes[rate] = path.stat().st_size
    assert sizes[250.0] < 0.5 * sizes[100000.0], sizes


def test_exo_gait_rerun_has_cuff_force_arrows(tmp_path):
    from shared import rrd_entities as _entities

    from seasim.scenarios.exo_gait import ExoGaitOptions
    from seasim.viz.rerun_log import verify_recording

    path = tmp_path / "g.rrd"
    scenarios.run("exo_gait", ExoGaitOptions(cycles=0.1, rtf_s=0.0, rerun_save=path, fps=10), out=tmp_path / "o")
    verify_recording(path)
    paths = _entities(path)
    assert {f"/world/cuff_force/{c}_{s}" for c in ("thigh", "shank", "foot") for s in "lr"} <= set(paths)
    assert {f"/world/grf/foot_{s}" for s in "lr"} <= set(paths), sorted(p for p in paths if "grf" in p)
    # their magnitudes as time series in newtons (the "Cuff forces [N]" and "Ground reaction forces [N]" panels)
    assert {f"/world/cuff_force/thigh_{s}/magnitude" for s in "lr"} | {"/world/grf/foot_l/magnitude"} <= set(paths)


def test_ground_arrows_carry_the_weight_of_a_resting_foot():
    import mujoco

    from seasim.scenarios.exo_arrows import GroundArrowRecorder

    m = mujoco.MjModel.from_xml_string("""<mujoco><worldbody><geom name="floor" type="plane" size="0 0 1"/>
      <body name="foot_x" pos="0.3 0 0.05"><freejoint/><geom type="box" size="0.1 0.05 0.05" mass="2"/></body>
      <body name="hand" pos="0 1 1"><freejoint/><geom type="sphere" size="0.05" mass="1"/></body>
      </worldbody></mujoco>""")
    d = mujoco.MjData(m)
    rec = GroundArrowRecorder(m)
    for _ in range(400):
        mujoco.mj_step(m, d)
    rec(m, d, object())
    ((origins, forces),) = rec.arrows().values()
    assert list(rec.arrows()) == ["/world/grf/foot_x"]
    assert np.allclose(forces[-1], [0, 0, 2 * 9.81], atol=0.05)  # the floor carries the foot's weight
    assert abs(origins[-1][0] - 0.3) < 1e-3 and abs(origins[-1][2]) < 1e-3
    assert rec.peak_N() == pytest.approx(2 * 9.81, abs=0.05)


def test_magnified_deflection_and_force_arrow_make_the_bench_move(tmp_path):
    iio = pytest.importorskip("imageio.v3")
    change, traces = {}, {}
    for magnify, arrows in ((1.0, False), (300.0, True)):
        path = tmp_path / f"m{int(magnify)}.mp4"
        res = scenarios.run(
            "pid_step",
            PidStepOptions(duration=0.3, video=path, size="320x240", fps=10, magnify=magnify, force_arrows=arrows),
            out=tmp_path / str(magnify),
        )
        frames = iio.imread(path)
        change[magnify] = np.abs(frames[-1].astype(int) - frames[0]).mean()
        traces[magnify] = res.traces["pid_step"]["sea/F_l_N"]
    assert change[300.0] > 5 * change[1.0], change  # 0.13 mm of spring deflection, drawn 300 x
    np.testing.assert_array_equal(traces[1.0], traces[300.0])  # drawing never touches the simulation


def test_rerun_recording_has_a_floor(tmp_path):
    from shared import rrd_entities as _entities

    path = tmp_path / "f.rrd"
    scenarios.run("pid_step", PidStepOptions(duration=0.05, rerun_save=path, fps=10), out=tmp_path / "o")
    assert "/world/floor" in _entities(path)
