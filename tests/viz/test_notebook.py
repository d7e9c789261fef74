"""A researcher in a notebook: importing seasim changes neither matplotlib's backend nor anything else."""

import os
import subprocess
import sys

from conftest import ROOT


def _python(code: str, tmp_path, **env) -> str:
    environ = {k: v for k, v in os.environ.items() if k not in ("MPLBACKEND", "DISPLAY", "WAYLAND_DISPLAY")}
    environ["PYTHONPATH"] = str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")
    environ.update(env)
    proc = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=120, env=environ
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    return proc.stdout.strip()


SAVE = """
fig, ax = plt.subplots()
ax.plot([0, 1], [1, 0])
print(save_figure(fig, "f.png").stat().st_size > 0)
print(matplotlib.get_backend().lower())
"""


def test_the_users_backend_is_kept(tmp_path):
    out = _python(
        'import matplotlib; matplotlib.use("svg"); import seasim, seasim.scenarios, seasim.viz.plotting\n'
        "from seasim.viz.plotting import plt, save_figure\n"
        "print(matplotlib.get_backend().lower())" + SAVE,
        tmp_path,
    )
    assert out.split() == ["svg", "True", "svg"]


def test_import_chooses_no_backend_and_a_headless_save_works(tmp_path):
    out = _python(
        "import matplotlib, seasim, seasim.scenarios\n"
        "from seasim.viz.plotting import plt, save_figure\n"
        "print(matplotlib.rcParams._get_backend_or_none())" + SAVE,
        tmp_path,
    )
    assert out.split() == ["None", "True", "agg"]
    assert (tmp_path / "f.png").read_bytes()[:4] == b"\x89PNG"
