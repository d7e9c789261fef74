"""Controller files: versioned JSON, identical round trip, clear errors."""

import json

import numpy as np
import pytest

from seasim.design.ctrlfile import FORMAT, VERSION, design_to_dict, load_controller, save_controller
from seasim.design.pipeline import design_force, design_impedance
from seasim.errors import SeasimError
from seasim.params import PAPER_SEA


@pytest.fixture(scope="module", params=["force", "impedance"])
def design(request):
    f = design_force if request.param == "force" else design_impedance
    return f(PAPER_SEA, "tuned", 10000, analyse=False)


def _same(a, b):
    return all(np.array_equal(getattr(a, m), getattr(b, m)) for m in "ABCD") and a.dt == b.dt


def test_round_trip_is_identical(design, tmp_path):
    path = save_controller(design, tmp_path / "ctrl.json")
    back = load_controller(path)
    for name in ("runtime", "k_discrete", "k_reduced", "k_full"):
        assert _same(getattr(design, name), getattr(back, name)), name
    assert list(back.runtime.input_labels) == list(design.runtime.input_labels)
    assert back.kind == design.kind and back.rate_hz == design.rate_hz and back.gamma == design.gamma
    assert back.params == design.params and back.weights == design.weights and back.spec == design.spec
    data = json.loads(path.read_text())
    assert data["format"] == FORMAT and data["version"] == VERSION
    assert data["computation_delay_included"] is False
    # saving the loaded design gives the same file, byte for byte
    assert save_controller(back, tmp_path / "again.json").read_text() == path.read_text()


def _write(tmp_path, data):
    p = tmp_path / "bad.json"
    p.write_text(json.dumps(data))
    return p


@pytest.mark.parametrize(
    "change,field",
    [
        ({"version": 99}, "version"),
        ({"format": "other"}, "format"),
        ({"kind": "position"}, "kind"),
        ({"rate_hz": -1}, "rate_hz"),
    ],
)
def test_bad_files_raise_our_error(design, tmp_path, change, field):
    data = design_to_dict(design)
    data.update(change)
    with pytest.raises(SeasimError) as err:
        load_controller(_write(tmp_path, data))
    assert err.value.field == field


def test_bad_weights_in_a_file_name_the_field(design, tmp_path):
    data = design_to_dict(design)
    data["weights"]["eps"] = 2.0
    with pytest.raises(SeasimError) as err:
        load_controller(_write(tmp_path, data))
    assert err.value.field == "Weights.eps" and "0 < eps < 1" in str(err.value)


def test_missing_and_garbled_files(tmp_path):
    with pytest.raises(SeasimError) as err:
        load_controller(tmp_path / "nope.json")
    assert err.value.field == "controller file"
    (tmp_path / "garbled.json").write_text("{not json")
    with pytest.raises(SeasimError):
        load_controller(tmp_path / "garbled.json")
