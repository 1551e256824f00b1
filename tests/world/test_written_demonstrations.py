"""``altl validate`` settles the demonstrations a task file writes as written, ``at`` points included,
and warns of a step that settles outside what the simulated teacher accepts (docs/task-files.md)."""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner

from altl.cli.app import app
from altl.files.sessionfile import read_session
from tests.conftest import edited_sandwich

runner = CliRunner()
FIRST = "  - [large blue rectangle, small yellow triangle"
SECOND = "  - [large green rectangle, small yellow square, large red circle"


def _sandwich(folder: Path, old: str, new: str) -> Path:
    return edited_sandwich(folder, old, new, "s.yaml")


def _warnings(path: Path) -> str:
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 0, result.output
    out = result.output
    return " ".join(out[out.index("warning:"):].split()) if "warning:" in out else ""  # as one line, unwrapped


def test_a_later_demonstrations_at_far_outside_its_expectation_is_warned_of_and_is_what_a_run_learns(tmp_path):
    path = _sandwich(tmp_path, SECOND, SECOND.replace("small yellow square", "{object: small yellow square, "
                                                                            "at: [-480, 26.5]}"))
    warned = _warnings(path)
    assert "demonstrations[1]: cheese: the small yellow square, released at (-480.00, 26.50) as written, " \
           "settles at (-480" in warned, warned
    assert "the learner learns from where it settles" in warned
    # what the warning says is what a run does: the teacher gives it there, and it is recorded so
    result = runner.invoke(app, ["evaluate", str(path), "--demos", "2", "--record", str(tmp_path / "rec")])
    assert result.exit_code == 0, result.output
    [session] = (tmp_path / "rec").glob("*.mcap")
    [_, second] = read_session(session).by_topic("/altl/demonstration")
    assert second["steps"][1]["commanded"] == [-480.0, 26.5]
    assert abs(second["steps"][1]["settled"][0] + 480.0) < 1.0


def test_the_first_demonstrations_at_is_settled_as_written_too(tmp_path):
    path = _sandwich(tmp_path, FIRST, FIRST.replace("large blue rectangle", "{object: large blue rectangle, "
                                                                          "at: [60, 30]}"))
    warned = _warnings(path)
    assert "demonstrations[0]: bread (bottom): the large blue rectangle, released at (60.00, 30.00) as " \
           "written, settles at (60" in warned, warned


def test_an_at_inside_the_accepted_region_is_not_warned_of(tmp_path):
    path = _sandwich(tmp_path, SECOND, SECOND.replace("small yellow square", "{object: small yellow square, "
                                                                            "at: [0.5, 26.5]}"))
    assert "demonstrations[" not in _warnings(path)
