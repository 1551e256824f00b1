"""A question row names its run: ``run`` and ``session_file`` tie the question table to the run table
even when two runs share every other key, and the merge the docs show gives one row per question."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

from altl.cli.app import app

runner = CliRunner()
ROOT = Path(__file__).resolve().parents[2]
# The answers of the tester's two sessions: the two demonstrations step by step, then the questions.
ANSWERS = "\n" * 8 + "y\ny\ny\nn\ny\ny\ny\nn\ny\ny\ny\ny\ny\ny\n"


def _doc_block(page: str, needle: str) -> str:
    blocks = re.findall(r"^```python\n(.*?)^```", (ROOT / "docs" / page).read_text(), flags=re.S | re.M)
    return next(b for b in blocks if needle in b)


def _run_doc_block(page: str, needle: str, folder: Path, monkeypatch: pytest.MonkeyPatch) -> dict[str, object]:
    """Run the page's python block that holds ``needle`` in ``folder``, where its CSV files are."""
    monkeypatch.chdir(folder)
    namespace: dict[str, object] = {"__name__": "doc"}
    exec(compile(_doc_block(page, needle), page, "exec"), namespace)  # noqa: S102 - the doc's own code
    return namespace


def test_run_ties_each_question_row_to_its_run_row_and_json_run_and_the_documented_merge_keeps_them(
        tmp_path, monkeypatch):
    result = runner.invoke(app, ["evaluate", "sandwich", "coffee", "--trials", "2", "--strategy", "paper,random",
                                 "--csv", str(tmp_path / "runs.csv"), "--queries-csv", str(tmp_path / "q.csv"),
                                 "--json", str(tmp_path / "runs.json")])
    assert result.exit_code == 0, result.output
    runs, questions = pd.read_csv(tmp_path / "runs.csv"), pd.read_csv(tmp_path / "q.csv")
    as_json = json.loads((tmp_path / "runs.json").read_text())["runs"]
    assert list(runs["run"]) == list(range(8)) and runs["session_file"].isna().all()  # no --record: no file
    for k, run in enumerate(as_json):  # run k is the JSON's runs[k], its row and its questions
        mine = questions[questions["run"] == k]
        assert len(mine) == run["queries"]["total"]
        assert {(t, s, n) for t, s, n in zip(mine["task"], mine["strategy"], mine["trial"], strict=True)} == {
            (run["task"], run["strategy"], run["trial"])}
    merged = _run_doc_block("evaluate.md", "runs.merge", tmp_path, monkeypatch)["per_question"]
    assert isinstance(merged, pd.DataFrame) and len(merged) == len(questions)
    assert list(merged["answers_total"].groupby(merged["run"]).size()) == list(runs["answers_total"])


def test_a_recorded_run_names_its_session_file_in_every_question_row(tmp_path):
    result = runner.invoke(app, ["evaluate", "coffee", "--trials", "2", "--record", str(tmp_path / "rec"),
                                 "--csv", str(tmp_path / "runs.csv"), "--queries-csv", str(tmp_path / "q.csv")])
    assert result.exit_code == 0, result.output
    runs, questions = pd.read_csv(tmp_path / "runs.csv"), pd.read_csv(tmp_path / "q.csv")
    files = sorted(str(p) for p in (tmp_path / "rec").glob("*.mcap"))
    assert sorted(runs["session_file"]) == files
    for _, run in runs.iterrows():
        mine = questions[questions["run"] == run["run"]]
        assert len(mine) == run["answers_total"] and (mine["session_file"] == run["session_file"]).all()


def test_one_participants_two_sessions_export_to_tables_that_merge_one_row_per_answer(tmp_path, monkeypatch):
    study = tmp_path / "study"
    for name, more in (("P01-a", []), ("P01-b", ["--demos", "2"])):
        result = runner.invoke(app, ["teach", "sandwich", "--scene", "paper", "--seed", "0", "--teacher-id", "P01",
                                     *more, "--out", str(study / f"{name}.mcap")], input=ANSWERS)
        assert result.exit_code == 0, result.output
    files = [str(study / "P01-a.mcap"), str(study / "P01-b.mcap")]
    result = runner.invoke(app, ["export", *files, "--csv", str(tmp_path / "sessions.csv"),
                                 "--queries-csv", str(tmp_path / "answers.csv")])
    assert result.exit_code == 0, result.output
    sessions, answers = pd.read_csv(tmp_path / "sessions.csv"), pd.read_csv(tmp_path / "answers.csv")
    assert list(sessions["session_file"]) == files and list(sessions["run"]) == [0, 1]
    assert len(answers) == 19  # 10 answers of the first session (its demonstration query too), 9 of the second
    assert list(answers.groupby("session_file").size()) == [10, 9]
    assert list(answers.groupby("run").size()) == [10, 9]
    merged = _run_doc_block("user-studies.md", "sessions.merge", tmp_path, monkeypatch)["per_answer"]
    assert isinstance(merged, pd.DataFrame) and len(merged) == 19
    assert list(merged.groupby("session_file")["demos"].first()) == [1, 2]  # each answer with its own session
