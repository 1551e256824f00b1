"""A problem of a task file is named at its file:line:col by every command that meets it, as
``altl validate`` names it (docs/task-files.md)."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from altl.cli.app import app

runner = CliRunner()
TASKS = Path(__file__).resolve().parents[2] / "tasks"


def _too_wide_scene(folder: Path) -> tuple[Path, int]:
    """tasks/sandwich.yaml with a scene ``s`` of 11 objects, 10 of them 92.4 cm wide (a domain copied
    with such tiles): it loads, but cannot be parked. Returns the file and the line of the scene's list."""
    (folder / "domains").mkdir()
    domain = (TASKS / "domains" / "blocks.yaml").read_text()
    domain = domain.replace("size: [small, large]", "size: [small, large, huge]")
    domain = domain.replace("  large: {width: 12.0, thickness: 4.0}",
                            "  large: {width: 12.0, thickness: 4.0}\n  huge: {width: 92.4, thickness: 4.0}")
    (folder / "domains" / "blocks.yaml").write_text(domain)
    task = (TASKS / "sandwich.yaml").read_text()
    objects = [f"    - {{id: {k}, size: huge, color: blue, shape: rectangle}}" for k in range(1, 9)]
    objects += ["    - {id: 9, size: huge, color: red, shape: circle}",
                "    - {id: 10, size: huge, color: green, shape: rectangle}",
                "    - {id: 11, size: small, color: yellow, shape: square}"]
    lines = task[:task.index("scenes:")].splitlines() + ["scenes:", "  s:", *objects]
    path = folder / "fit11.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path, lines.index("  s:") + 2


@pytest.mark.parametrize("command", [["validate"], ["show"], ["show", "--scene", "s"], ["evaluate"],
                                     ["teach", "--scene", "s"]])
def test_a_scene_too_wide_to_park_is_named_at_its_line_by_every_command(command, tmp_path, monkeypatch):
    path, line = _too_wide_scene(tmp_path)
    monkeypatch.chdir(tmp_path)
    args = [command[0], "fit11.yaml", *command[1:]]
    if command[0] == "teach":
        args += ["--out", str(tmp_path / "t.mcap")]
    result = runner.invoke(app, args, input="")
    assert result.exit_code == 2, result.output
    [said] = result.stderr.splitlines()
    assert said.startswith(f"altl: error: fit11.yaml:{line}:5: scenes.s: scene 's': a scene of 11 objects "
                           "does not fit on the table"), said
    assert not (tmp_path / "t.mcap").exists()
    assert path.exists()
