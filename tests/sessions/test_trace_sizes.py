"""A question's ``|V|`` is the size as it was asked: with ``per-action``, each answer of an execution
starts from where the last one left it, not from the start of the iteration."""

from __future__ import annotations

import csv
import io
import json

import pandas as pd
from typer.testing import CliRunner

from altl.cli.app import app
from altl.files.sessionfile import read_session

runner = CliRunner()
CRITERIA = ("label", "feature")


def _sizes_before_each_criteria_answer(path: str) -> list[int]:
    """|V| before each label or feature answer, from the session file alone: the iteration's ``V``,
    then each ``/altl/update``'s change to its action's version space."""
    sizes, total = [], 0
    for topic, message in read_session(path).messages:
        if topic == "/altl/iteration":
            total = message["V"]
        elif topic == "/altl/update":
            if message["cause"] in CRITERIA:
                sizes.append(total)
            total += message["size_after"] - message["size_before"]
    return sizes


def test_each_answer_has_the_size_it_was_asked_at_in_the_question_table_and_the_trace(tmp_path):
    result = runner.invoke(app, ["evaluate", "sandwich", "coffee", "--trials", "3", "--strategy", "per-action,paper",
                                 "--record", str(tmp_path / "rec"), "--json", str(tmp_path / "runs.json"),
                                 "--queries-csv", str(tmp_path / "q.csv")])
    assert result.exit_code == 0, result.output
    questions = pd.read_csv(tmp_path / "q.csv")
    runs = json.loads((tmp_path / "runs.json").read_text())["runs"]
    assert len(runs) == 12
    for run in runs:
        truth = _sizes_before_each_criteria_answer(run["session_file"])
        assert truth, run["session_file"]
        traced = [e["V"] for e in run["trace"] if e["query"] and e["query"]["kind"] in CRITERIA]
        assert traced == truth, run["session_file"]
        mine = questions[(questions["task"] == run["task"]) & (questions["strategy"] == run["strategy"])
                         & (questions["trial"] == run["trial"]) & questions["kind"].isin(CRITERIA)]
        assert list(mine["V_before"]) == truth, run["session_file"]


def test_the_four_answers_of_the_first_per_action_execution_count_down_one_by_one():
    result = runner.invoke(app, ["evaluate", "sandwich", "--strategy", "per-action", "--queries-csv", "-"])
    assert result.exit_code == 0, result.output
    rows = csv.DictReader(io.StringIO(result.stdout))
    first = [(int(r["V_before"]), int(r["V_after"])) for r in rows if r["execution"] == "1" and r["kind"] in CRITERIA]
    assert first == [(12, 11), (11, 10), (10, 9), (9, 8)]  # it said (12, 11), (12, 10), (12, 9), (12, 8)
