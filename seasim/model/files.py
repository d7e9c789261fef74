"""The text files of a model folder (Menagerie layout): the robot's file and a ``scene.xml`` that includes it.

Both are ``MjSpec.to_xml`` text; the scene file is the scene alone (:func:`.scene.scene_spec`)
with an ``<include>`` of the robot's file as its first element, the one element added to
MuJoCo's text (through an XML tree, so the file name is escaped).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

from .scene import SceneStyle, scene_spec
from .spec import spec_text

__all__ = ["scene_text"]


def scene_text(style: SceneStyle, robot_file: str, width: int = 1280, height: int = 720) -> str:
    """``scene.xml``: includes ``robot_file``, adds what :func:`.scene.add_scene` adds.

    Parameters
    ----------
    style : SceneStyle
    robot_file : str
        The robot's file name, relative to the scene's.
    width, height : int
        Offscreen buffer, pixels.

    Returns
    -------
    str
    """
    root = ET.fromstring(spec_text(scene_spec(style, width, height)))
    include = ET.Element("include", {"file": str(robot_file)})
    root.insert(0, include)
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="unicode") + "\n"
