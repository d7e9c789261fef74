"""``seasim design``: JSON reports for force and impedance, controller file, plots, errors."""

import json

import pytest

from seasim.cli import main

KEYS = (
    "gamma",
    "order",
    "order_reduced",
    "rate_hz",
    "hinf_norm_S",
    "hinf_norm_KS",
    "weights_met",
    "bandwidth_rad_s",
    "gain_margin_db",
    "phase_margin_deg",
)


@pytest.mark.parametrize("kind,weights", [("force", "paper"), ("impedance", "tuned")])
def test_design_json_report(kind, weights, capsys, tmp_path):
    out = tmp_path / "ctrl.json"
    plots = tmp_path / "plots"
    rc = main(["design", kind, "--weights", weights, "--json", "--out", str(out), "--plots", str(plots)])
    assert rc == 0
    report = json.loads(capsys.readouterr().out)
    for key in KEYS:
        assert key in report and key in report["pid"], key
    assert report["kind"] == kind and report["weights"] == weights and report["rate_hz"] == 10000
    assert report["order_reduced"] <= report["order"]
    assert "implementation" in report and "paper_claims" in report
    assert json.loads(out.read_text())["report"] == report
    pngs = sorted(p.name for p in plots.iterdir())
    assert pngs == [f"figure5_{kind}_{weights}.png", f"figure7_{kind}_{weights}.png"]
    assert all((plots / n).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for n in pngs)


def test_force_report_numbers_paper_weights(capsys):
    """Table 1 literally: the claims that hold and those that do not (docs/design.md)."""
    assert main(["design", "force", "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["gamma"] == pytest.approx(0.03709, rel=1e-3) and r["gamma_mixsyn"] == pytest.approx(0.03607, rel=1e-3)
    assert r["weights_met"] is True and r["corners_all_stable"] is True
    c = r["paper_claims"]
    assert c["weights_met_figure7"]["holds"]
    assert not c["higher_bandwidth_than_pid"]["holds"]  # 69 vs 155 rad/s
    assert not c["better_disturbance_rejection"]["holds"]  # 1.46 N vs 0.098 N
    assert not c["faster_step_under_uncertainty"]["holds"]
    assert r["implementation"]["min_rate_hz"] == 2500 and r["implementation"]["min_order"] == 3


def test_cli_errors_name_the_option(capsys):
    assert main(["design", "force", "--rate", "3000"]) == 2
    assert "--rate" in capsys.readouterr().err
    assert main(["design", "force", "--order", "0"]) == 2
    assert "--order" in capsys.readouterr().err
