"""What a reviewer asks of a figure: PDF on request, n and 95 % intervals, the data beside it."""

from __future__ import annotations

import csv

import numpy as np
import pytest
from typer.testing import CliRunner

from altl.cli.app import app
from altl.evaluation.plots import mean_interval

pytest.importorskip("matplotlib")
runner = CliRunner()


def test_the_mean_interval_is_students_t():
    # 1, 2, 3: mean 2, sd 1, t(0.975, 2) = 4.302653 (published tables): 2 ± 2.48414.
    assert mean_interval(np.array([1.0, 2.0, 3.0])) == pytest.approx((2 - 2.48414, 2 + 2.48414), abs=1e-4)
    assert mean_interval(np.array([5.0, np.nan])) == (5.0, 5.0)


def test_plot_as_pdf_with_intervals_and_runs_in_the_data(tmp_path):
    figure = tmp_path / "fig.pdf"
    result = runner.invoke(app, ["evaluate", "sandwich", "--trials", "6", "--noise", "0,0.2", "--plot", str(figure)])
    assert result.exit_code == 0, result.output
    assert figure.read_bytes().startswith(b"%PDF")
    rows = list(csv.DictReader((tmp_path / "fig.csv").open()))
    hypotheses = [r for r in rows if r["panel"] == "hypotheses"]
    assert hypotheses and all(int(r["n"]) == 6 for r in hypotheses)
    for r in hypotheses:
        assert float(r["ci_low"]) <= float(r["y"]) <= float(r["ci_high"])
    spread = [r for r in hypotheses if float(r["ci_high"]) > float(r["ci_low"])]
    assert spread  # six different runs do not all shrink |V| alike
    correct = [r for r in rows if r["panel"] == "correct"]
    assert correct and all((r["ci_low"], r["ci_high"]) == (r["low"], r["high"]) for r in correct)
