"""Every compiled model equals, array by array, what the builders compiled before the model layer moved.

The reference (``tests/data/model_fingerprints.json``) was written by ``tests/model/model_cases.py`` from the
f-string / ElementTree builders; the cases there build the same models with today's code.
"""

from __future__ import annotations

import json

import mujoco
import pytest
from model_cases import CASES, REFERENCE, fingerprint

REF = json.loads(REFERENCE.read_text())


@pytest.mark.parametrize("name", sorted(CASES))
def test_compiled_model_equals_the_reference_array_by_array(name):
    if REF["mujoco"] != mujoco.__version__:
        pytest.skip(f"reference compiled with MuJoCo {REF['mujoco']}, this is {mujoco.__version__}")
    got, want = fingerprint(CASES[name]()), REF["models"][name]
    assert sorted(got) == sorted(want)
    differ = [k for k in want if got[k] != want[k]]
    assert differ == [], f"{name}: arrays that differ: {differ}"
