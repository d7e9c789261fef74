"""``seasim size``: the requirement by inverse dynamics, the margins, the verdicts on the presets, the CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest

from seasim.commands.size import size_report
from seasim.drive import GAIT_DRIVE, PAPER_DRIVE
from seasim.drive.motors import EPOS_70_10, MOTORS
from seasim.exo import load_exo
from seasim.exo.control.feedforward import gravity_torque
from seasim.exo.walking.model import BWSParams
from seasim.params import GAIT_SEA, PAPER_SEA
from seasim.sizing import DEFAULT_BWS, MARGINS, GaitCase, assess, joint_demand, load_description, sea_requirement

KEYS = (
    "required_peak_force_N",
    "required_peak_speed_m_s",
    "required_rms_force_N",
    "force_margin",
    "speed_margin",
    "thermal_margin",
)


AIR = 1.0
"""``--bws 1``: fully supported, exo_gait's air-stepping (the default until issue 26); the figures below are its."""


@pytest.fixture(scope="module")
def demand():
    return joint_demand(GaitCase(body_weight_support=AIR, rate_hz=500))


def test_inverse_dynamics_holds_gravity_and_the_moment_arm(demand):
    """Slowing the gait down (1.6 s -> 8 s) the torque tends to the static gravity torque (the inertial
    part falls with 1/T^2, the joints' damping with 1/T); F_l = tau / r and v_l = r qd."""
    m, exo = load_exo(person=True)
    err = []
    for T in (1.6, 8.0):
        d = joint_demand(GaitCase(body_weight_support=AIR, period_s=T, rate_hz=200))
        g = gravity_torque(m, exo, d.q[::20])
        err.append(np.abs(d.tau[::20] - g).max())
    assert err[1] < 0.2 * err[0] and err[1] < 0.3 * np.abs(g).max(), (err, np.abs(g).max())
    req = sea_requirement(demand, PAPER_SEA, PAPER_DRIVE)
    np.testing.assert_allclose(req["F_l"] * demand.r, demand.tau)
    np.testing.assert_allclose(req["v_l"], demand.r * demand.qd)


def test_body_weight_support_loads_the_stance_leg():
    full = joint_demand(GaitCase(body_weight_support=AIR, rate_hz=200))
    half = joint_demand(GaitCase(body_weight_support=0.5, rate_hz=200))
    knee = full.names.index("knee_l")
    assert np.abs(half.tau[:, knee]).max() > 1.5 * np.abs(full.tau[:, knee]).max()


def test_stance_shares_pass_the_load_smoothly_between_the_feet():
    from seasim.sizing.requirement import STANCE_FRACTION, stance_share

    s = np.linspace(0.0, 1.0, 4001, endpoint=False)
    left = np.array([stance_share(x) for x in s])
    right = np.array([stance_share((x + 0.5) % 1.0) for x in s])
    np.testing.assert_allclose(left + right, 1.0, atol=1e-12)
    ds = STANCE_FRACTION - 0.5  # each double support
    assert left[s >= STANCE_FRACTION].max() == 0.0 and left[(s > ds) & (s < 0.5)].min() == 1.0
    slope = np.pi / (2 * (STANCE_FRACTION - 0.5))  # the half cosine's steepest, per cycle
    assert np.abs(np.diff(left)).max() <= 1.0001 * slope * (s[1] - s[0])  # no jump (a step: 0.5 or 1)


def test_partial_body_weight_support_loads_the_rotor_like_the_gait_not_like_a_step():
    """With 30 % BWS the load passes between the feet smoothly: the rotor's inertial force m_m a_m stays
    within 1.5 x that of the air-stepping gait (a load switched within a sample gave 129 kN at the hips)."""
    air = sea_requirement(joint_demand(GaitCase(body_weight_support=AIR, rate_hz=1000)), GAIT_SEA, GAIT_DRIVE)
    walk = sea_requirement(joint_demand(GaitCase(body_weight_support=0.3, rate_hz=1000)), GAIT_SEA, GAIT_DRIVE)
    inertial = [GAIT_SEA.m_m * np.abs(r["a_m"]).max(axis=0) for r in (air, walk)]
    assert np.all(inertial[1] < 1.5 * inertial[0]), inertial
    assert np.abs(walk["F_l"]).max() > 1.2 * np.abs(air["F_l"]).max()  # the stance load is there


def test_paper_sea_is_not_feasible_and_the_knee_speed_is_named(demand):
    a = assess(demand, PAPER_SEA, PAPER_DRIVE)
    assert a["feasible"] is False
    for knee in ("knee_l", "knee_r"):
        j = a["joints"][knee]
        assert j["required_peak_rod_speed_m_s"] == pytest.approx(0.243, abs=0.005)  # the 0.243 m/s
        assert j["rod_speed_margin"] == pytest.approx(PAPER_DRIVE.no_load_speed_m_s / j["required_peak_rod_speed_m_s"])
        assert any(msg.startswith("rod speed") and "> 0.2 m/s" in msg for msg in j["failed"])
    assert set(a["worst_margin"]) == set(MARGINS)


