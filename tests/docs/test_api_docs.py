"""The code blocks of docs/api.md run, in order, as one script (in a temporary folder)."""

import os
import re
import subprocess
import sys

from conftest import ROOT


def test_api_doc_blocks_run(tmp_path):
    text = (ROOT / "docs" / "api.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) >= 5
    script = tmp_path / "api_doc.py"
    script.write_text("\n".join(blocks))
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    proc = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True, timeout=300, env=env
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert (tmp_path / "out" / "api_rig" / "my_plot.pdf").read_bytes()[:4] == b"%PDF"
