"""The wheel ships the bundled tasks, so a non-editable install finds them, and the marker that altl is typed."""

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
    assert "altl/py.typed" in names  # type checkers read altl's annotations
    assert "altl/cli/app.py" in names and not any(n.startswith("tests/") for n in names)


def test_a_users_code_is_type_checked_against_altls_own_types(tmp_path):
    # altl ships py.typed: mypy reads its annotations instead of taking every altl value as Any
    script = tmp_path / "study.py"
    script.write_text("from altl.files.taskfile import load_task\n\ntask = load_task('sandwich.yaml')\n"
                      "reveal_type(task)\ntask.no_such_field\n")
    proc = subprocess.run([sys.executable, "-m", "mypy", "--no-incremental", str(script)], cwd=tmp_path,
                          capture_output=True, text=True, timeout=300)
    assert 'Revealed type is "altl.core.domain.Task"' in proc.stdout, proc.stdout
    assert '"Task" has no attribute "no_such_field"' in proc.stdout, proc.stdout
