"""seasim: MuJoCo simulation of series elastic actuators under robust H-infinity control."""

# --- OpenGL platform for headless rendering: must be chosen before mujoco is first imported. ---
# MUJOCO_GL defaults to EGL on Linux (works without a display, also on CPU-only Mesa), or OSMesa
# where only that is installed; a value the user set is kept. A platform that cannot load must
# not break physics-only runs: mujoco is then imported with rendering disabled and the reason is
# kept in ``_GL_ERROR``, which :mod:`seasim.viz.render` turns into a one-line error when asked for video.
# If mujoco was imported first, its platform is already fixed: seasim records that (``_MUJOCO_FIRST``)
# and a failed render says so instead of blaming the EGL install.
import os as _os
import sys as _sys


def _default_gl() -> str:
    import ctypes

    for platform, libs in (
        ("egl", ("libEGL.so.1", "libEGL.so")),
        ("osmesa", ("libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so")),
    ):
        for lib in libs:
            try:
                ctypes.CDLL(lib)
                return platform
            except OSError:
                pass
    return "egl"


def _import_mujoco() -> str | None:
    """Import mujoco; on a GL failure re-import it with rendering disabled and return the reason."""
    try:
        import mujoco  # noqa: F401

        return None
    except Exception as exc:  # bad MUJOCO_GL value or its libraries missing
        reason = f"{type(exc).__name__}: {exc}"
    wanted = _os.environ["MUJOCO_GL"]
    for name in [m for m in _sys.modules if m.split(".")[0] in ("mujoco", "OpenGL")]:
        del _sys.modules[name]
    _os.environ["MUJOCO_GL"] = "disable"
    try:
        import mujoco  # noqa: F401,F811
    finally:
        _os.environ["MUJOCO_GL"] = wanted
    return reason


_MUJOCO_FIRST: tuple[str | None] | None = ("mujoco" in _sys.modules and (_os.environ.get("MUJOCO_GL"),)) or None
"""``(MUJOCO_GL as it was,)`` when mujoco was imported before seasim (its OpenGL platform was fixed then,
GLFW when MUJOCO_GL was unset; seasim then sets none, and a failed render names the import order), else None."""
if _sys.platform.startswith("linux") and not _os.environ.get("MUJOCO_GL") and _MUJOCO_FIRST is None:
    _os.environ["MUJOCO_GL"] = _default_gl()
_GL_ERROR = _import_mujoco()
"""Why MuJoCo could not load the OpenGL platform named by MUJOCO_GL (None: it could)."""

from .errors import SeasimError, SimulationDiverged  # noqa: E402 (after MUJOCO_GL is chosen)
from .params import PAPER_SEA, SEAParams  # noqa: E402

__all__ = ["SeasimError", "SimulationDiverged", "SEAParams", "PAPER_SEA", "__version__"]
__version__ = "0.1.0"
