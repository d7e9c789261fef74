"""The exo scenarios in shortened form (one gait cycle, ~2-3 s simulated): outputs and metrics in range."""

from __future__ import annotations

import pytest

from seasim.errors import SeasimError
from seasim.scenarios import headline_misses, parse_options, run_scenario


def _run(name, tmp_path, *args):
    options = parse_options(name, ["--out", str(tmp_path / name), *args])
    return run_scenario(name, options), tmp_path / name


def test_exo_gait_one_cycle(tmp_path, monkeypatch):
    # the ideal actuator (no motor drive: no current limit), as the paper's model; with the drive the
    # paper's SEA is current- and speed-limited far more (tests/drive/test_drive.py, docs/drive.md)
    import seasim.scenarios.exo_gait_figures as figures

    seen, save = [], figures.save_figure

    def record(fig, path, **kw):
        axes = [a for a in fig.axes if a.get_lines() or a.patches]
        seen.append(
            (
                fig._suptitle.get_text() if fig._suptitle else axes[0].get_title(),
                [a.get_xlabel() for a in axes],
                [a.get_legend() for a in axes],
            )
        )
        return save(fig, path, **kw)

    monkeypatch.setattr(figures, "save_figure", record)
    res, out = _run("exo_gait", tmp_path, "--cycles", "1", "--rtf-s", "0.2", "--no-drive")
    m = res.metrics
    # every metric the CLI prints first is there, but the drive's (--no-drive)
    assert headline_misses("exo_gait", m) == ["peak_current_A", "rms_current_A", "winding_temp_rise_K", "copper_loss_J"]
    assert (out / "exo_gait.npz").is_file() and (out / "metrics.json").is_file()
    assert len(res.figures) == 4 and all(p.is_file() for p in res.figures)
    titles = [t for t, _, _ in seen]
    assert [t.split(":")[0] for t in titles] == [f"exo_gait, figure {i}" for i in (1, 2, 3, 4)]
    assert len(set(titles)) == 4
    for _, xlabels, _ in seen[:3]:  # joints, SEA forces, cuffs: against % of the gait cycle
        assert {x for x in xlabels if x} == {"gait cycle [%]"}
    assert all(leg is None for _, _, legs in seen[:3] for leg in legs)  # legends below the axes, not on data
    assert m["mujoco_warnings"] == [] and m["floor_contacts_at_end"] == 0
    assert m["inner_loop"] == "H-inf (tuned) + anti-windup"  # the default inner loop, at 10 kHz
    for name, e in m["rms_error_deg"].items():
        assert 0.05 < e < (12.0 if name.startswith("hip") else 6.0 if name.startswith("knee") else 2.0), (name, e)
    for j in m["joints"].values():
        assert j["peak_F_l_N"] <= 2600.0 * 1.05
        assert j["spring_deflection_pct_of_travel"] < 100.0
        assert 0.0 <= j["saturation_pct"] < 60.0
    assert 1.0 < m["peak_cuff_force_N_max"] < 300.0
    e = m["energy"]["total"]
    assert e["motor_positive_work_J"] > 0 and e["motor_dissipation_J"] > 0
    assert m["energy_residual_pct"] < 2.0  # the balance closes
    assert m["real_time_factor_with_controllers"] > 0 and m["real_time_factor_without_controllers"] > 0
    # end stops: the knees reach their 0 deg extension stop in swing (measured here 20.6 / 19.3 N m, 2.8 / 4.9 %
    # of the time; tests/exo/test_exo_joint_limits.py checks the recorder on a known stop torque)
    for side in "lr":
        assert m["joint_limit_end"][f"knee_{side}"] == "lower"
        assert 5.0 < m["joint_limit_peak_torque_Nm"][f"knee_{side}"] < 80.0
        assert 0.5 < m["joint_limit_time_pct"][f"knee_{side}"] < 20.0
    assert set(m["slide_limit_peak_force_N"]) == {
        f"{j}_{side}_{s}" for j in ("hip", "knee", "ankle") for side in "lr" for s in ("nut", "spring")
    }
    # the run without controllers replays the first 0.2 s through the same simulate: the same motion
    assert m["replay_max_force_deviation_N"] == 0.0 and m["replay_s"] == pytest.approx(0.2)
    assert m["controller_cost_ratio"] > 0 and m["controller_cost_ratio_cpu"] > 0
    assert "first 0.2 s" in m["controller_cost_note"]  # the spans differ: said so