def test_size_json_keys_and_verdicts(tmp_path, cli):
    r = cli("size", "--sea", "paper", "--json", "--rate", "500", "--no-propose", "--out", tmp_path)
    assert r.returncode == 0, r.stderr
    rep = json.loads(r.stdout)
    assert rep["feasible"] is False and (tmp_path / "size_envelopes.png").is_file()
    assert rep["bws"] == BWSParams().fraction and rep["load"] == load_description(BWSParams().fraction)
    assert rep["gait"]["body_weight_support"] == rep["bws"]
    for j in rep["joints"].values():
        assert all(k in j for k in KEYS)
        assert j["motor_speed_margin"] is None  # the RE 40's max. speed was not found: null, strict JSON
    assert "Infinity" not in r.stdout
    assert any("knee" in f and "rod speed" in f for f in rep["failed"])
    bad = cli("size", "--sea", "nope")
    assert bad.returncode == 2 and "--sea" in bad.stderr and "Traceback" not in bad.stderr


def test_gait_preset_report(tmp_path):
    """The gait preset air-stepping: feasible with every margin >= 1.1 (the worst, the hip's thermal margin, 1.22)."""
    rep = size_report("gait", GaitCase(body_weight_support=AIR, rate_hz=500), do_propose=False, out=tmp_path)
    w = rep["worst_margin"]
    assert rep["feasible"] is True and not rep["below_target"] and not rep["failed"]
    assert set(w) == set(MARGINS) and min(w.values()) >= 1.1, w
    assert 1.1 <= w["thermal_margin"] < 1.3 and w["rod_speed_margin"] < 1.5  # no hidden slack
    assert 1.1 <= w["bandwidth_margin"] < 1.3
    assert rep["drive"]["motor"] == MOTORS["re65_48v"].name and rep["drive"]["lead_mm"] == pytest.approx(4.0)


def test_margins_hold_the_reflected_inertia_and_the_data_sheet_limits(demand):
    """The rotor's reflected mass J (2 pi / lead)^2 is part of the required force (exactly m_m a_m; at
    the ankle it is most of it, at the hip it partly cancels the spring force); the motor's data-sheet nominal current (6.8 A, below the
    two-node model's 7.9 A) sets the thermal margin, its 5500 rpm the motor-speed margin, and a motor
    whose data sheet gives no max. speed is not checked (inf); the spring must put the SEA's natural
    frequency above the gait's force bandwidth."""
    light_sea = GAIT_SEA.replace(m_m=GAIT_SEA.nut_mass + 0.01)
    req, light = sea_requirement(demand, GAIT_SEA, GAIT_DRIVE), sea_requirement(demand, light_sea, GAIT_DRIVE)
    np.testing.assert_allclose(req["F_em"] - light["F_em"], (GAIT_SEA.m_m - light_sea.m_m) * req["a_m"], atol=1e-6)
    a = assess(demand, GAIT_SEA, GAIT_DRIVE)
    ankle = a["joints"]["ankle_l"]
    assert (
        ankle["required_rms_force_N"]
        > 2 * assess(demand, light_sea, GAIT_DRIVE)["joints"]["ankle_l"]["required_rms_force_N"]
    )
    hip = a["joints"]["hip_l"]
    assert GAIT_DRIVE.reflected_mass_kg == pytest.approx((1340e-7 + 21.4e-7) * (2 * np.pi / 0.004) ** 2)
    assert GAIT_DRIVE.continuous_limit_A == 6.8 < GAIT_DRIVE.thermal_current_A
    assert hip["thermal_margin"] == pytest.approx(6.8 / hip["required_rms_current_A"])
    assert hip["motor_speed_margin"] == pytest.approx(5500 / 60 * 0.004 / hip["required_peak_speed_m_s"])
    assert assess(demand, PAPER_SEA, PAPER_DRIVE)["worst_margin"]["motor_speed_margin"] == np.inf
    assert hip["bandwidth_margin"] == pytest.approx(
        np.sqrt(GAIT_SEA.k_s / GAIT_SEA.m_m) / hip["required_force_bandwidth_rad_s"]
    )
    soft = assess(demand, GAIT_SEA.replace(k_s=300e3), GAIT_DRIVE)  # limit-cycled on the exo (docs/drive.md)
    assert soft["worst_margin"]["bandwidth_margin"] < 1.0 and soft["feasible"] is False
    assert (GAIT_DRIVE.peak_current_A, GAIT_DRIVE.continuous_current_A) == (
        EPOS_70_10["peak_current_A"],
        EPOS_70_10["continuous_current_A"],
    )
    assert GAIT_DRIVE.supply_voltage_V <= EPOS_70_10["max_duty"] * EPOS_70_10["supply_V"][1]


