"""``altl evaluate --teacher-error``: a grid beside --noise, in the runs, the summary and the plot data."""

from __future__ import annotations

import csv
import json

from typer.testing import CliRunner

from altl.cli import app
from altl.core.options import Options


def test_teacher_error_runs_a_grid_beside_noise(tmp_path):
    out, fig = tmp_path / "g.json", tmp_path / "g.png"
    result = CliRunner().invoke(app, ["evaluate", "coffee", "--scene", "random", "--trials", "3", "--noise", "0,0.1",
                                      "--teacher-error", "0,0.1", "--json", str(out), "--plot", str(fig)])
    assert result.exit_code == 0, result.output
    doc = json.loads(out.read_text())
    cells = {(r["noise"], r["teacher_error"]) for r in doc["runs"]}
    assert cells == {(0.0, 0.0), (0.0, 0.1), (0.1, 0.0), (0.1, 0.1)}
    assert len(doc["runs"]) == 4 * 3
    for r in doc["runs"]:
        assert 0.0 <= r["confidence"] <= 1.0
        if r["teacher_error"] > 0:
            assert r["stopped_by"] in ("confident", "max-iterations")
        else:
            assert r["stopped_by"] == "converged" or r["noise"] > 0
    rows = {(s["noise"], s["teacher_error"]): s for s in doc["summary"]}
    assert set(rows) == cells
    clean = rows[(0.0, 0.1)]
    assert clean["correct"] == 1.0 and clean["confidence"]["mean"] >= Options().stop_confidence
    # The noisy-channel bound: bits needed over what one answer can carry (1 − H2(0.1) = 0.531).
    assert rows[(0.1, 0.1)]["noisy_bound"]["mean"] > rows[(0.0, 0.1)]["noisy_bound"]["mean"]
    plotted = list(csv.DictReader(fig.with_suffix(".csv").open()))
    assert {(float(r["noise"]), float(r["teacher_error"])) for r in plotted if r["panel"] == "correct"} == cells


def test_a_teacher_error_of_one_half_is_refused_in_one_line():
    result = CliRunner().invoke(app, ["evaluate", "--teacher-error", "0.5"])
    assert result.exit_code == 2
    assert "--teacher-error: 0.5 is not a probability in [0, 0.5)" in result.stderr


def test_runs_that_stop_sure_enough_are_not_warned_about_but_runs_stopped_unsure_are():
    runner = CliRunner()
    sure = runner.invoke(app, ["evaluate", "coffee", "--scene", "random", "--trials", "3", "--teacher-error", "0.1"])
    assert sure.exit_code == 0, sure.output
    assert "did not converge" not in sure.output  # every run stopped 'confident', as designed
    # the same learner cut off after one iteration: unsure, and said so
    cut = runner.invoke(app, ["evaluate", "coffee", "--scene", "random", "--trials", "3", "--teacher-error", "0.1",
                              "--set", "max_iterations=1"])
    assert cut.exit_code == 0, cut.output
    assert "3 of 3 runs did not converge" in cut.output
