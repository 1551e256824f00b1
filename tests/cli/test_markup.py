"""Text from a task file is shown as written, in every command: ``[red]`` or ``[/]`` in a task's name,
label, attribute, value or scene is neither styled nor a crash, and no file name is made of it."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from altl.cli.app import app

runner = CliRunner()

DOMAIN = """\
name: "[bold]dom[/]"
attributes:
  "[i]col": ["[/]", "[red]r", "b]"]
  size: [small, large]
tiles:
  by: size
  small: {width: 8, thickness: 3}
  large: {width: 12, thickness: 4}
table: {surface: 21}
"""
TASK = """\
name: "[red]odd[/] task"
domain: dom.yaml
actions:
  - label: "[/]base"
    criteria: {size: large}
    expectations: {mean: [0, 22.96], std: [5, 2]}
  - label: "top[/]"
    criteria: {"[i]col": "[/]"}
    expectations: {mean: [0, 26.43], std: [5, 2]}
scenes:
  "[b]s1":
    - {id: 1, object: "large [red]r"}
    - {id: 2, object: "small [/]"}
    - {id: 3, object: "large b]"}
"""


@pytest.fixture
def task(tmp_path: Path) -> Path:
    (tmp_path / "dom.yaml").write_text(DOMAIN)
    (tmp_path / "task.yaml").write_text(TASK)
    return tmp_path / "task.yaml"


def _ok(args: list[str], stdin: str | None = None) -> str:
    result = runner.invoke(app, args, input=stdin, env={"COLUMNS": "120"})
    assert result.exit_code == 0, result.output
    assert "internal error" not in result.output
    return result.output


def test_validate_show_and_evaluate_print_the_names_as_written(task):
    checked = _ok(["validate", str(task)])
    assert "'[red]odd[/] task'" in checked and "[/]base" in checked and "[i]col (3)" in checked
    shown = _ok(["show", str(task)])
    assert "The goal stack of [red]odd[/] task (scene '[b]s1'" in shown and "top[/]" in shown
    table_two = _ok(["evaluate", str(task)])
    assert "[red]odd[/] task — paper, scene [b]s1" in table_two
    assert "[red]odd[/] task" in _ok(["evaluate", str(task), "--trials", "2"])  # the summary


def test_teach_replay_and_export_of_such_a_task(task, tmp_path):
    session = tmp_path / "s.mcap"
    # a bad step (its words quoted back), help, a step, undo, the demonstration, then answers
    taught = _ok(["teach", str(task), "--out", str(session)], "foo[/]\n?\n1\nu\n1\n2\n" + "y\n" * 30)
    assert "1/2 [/]base" in taught and "'foo[/]' is not a value" in taught
    assert "Took back step 1; [/]base again." in taught
    assert "or '[red]r large @ 1.5'" in taught and "(e.g. [red]r large, values" in taught  # the task's own objects
    assert "replay matches the record" in _ok(["replay", str(session)])
    assert "[red]odd[/] task" in _ok(["export", str(session), "--csv", "-"])


def test_recorded_sessions_are_named_without_the_markup(task, tmp_path):
    _ok(["evaluate", str(task), "--trials", "2", "--record", str(tmp_path / "runs")])
    names = sorted(p.name for p in (tmp_path / "runs").iterdir())
    assert names == ["red-odd-task-paper-n0-s0-t0000.mcap", "red-odd-task-paper-n0-s0-t0001.mcap"]


def test_emoji_codes_are_printed_as_written(tmp_path):
    missing = tmp_path / ":smile:.mcap"
    result = runner.invoke(app, ["replay", str(missing)])
    assert result.exit_code == 2 and ":smile:.mcap" in result.output
    assert "\N{SMILING FACE WITH OPEN MOUTH AND SMILING EYES}" not in result.output
    result = runner.invoke(app, ["evaluate", "sandwich", "--scene", ":thumbs_up:"])
    assert result.exit_code == 2 and "no scene ':thumbs_up:'" in result.output
