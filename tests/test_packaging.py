"""The wheel ships the bundled tasks, so a non-editable install finds them."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_the_wheel_carries_the_bundled_tasks(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "pip", "wheel", str(ROOT), "--no-deps", "-q", "-w", str(tmp_path)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    (wheel,) = tmp_path.glob("altl-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for task in ("sandwich.yaml", "coffee.yaml", "domains/blocks.yaml"):
        assert f"altl/_tasks/{task}" in names
    assert "altl/cli/app.py" in names and not any(n.startswith("tests/") for n in names)
