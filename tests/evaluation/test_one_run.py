"""One run has a mean but no sample sd (n − 1 = 0) and no interval of its mean: null, an empty cell, no bar."""

from __future__ import annotations

import csv
import json

import pytest
from typer.testing import CliRunner

from altl.cli.app import app

runner = CliRunner()


def test_a_summary_of_one_run_has_a_mean_and_a_max_but_no_sd():
    result = runner.invoke(app, ["evaluate", "sandwich", "--trials", "1", "--json", "-"])
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    row, run = doc["summary"][0], doc["runs"][0]
    assert row["answers"]["total"] == {"mean": run["queries"]["total"], "sd": None, "max": run["queries"]["total"]}
    stats = [row[k] for k in ("confidence", "executions", "bound_bits", "min_answers", "seconds")]
    stats += list(row["answers"].values())
    assert all(s["mean"] is not None and s["sd"] is None for s in stats)


def test_two_runs_have_an_sd():
    result = runner.invoke(app, ["evaluate", "sandwich", "--trials", "2", "--json", "-"])
    totals = [r["queries"]["total"] for r in json.loads(result.stdout)["runs"]]
    sd = json.loads(result.stdout)["summary"][0]["answers"]["total"]["sd"]
    assert sd == pytest.approx(abs(totals[0] - totals[1]) / 2 ** 0.5)


def test_the_plot_of_one_run_writes_no_interval_of_its_mean(tmp_path):
    pytest.importorskip("matplotlib")
    result = runner.invoke(app, ["evaluate", "sandwich", "--trials", "1", "--plot", str(tmp_path / "one.png")])
    assert result.exit_code == 0, result.output
    rows = [r for r in csv.DictReader((tmp_path / "one.csv").open()) if r["panel"] == "hypotheses"]
    assert rows and all(r["n"] == "1" and r["ci_low"] == r["ci_high"] == "" for r in rows)
    assert all(r["y"] == r["low"] == r["high"] for r in rows)  # the one run's own |V|