def test_proposal_produces_the_gait_preset(demand):
    """``seasim size --sea paper`` proposes the gait preset: the RE 65 on a 4 mm screw, 63 V, 800 kN/m."""
    from seasim.sizing import propose

    p = propose(demand, PAPER_SEA, PAPER_DRIVE)
    s, d = p.pop("_objects")
    assert p["found"] is True and p["still_below_target"] == [] and p["worst_margin"] >= 1.1
    assert p["change"] == {"motor": "re65_48v", "lead": 0.004, "supply": 63.0, "spring": 800e3}
    assert d == GAIT_DRIVE
    assert all(getattr(s, f) == pytest.approx(getattr(GAIT_SEA, f), rel=1e-5) for f in ("m_m", "b_m", "f_max", "k_s"))
    assert s.lead_m == GAIT_SEA.lead_m


AIR_WORST_GAIT_500 = {  # seasim size --sea gait --rate 500 before issue 26 (then the default): --bws 1 keeps it
    "force_margin": 1.933340878031801,
    "speed_margin": 1.4170012045155747,
    "motor_speed_margin": 1.5962963927474794,
    "rod_speed_margin": 1.340252998367333,
    "envelope_margin": 1.410731464322585,
    "thermal_margin": 1.2194393929501772,
    "spring_margin": 8.567494266891734,
    "bandwidth_margin": 1.2417971514782462,
}


def _size_json(capsys, *args):
    from seasim import cli

    assert cli.main(["size", "--json", "--no-propose", "--rate", "500", *args]) == 0
    rep = json.loads(capsys.readouterr().out)
    rep.pop("figure", None)
    return rep


def test_the_default_load_is_exo_walks(tmp_path, capsys):
    """The default is exo_walk's body-weight support (imported, not restated), stance load on the feet:
    the same report as ``--bws`` with exo_walk's constant; ``--bws 1`` is the air-stepping report of before."""
    assert DEFAULT_BWS == BWSParams().fraction == GaitCase().body_weight_support
    out = ["--sea", "gait", "--out", str(tmp_path)]
    default = _size_json(capsys, *out)
    assert default == _size_json(capsys, *out, "--bws", repr(BWSParams().fraction))
    assert default["bws"] == BWSParams().fraction
    assert default["load"] == "at 30 % body-weight support (exo_walk's default), stance load on the feet"
    air = _size_json(capsys, *out, "--bws", "1")
    assert air["bws"] == 1.0 and air["load"] == "air-stepping (100 % support)"
    assert air["worst_margin"] == pytest.approx(AIR_WORST_GAIT_500, rel=1e-9, abs=0)
    assert air["feasible"] is True and air["below_target"] == []
    # the walk: feasible, but the hips' thermal margin (1.02) and the knees' (1.09) below the 1.1 target
    w = default["worst_margin"]
    assert default["feasible"] is True and default["below_target"] == ["thermal_margin"]
    assert w["thermal_margin"] == pytest.approx(1.023, abs=0.005)
    assert min(default["joints"][h]["thermal_margin"] for h in ("hip_l", "hip_r")) == w["thermal_margin"]
    assert default["joints"]["knee_l"]["thermal_margin"] == pytest.approx(1.09, abs=0.01)
    assert (
        w["force_margin"] == pytest.approx(1.40, abs=0.01) and w["force_margin"] < air["worst_margin"]["force_margin"]
    )
    for k in ("speed_margin", "rod_speed_margin", "envelope_margin", "bandwidth_margin"):
        assert w[k] == pytest.approx(air["worst_margin"][k], rel=1e-12)  # the swing's demands, unchanged


def test_the_verdict_names_the_load(tmp_path, capsys):
    from seasim import cli

    assert load_description(0.5) == "at 50 % body-weight support, stance load on the feet"
    assert load_description(0.0) == "at 0 % body-weight support, stance load on the feet"
    assert cli.main(["size", "--sea", "gait", "--rate", "500", "--no-propose", "--out", str(tmp_path)]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert first.startswith("seasim size --sea gait: FEASIBLE for the gait, at 30 % body-weight support ")
    assert "(exo_walk's default), stance load on the feet" in first
    assert (
        cli.main(["size", "--sea", "gait", "--bws", "1", "--rate", "500", "--no-propose", "--out", str(tmp_path)]) == 0
    )
    assert "for the gait, air-stepping (100 % support)" in capsys.readouterr().out.splitlines()[0]


@pytest.mark.parametrize("value", ["1.5", "-0.1", "nan", "inf"])
def test_a_bad_bws_is_one_line_naming_the_range(value, cli, tmp_path):
    r = cli("size", "--bws", value, "--out", tmp_path)
    assert r.returncode == 2 and r.stdout == ""
    assert len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr
    assert "--bws" in r.stderr and "[0, 1]" in r.stderr and value in r.stderr
