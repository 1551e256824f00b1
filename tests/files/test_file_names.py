"""Session file names made from a task's name: a name of any length gives a file the system can create."""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner

from altl.cli.app import app
from altl.files.sessionfile import read_session

BLOCKS = (Path(__file__).resolve().parents[2] / "tasks" / "domains" / "blocks.yaml").as_posix()
runner = CliRunner()
NAME_MAX = 255  # bytes of one file name on Linux, macOS and Windows file systems


def _task(path: Path, name: str) -> Path:
    path.write_text(f"name: {name}\ndomain: {BLOCKS}\nactions:\n  - {{label: base, criteria: {{size: large}}, "
                    "expectations: {mean: [0.0, 22.96], std: [5.0, 2.0]}}\n", encoding="utf-8")
    return path


def test_teach_records_a_task_of_a_250_character_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    name = "L" * 250
    result = runner.invoke(app, ["teach", str(_task(tmp_path / "long.yaml", name))], input="\n")
    assert result.exit_code == 0, result.output
    (saved,) = (tmp_path / "sessions").glob("*.mcap")
    assert len(saved.name.encode()) <= NAME_MAX and saved.name.split("-", 2)[2].startswith("L" * 100)
    assert read_session(saved).session["task"]["name"] == name  # the file keeps the whole name
    assert runner.invoke(app, ["replay", str(saved)]).exit_code == 0


def test_evaluate_records_long_names_apart_and_the_same_each_time(tmp_path):
    # 250 three-byte characters, twice, differing only in the last: shortened, their files still differ
    names = ["三" * 249 + "甲", "三" * 249 + "乙"]
    tasks = [str(_task(tmp_path / f"t{k}.yaml", name)) for k, name in enumerate(names)]
    files = []
    for folder in ("a", "b"):
        args = ["evaluate", *tasks, "--record", str(tmp_path / folder), "--noise", "0.30000000000000004",
                "--teacher-error", "2.2250738585072014e-308", "--recovery", "verify", "--seed", str(2**63 - 1)]
        result = runner.invoke(app, args)
        assert result.exit_code == 0, result.output
        files.append(sorted(p.name for p in (tmp_path / folder).iterdir()))
    assert files[0] == files[1] and len(set(files[0])) == 2  # deterministic, and one file per task
    for file_name in files[0]:
        assert len(file_name.encode()) <= NAME_MAX and file_name.startswith("三" * 30)
    recorded = {read_session(tmp_path / "a" / f).session["task"]["name"] for f in files[0]}
    assert recorded == set(names)
