"""The lower-limb exoskeleton: six SEAs on a human-worn exo, built from a URDF.

One concept per module: :mod:`.urdf` (loading and validation with yourdfpy; raw-XML checks in
:mod:`.urdf_raw`, frame links merged by :mod:`.fixed_links`), :mod:`.mount` (where each SEA is
pinned), :mod:`.moment_arm` (r(q)), :mod:`.anthropometry` (the person, Winter 2009),
:mod:`.builder` (the model as an MjSpec on :mod:`seasim.model`: :mod:`.tree` the links, :mod:`.sea_chain` the SEAs,
:mod:`.person_tree` the person and cuffs, :mod:`.scene` floor and poses, :mod:`.mjcf` the URDF's <mujoco> block),
:mod:`.checks` (locked-joint response, static torque), :mod:`.joint_limits` (a run's end stops), :mod:`.importer` (``seasim import-urdf``,
with :mod:`.meshes`, :mod:`.floor`; SEA files: :mod:`seasim.drive.params_file`) and :mod:`.model_dir` (an import folder
as the exo scenarios' ``--model DIR``).
"""

from __future__ import annotations

from pathlib import Path

from ..rig.model import MODELS_DIR

__all__ = ["EXO_DIR", "EXO_URDF", "load_exo", "write_exo_models"]

EXO_DIR = MODELS_DIR / "exo"
EXO_URDF = EXO_DIR / "exo.urdf"


def load_exo(person=True, sea=None, **options):
    """(MjModel, ExoModel) of the shipped exo; ``person=True`` puts the default adult inside.

    ``sea`` (a :class:`~seasim.params.SEAParams`) replaces the paper's SEA on every mount.
    """
    import dataclasses

    from .anthropometry import DEFAULT_PERSON, Anthropometry
    from .builder import ExoOptions, build, compile_model
    from .mount import EXO_MOUNTS
    from .urdf import load_urdf

    if person is True:
        person = DEFAULT_PERSON
    check_person = person if isinstance(person, Anthropometry) or person is None else None
    mounts = EXO_MOUNTS if sea is None else tuple(dataclasses.replace(m, params=sea) for m in EXO_MOUNTS)
    exo = build(load_urdf(EXO_URDF), mounts, ExoOptions(person=check_person, **options))
    return compile_model(exo), exo


def write_exo_models(directory=None) -> list:
    """Write the committed ``exo.xml`` (robot with the default adult) and ``scene.xml``."""
    from ..atomic import write_text
    from .builder import scene_xml

    directory = Path(directory) if directory is not None else EXO_DIR
    _, exo = load_exo()
    return [write_text(directory / "exo.xml", exo.xml), write_text(directory / "scene.xml", scene_xml("exo.xml"))]