def test_exo_disturbance_matches_the_desired_impedance(tmp_path):
    res, _ = _run(
        "exo_disturbance",
        tmp_path,
        "--duration",
        "3",
        "--t-f",
        "2",
        "--sigma",
        "0.3",
        "--omega",
        "6",
        "--amplitude",
        "200",
        "--no-compare",
    )
    m = res.metrics
    assert headline_misses("exo_disturbance", m) == ["hinf_better_than_pid_vs_baseline.*"]  # --no-compare
    for ch in ("output", "input"):
        assert m[ch]["mujoco_warnings"] == [] and m[ch]["floor_contacts"] > 0  # standing on the floor
    for knee in ("knee_l", "knee_r"):
        out = m["output"][knee]  # the deviation from the undisturbed baseline run
        assert out["predicted_peak_deviation_deg"] > 0.2
        # the knee yields, but no more than the desired impedance predicts: the foot on the floor
        # closes the chain (hip and ankle impedance and the floor add stiffness), it can only stiffen
        assert 0.1 < out["ratio_measured_to_predicted"] < 1.2, out
        # at the nut the force loop rejects the disturbance: far less deviation than at the output
        assert m["input"][knee]["peak_deviation_deg"] < 0.5 * out["peak_deviation_deg"]


def test_exo_transparency_force_control_beats_unpowered(tmp_path):
    res, _ = _run("exo_transparency", tmp_path, "--cycles", "1")
    m = res.metrics
    assert headline_misses("exo_transparency", m) == []
    assert m["zero_force"]["mujoco_warnings"] == [] and m["unpowered"]["mujoco_warnings"] == []
    assert m["zero_force"]["cuff_rms_all_N"] > 1.0
    assert m["rms_ratio_unpowered_to_zero_force"] > 1.5


def test_exo_gait_hinf_impedance_controller_is_stable_but_soft(tmp_path):
    """The paper's H-infinity impedance controller per SEA (tuned, designed for a free 5.3 kg load).

    On the exo it stays stable (no divergence, no warnings, no chatter into saturation at the
    ankles, springs inside their travel) but renders its own Z (K_v = 60 N/mm, i.e. K_v r^2 =
    54-216 N m/rad at the joints) with the limb as load, so it tracks the gait far worse than
    the joint impedance over the force loop (hip/knee RMS > 10 deg against < 12 / 6 deg there).
    """
    res, _ = _run("exo_gait", tmp_path, "--cycles", "1", "--rtf-s", "0", "--outer", "impedance_hinf")
    m = res.metrics
    assert m["inner_loop"] == "H-inf impedance (tuned)" and m["mujoco_warnings"] == []
    for name, j in m["joints"].items():
        assert j["spring_deflection_pct_of_travel"] < 100.0 and j["peak_F_l_N"] <= 2600.0 * 1.05
        if name.startswith("ankle"):
            assert j["saturation_pct"] < 1.0 and m["rms_error_deg"][name] < 6.0
        else:
            assert 8.0 < m["rms_error_deg"][name] < 30.0, (name, m["rms_error_deg"][name])


def test_exo_bad_options_name_the_option(tmp_path):
    with pytest.raises(SeasimError, match="--stiffness"):
        _run("exo_disturbance", tmp_path, "--stiffness", "400,400")
    with pytest.raises(SeasimError, match="--period"):
        _run("exo_gait", tmp_path, "--period", "0.1")
