"""exo_transparency with the same human motion in both modes and an explicit terminal condition (issue 13, point 3)."""

from __future__ import annotations

import pytest

from seasim.errors import SeasimError
from seasim.scenarios import parse_options, run_scenario

SHORT = ["--cycles", "0.4", "--rate", "2000"]


def _run(tmp_path, *args):
    out = tmp_path / "_".join(a.strip("-") for a in args) if args else tmp_path / "default"
    return run_scenario(
        "exo_transparency", parse_options("exo_transparency", ["--out", str(out), *SHORT, *args])
    ).metrics


def test_both_modes_see_the_same_human_motion_and_the_terminal_matters(tmp_path):
    shorted = _run(tmp_path)
    opened = _run(tmp_path, "--terminal", "open")
    for m, term in ((shorted, "shorted"), (opened, "open")):
        assert m["terminal"] == term
        assert m["human_motion_difference_max_rms_deg"] < 1.0 and m["same_human_motion_within_1deg"], m
        assert m["unpowered"]["mujoco_warnings"] == [] and m["zero_force"]["mujoco_warnings"] == []
    # the zero-force run does not depend on the terminal condition (it is powered all along) ...
    assert opened["zero_force"]["cuff_rms_all_N"] == pytest.approx(shorted["zero_force"]["cuff_rms_all_N"], rel=1e-9)
    # ... the unpowered run does: open terminals lose the electrical damping b_el
    assert abs(opened["unpowered"]["cuff_rms_all_N"] / shorted["unpowered"]["cuff_rms_all_N"] - 1) > 0.05


def test_a_soft_person_does_not_follow_the_same_motion(tmp_path):
    """The check can fail: the old 300 N m/rad servo lets the exo change the person's motion."""
    m = _run(tmp_path, "--human-servo", "300,15")
    assert m["human_motion_difference_max_rms_deg"] > 1.0 and not m["same_human_motion_within_1deg"]


def test_terminal_needs_the_drive(tmp_path):
    with pytest.raises(SeasimError, match="--terminal"):
        _run(tmp_path, "--terminal", "open", "--no-drive")
    with pytest.raises(SeasimError, match="--human-servo"):
        _run(tmp_path, "--human-servo", "0,10")
