"""The MJCF is built as an XML tree: URDF names are escaped by construction, sections are small functions."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import mujoco
import pytest
from test_exo_model import ARM

from seasim.exo.model.build import build
from seasim.urdf.mount import auto_mounts
from seasim.urdf.reader import load_urdf
from seasim.urdf.scene import compile_model

EVIL = 'x"/><include file="/etc/passwd"/><geom name="y'

MESH_VISUAL = '<visual><geometry><mesh filename="package://arm2/meshes/upper.stl"/></geometry></visual>'


def _arm(evil: str) -> str:
    """The two-link arm of test_exo_model with a box visual named ``evil`` (already XML-escaped)."""
    assert MESH_VISUAL in ARM
    return ARM.format(m=1.5).replace(
        MESH_VISUAL, f'<visual name="{evil}"><geometry><box size="0.3 0.04 0.04"/></geometry></visual>'
    )


def _escaped(text: str) -> str:
    return text.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;").replace(">", "&gt;")


@pytest.mark.parametrize("where", ["visual"])
def test_crafted_urdf_name_cannot_inject_mjcf(tmp_path, where):
    urdf = tmp_path / "evil.urdf"
    urdf.write_text(_arm(_escaped(EVIL)))
    kin = load_urdf(urdf)
    exo = build(kin, auto_mounts(kin, ["elbow"]))
    root = ET.fromstring(exo.xml)
    assert root.findall(".//include") == []  # no element was injected
    names = [g.get("name") for g in root.iter("geom")]
    assert EVIL in names  # the name survives, as a name
    assert "y" not in names
    m = compile_model(exo)
    assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, EVIL) >= 0


def test_xml_comments_cannot_be_closed_by_a_name(tmp_path):
    urdf = tmp_path / "evil.urdf"
    urdf.write_text(_arm("v").replace('name="arm2"', 'name="--&gt;&lt;include file=&quot;/etc/passwd&quot;/&gt;"'))
    kin = load_urdf(urdf)
    exo = build(kin, auto_mounts(kin, ["elbow"]))
    assert ET.fromstring(exo.xml).findall(".//include") == []
    compile_model(exo)
