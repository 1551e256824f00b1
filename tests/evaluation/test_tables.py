"""The tidy tables: ``altl evaluate --csv/--queries-csv`` read back with pandas, against the docs."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

from altl.cli.app import app
from altl.evaluation.tables import QUERY_COLUMNS, RUN_COLUMNS, run_row

runner = CliRunner()
DOCS = Path(__file__).resolve().parents[2] / "docs" / "evaluate.md"


def _documented(heading: str) -> list[str]:
    """The column names of the docs table under ``heading`` (first cell of each row, in backticks)."""
    section = DOCS.read_text().split(heading, 1)[1].split("\n#", 1)[0]
    names: list[str] = []
    for line in section.splitlines():
        if line.startswith("| `"):
            names += re.findall(r"`([a-zA-Z_]+)`", line.split("|")[1])
    return names


@pytest.fixture(scope="module")
def tables(tmp_path_factory):
    d = tmp_path_factory.mktemp("tables")
    result = runner.invoke(app, ["evaluate", "sandwich", "--trials", "20", "--seed", "4", "--csv", str(d / "runs.csv"),
                                 "--queries-csv", str(d / "q.csv"), "--json", str(d / "runs.json")])
    assert result.exit_code == 0, result.output
    return pd.read_csv(d / "runs.csv"), pd.read_csv(d / "q.csv"), json.loads((d / "runs.json").read_text())["runs"]


def test_one_row_per_run_with_the_documented_columns(tables):
    runs, _, as_json = tables
    assert len(runs) == 20 and list(runs["trial"]) == list(range(20))
    assert list(runs.columns) == _documented("### The run table")
    assert runs["converged"].dtype == bool and runs["converged"].all()
    assert runs["teacher"].eq("oracle").all() and runs["teacher_id"].isna().all()
    assert (runs["min_answers"] <= runs["answers_label"] + runs["answers_feature"]).all()  # never above the answers
    # The flat columns say what the nested JSON says.
    assert list(runs["answers_total"]) == [r["queries"]["total"] for r in as_json]
    assert list(runs["executions"]) == [r["executions"] for r in as_json]


def test_one_row_per_question_with_the_documented_columns(tables):
    runs, questions, _ = tables
    assert list(questions.columns) == _documented("### The question table")
    asked = questions.groupby(["trial", "kind"]).size().unstack(fill_value=0)
    for kind in ("demo", "label", "feature", "location"):
        assert list(asked[kind]) == list(runs[f"answers_{kind}"]), kind
    criteria = questions[questions["kind"].isin(["label", "feature"])]
    assert (criteria["V_after"] <= criteria["V_before"]).all() and (criteria["gain"] > 0).all()
    first = questions[questions["trial"] == 0].iloc[0]
    assert first["kind"] == "demo" and first["V_before"] == 28  # the sandwich after one demonstration


def test_min_answers_is_read_where_the_run_has_it():
    run = {"queries": {"demo": 0, "label": 1, "feature": 0, "location": 1, "total": 2}, "demos": 1,
           "converged": True, "correct": True, "stopped_by": "converged", "executions": 1, "min_answers": 3}
    assert run_row(run)["min_answers"] == 3
    assert set(RUN_COLUMNS) >= set(run_row(run)) and "response_seconds" in QUERY_COLUMNS


def test_same_seed_same_tables(tmp_path, tables):
    runs, questions, _ = tables
    result = runner.invoke(app, ["evaluate", "sandwich", "--trials", "20", "--seed", "4", "--csv",
                                 str(tmp_path / "r.csv"), "--queries-csv", str(tmp_path / "q.csv")])
    assert result.exit_code == 0, result.output
    pd.testing.assert_frame_equal(pd.read_csv(tmp_path / "r.csv").drop(columns="seconds"),
                                  runs.drop(columns="seconds"))
    pd.testing.assert_frame_equal(pd.read_csv(tmp_path / "q.csv"), questions)


def test_an_unwritable_table_fails_before_any_trial(tmp_path):
    (tmp_path / "file").write_text("")
    result = runner.invoke(app, ["evaluate", "sandwich", "--csv", str(tmp_path / "file" / "runs.csv")])
    assert result.exit_code == 2 and "--csv" in result.output
