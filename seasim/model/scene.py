"""The scene around a robot (floor, light, cameras, offscreen size, keyframe), for bench and exo alike.

:func:`add_scene` adds to a spec what a viewer or a video needs besides the robot; what differs
between the bench and the exo is a :class:`SceneStyle` (:data:`BENCH_SCENE`, :data:`EXO_SCENE`).
The floor's contact bits decide what touches it: none on the bench, the soles (contype 2 /
conaffinity 1 against the floor's 1 / 2) on the exo. :func:`add_home_key` adds the start pose.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mujoco

from ..errors import check
from .spec import new_spec, set_xyaxes

__all__ = ["SceneStyle", "BENCH_SCENE", "EXO_SCENE", "add_scene", "add_home_key", "scene_spec"]


@dataclass(frozen=True)
class SceneStyle:
    """What the scene of one kind of model looks like."""

    name: str
    """Model name of the scene."""
    center: tuple
    """Statistic centre (what the free camera looks at), m."""
    extent: float
    """Statistic extent (the free camera's distance scale), m."""
    elevation: float
    """Free camera elevation, deg (azimuth -90: looking along +y, from the side)."""
    light_pos: tuple
    light_dir: tuple
    floor_z: float
    """Floor height, m."""
    floor_contact: tuple
    """Floor (contype, conaffinity)."""
    cameras: tuple
    """(name, pos, xyaxes) of each fixed camera."""
    haze: tuple | None = None
    """Haze colour and a gradient skybox (None: MuJoCo's default, no skybox)."""


BENCH_SCENE = SceneStyle(
    name="sea_bench_scene",
    center=(0.0, 0.0, 0.0),
    extent=0.4,
    elevation=-15.0,
    light_pos=(0.0, -0.5, 1.0),
    light_dir=(0.0, 0.5, -1.0),
    floor_z=-0.05,
    floor_contact=(0, 0),
    cameras=(
        ("side", (0.05, -0.75, 0.12), (1, 0, 0, 0, 0.16, 1)),
        ("top", (0.05, 0.0, 0.7), (1, 0, 0, 0, 1, 0)),
    ),
    haze=(0.15, 0.25, 0.35, 1.0),
)
"""The bench on its table: nothing touches the floor."""

EXO_SCENE = SceneStyle(
    name="exo_scene",
    center=(0.0, 0.0, 0.6),
    extent=1.2,
    elevation=-10.0,
    light_pos=(0.0, -2.0, 3.0),
    light_dir=(0.0, 1.0, -1.5),
    floor_z=0.0,
    floor_contact=(1, 2),
    cameras=(
        ("side", (0.2, -2.6, 0.7), (1, 0, 0, 0, 0.1, 1)),
        ("front", (2.4, 0.0, 0.8), (0, 1, 0, -0.2, 0, 1)),
    ),
)
"""The exo on the floor: the soles touch it."""


def _floats(xs: Sequence[float]) -> list[float]:
    return [float(x) for x in xs]


def add_scene(spec: mujoco.MjSpec, style: SceneStyle, width: int = 1280, height: int = 720) -> mujoco.MjSpec:
    """Add floor, light, cameras, offscreen buffer and free-camera settings to ``spec`` (renamed to the scene's).

    Parameters
    ----------
    spec : mujoco.MjSpec
        The robot (or an empty spec, for the scene file that includes the robot's).
    style : SceneStyle
    width, height : int
        Offscreen buffer, pixels: the largest headless video frame.

    Returns
    -------
    mujoco.MjSpec
        ``spec``.
    """
    check(16 <= width <= 8192, "width", width, "an integer in [16, 8192]")
    check(16 <= height <= 8192, "height", height, "an integer in [16, 8192]")
    spec.modelname = style.name
    spec.stat.center = _floats(style.center)
    spec.stat.extent = float(style.extent)
    glob = spec.visual.global_
    glob.offwidth, glob.offheight = int(width), int(height)
    glob.azimuth, glob.elevation = -90.0, float(style.elevation)
    light = spec.visual.headlight
    light.diffuse, light.ambient, light.specular = [0.6] * 3, [0.3] * 3, [0.0] * 3
    if style.haze is not None:
        spec.visual.rgba.haze = _floats(style.haze)
        spec.add_texture(
            name="skybox",
            type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
            builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
            rgb1=[0.3, 0.5, 0.7],
            rgb2=[0.0, 0.0, 0.0],
            width=512,
            height=3072,
        )
    spec.add_texture(
        name="groundplane",
        type=mujoco.mjtTexture.mjTEXTURE_2D,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
        mark=mujoco.mjtMark.mjMARK_EDGE,
        rgb1=[0.2, 0.3, 0.4],
        rgb2=[0.1, 0.2, 0.3],
        markrgb=[0.8, 0.8, 0.8],
        width=300,
        height=300,
    )
    mat = spec.add_material(name="groundplane", texuniform=True, texrepeat=[5.0, 5.0], reflectance=0.2)
    textures = list(mat.textures)
    textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "groundplane"
    mat.textures = textures
    world = spec.worldbody
    world.add_light(
        name="key",
        pos=_floats(style.light_pos),
        dir=_floats(style.light_dir),
        type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
    )
    world.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        pos=[0.0, 0.0, float(style.floor_z)],
        size=[0.0, 0.0, 0.05],
        material="groundplane",
        contype=style.floor_contact[0],
        conaffinity=style.floor_contact[1],
    )
    for name, pos, xyaxes in style.cameras:
        set_xyaxes(world.add_camera(name=name, pos=_floats(pos)), xyaxes)
    return spec


def add_home_key(spec: mujoco.MjSpec, qpos: Sequence[float]) -> mujoco.MjsKey:
    """The start pose, keyframe ``home`` (MuJoCo resets to it with ``mj_resetDataKeyframe``).

    Parameters
    ----------
    spec : mujoco.MjSpec
    qpos : sequence of float
        One value per qpos of the compiled model.

    Returns
    -------
    mujoco.MjsKey
    """
    return spec.add_key(name="home", qpos=_floats(qpos))


def scene_spec(style: SceneStyle, width: int = 1280, height: int = 720) -> mujoco.MjSpec:
    """The scene alone (no robot): the text of a ``scene.xml`` that includes the robot's file.

    Parameters
    ----------
    style : SceneStyle
    width, height : int

    Returns
    -------
    mujoco.MjSpec
    """
    spec = new_spec(style.name)
    return add_scene(spec, style, width, height)
