"""A batch run in the same Python process as an earlier one (a notebook) reads the task as it is now."""

from __future__ import annotations

import shutil
from pathlib import Path

from altl.evaluation.runner import make_specs, run_trials

TASKS = Path(__file__).resolve().parents[2] / "tasks"


def _run(task: Path) -> dict:
    return run_trials(make_specs([str(task)], ["paper"], [0.0], trials=1, seed=1, scene="paper", demos=1))[0]


def test_a_task_file_and_its_domain_file_edited_between_two_batches_are_read_again(tmp_path):
    (tmp_path / "domains").mkdir()
    task, domain = tmp_path / "sandwich.yaml", tmp_path / "domains" / "blocks.yaml"
    shutil.copy(TASKS / "sandwich.yaml", task)
    shutil.copy(TASKS / "domains" / "blocks.yaml", domain)
    first = _run(task)
    task.write_text(task.read_text().replace("name: make-sandwich", "name: my-own-sandwich"))
    edited = _run(task)
    domain.write_text(domain.read_text().replace("color: [red, yellow, blue, green]",
                                                 "color: [red, yellow, blue, green, purple]"))
    widened = _run(task)
    assert (first["task"], edited["task"], widened["task"]) == ("make-sandwich", "my-own-sandwich", "my-own-sandwich")
    # 4 actions of 5·3·5 − 1 hypotheses each, then of 6·3·5 − 1 with a fifth colour
    assert (first["version_space"][0], edited["version_space"][0], widened["version_space"][0]) == (296, 296, 356)
