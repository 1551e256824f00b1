"""docs/task-files.md: its task example is the bundled sandwich, and says how it differs."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

from altl.files.taskfile import load_task

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "task-files.md"


def test_the_task_example_is_the_bundled_sandwich_in_other_words(tmp_path):
    text = DOC.read_text()
    example = next(b for b in re.findall(r"^```yaml\n(.*?)^```", text, flags=re.S | re.M) if "# sandwich.yaml" in b)
    (tmp_path / "domains").mkdir()
    shutil.copy(ROOT / "tasks" / "domains" / "blocks.yaml", tmp_path / "domains" / "blocks.yaml")
    (tmp_path / "sandwich.yaml").write_text(example)
    doc, bundled = load_task(tmp_path / "sandwich.yaml"), load_task(ROOT / "tasks" / "sandwich.yaml")
    assert doc.name == bundled.name
    assert [(a.label, a.criteria, a.expectation) for a in doc.actions] == \
        [(a.label, a.criteria, a.expectation) for a in bundled.actions]  # the means that settle
    assert [[s.obj.codes for s in d] for d in doc.demonstrations] == \
        [[s.obj.codes for s in d] for d in bundled.demonstrations]  # the same objects, in other forms
    assert doc.scenes == bundled.scenes
    assert "The bundled `tasks/sandwich.yaml`" in text[:text.index("# sandwich.yaml")]  # and it says so
