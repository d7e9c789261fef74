"""A URDF ``<mujoco><tendon>`` section reaches the model through MjSpec calls (the regression of commit f4ed0ed).

The wrap targets are read from the section's own XML element; names are names (a quote or an
angle bracket in one stays in the name and never becomes markup of ``robot.xml``).
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from test_import_urdf import joint, leg, link, run, write

from seasim.errors import SeasimError

_FRAMES = link("thigh_mark", None) + link("shank_mark", None)
_FRAME_JOINTS = joint("tm", "thigh", "thigh_mark", "fixed", "0.05 0 -0.1", limit="") + joint(
    "sm", "shank", "shank_mark", "fixed", "0.05 0 -0.1", limit=""
)


def _urdf(tmp_path, tendon: str, name: str = "robot.urdf", **leg_kw):
    text = leg(extra_links=_FRAMES, extra_joints=_FRAME_JOINTS, **leg_kw)
    return write(tmp_path, text.replace("</robot>", f"<mujoco><tendon>{tendon}</tendon></mujoco></robot>"), name)


def _reloaded(tmp_path) -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(tmp_path / "out" / "scene.xml"))


def test_fixed_tendon_couples_the_urdf_joints(tmp_path):
    urdf = _urdf(
        tmp_path,
        '<fixed name="coupling" stiffness="3"><joint joint="hip" coef="1"/><joint joint="knee" coef="-0.5"/></fixed>',
    )
    res = run(tmp_path, urdf)
    for m in (res.model, _reloaded(tmp_path)):
        t = m.tendon("coupling")
        assert m.tendon_stiffness[t.id] == pytest.approx(3.0)
        adr, num = m.tendon_adr[t.id], m.tendon_num[t.id]
        assert [m.wrap_type[adr + k] for k in range(num)] == [mujoco.mjtWrap.mjWRAP_JOINT] * 2
        assert [m.joint(int(m.wrap_objid[adr + k])).name for k in range(num)] == ["hip", "knee"]
        np.testing.assert_allclose(m.wrap_prm[adr : adr + num], [1.0, -0.5])


def test_spatial_tendon_runs_through_urdf_sites(tmp_path):
    urdf = _urdf(
        tmp_path,
        '<spatial name="cable" width="0.002"><site site="thigh_mark_origin"/><site site="shank_mark_origin"/></spatial>',
    )
    res = run(tmp_path, urdf)
    for m in (res.model, _reloaded(tmp_path)):
        t = m.tendon("cable")
        adr = m.tendon_adr[t.id]
        assert [m.site(int(m.wrap_objid[adr + k])).name for k in range(2)] == ["thigh_mark_origin", "shank_mark_origin"]
        d = mujoco.MjData(m)
        mujoco.mj_resetDataKeyframe(m, d, 0)
        mujoco.mj_forward(m, d)
        gap = d.site_xpos[m.site("thigh_mark_origin").id] - d.site_xpos[m.site("shank_mark_origin").id]
        assert d.ten_length[t.id] == pytest.approx(float(np.linalg.norm(gap)))


def test_a_hostile_name_stays_a_name(tmp_path):
    hostile = 'k"/><site name="x'  # quotes and angle brackets: markup if pasted into the MJCF
    text = (
        leg(extra_links=_FRAMES, extra_joints=_FRAME_JOINTS)
        .replace('name="knee"', 'name="k&quot;/&gt;&lt;site name=&quot;x"')
        .replace(
            "</robot>",
            '<mujoco><tendon><fixed name="t&lt;/tendon&gt;&quot;"><joint joint="k&quot;/&gt;&lt;site name=&quot;x" '
            'coef="2"/></fixed></tendon></mujoco></robot>',
        )
    )
    res = run(tmp_path, write(tmp_path, text), sea=(hostile,))
    for m in (res.model, _reloaded(tmp_path)):
        t = m.tendon('t</tendon>"')
        assert m.joint(int(m.wrap_objid[m.tendon_adr[t.id]])).name == hostile
        assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "x") == -1  # no element was injected
    robot = (tmp_path / "out" / "robot.xml").read_text()
    assert 'name="x"' not in robot and "&quot;" in robot


def test_a_wrap_without_its_target_is_one_line(tmp_path):
    urdf = _urdf(tmp_path, '<fixed name="t"><joint coef="1"/></fixed>', "bad.urdf")
    with pytest.raises(SeasimError) as exc:
        run(tmp_path, urdf)
    assert "\n" not in str(exc.value) and "joint" in str(exc.value)


def test_the_tendon_pulls_the_knee_when_unpowered(tmp_path):
    """A stiff fixed tendon on the knee alone holds it near its rest length: the section is physics, not decoration."""
    text = '<fixed name="hold" stiffness="200" springlength="0.5"><joint joint="knee" coef="1"/></fixed>'
    res = run(tmp_path, _urdf(tmp_path, text, knee='lower="0" upper="1.5"'), sea=("hip",))
    m = res.model
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_step(m, d, int(round(1.0 / m.opt.timestep)))
    assert d.qpos[m.jnt_qposadr[m.joint("knee").id]] == pytest.approx(0.5, abs=0.15)
