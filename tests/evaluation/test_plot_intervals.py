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
    assert np.isnan(mean_interval(np.array([5.0, np.nan]))).all()  # one value: no sd, no interval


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


def _hypotheses_rows(data) -> list[dict[str, str]]:  # noqa: ANN001 - a path
    return [r for r in csv.DictReader(data.open()) if r["panel"] == "hypotheses"]


def _bars(ax) -> list[np.ndarray]:  # noqa: ANN001 - a matplotlib Axes
    """The segments of the panel's error bars, one (2, 2) array [[x, low], [x, high]] per bar."""
    from matplotlib.collections import LineCollection

    return [np.asarray(seg) for c in ax.collections if isinstance(c, LineCollection) for seg in c.get_segments()]


def test_no_interval_of_the_hypotheses_reaches_below_one_hypothesis_per_action(tmp_path):
    import json

    from altl.evaluation.plots import load_pyplot, runs_figure

    figure, runs = tmp_path / "v.png", tmp_path / "v.json"
    result = runner.invoke(app, ["evaluate", "lunch", "--scene", "random", "--trials", "20", "--plot", str(figure),
                                 "--json", str(runs)])
    assert result.exit_code == 0, result.output
    rows = _hypotheses_rows(tmp_path / "v.csv")
    assert float(rows[-1]["y"]) == 4  # every run ends with one hypothesis for each of pack-lunch's four actions
    assert all(float(r["ci_low"]) >= 4 for r in rows), [(r["x"], r["ci_low"]) for r in rows]
    assert any(float(r["ci_low"]) == 4 < float(r["y"]) for r in rows)  # the spread of these runs does reach it
    fig, _ = runs_figure(json.loads(runs.read_text())["runs"])
    try:
        bars = _bars(fig.axes[0])
        assert bars and min(seg[:, 1].min() for seg in bars) >= 4  # drawn so too (they went down to 1)
    finally:
        load_pyplot().close(fig)


def test_two_rules_with_the_same_curve_are_both_in_sight(tmp_path):
    import json

    from altl.evaluation.plots import load_pyplot, runs_figure

    runs = tmp_path / "r.json"
    result = runner.invoke(app, ["evaluate", "sandwich", "--scene", "random", "--trials", "4", "--recovery",
                                 "none,verify", "--plot", str(tmp_path / "r.png"), "--json", str(runs)])
    assert result.exit_code == 0, result.output
    rows = _hypotheses_rows(tmp_path / "r.csv")
    curves = {rule: [r["y"] for r in rows if r["recovery"] == rule] for rule in ("none", "verify")}
    assert curves["none"] == curves["verify"]  # without noise verify's check comes after the last answer
    fig, _ = runs_figure(json.loads(runs.read_text())["runs"])
    try:
        ax = fig.axes[0]
        lines, labels = ax.get_legend_handles_labels()
        assert labels[1].endswith("the same curve as paper, none")
        assert lines[0].get_linestyle() != lines[1].get_linestyle()  # the one on top leaves the other in sight
        xs = [seg[0, 0] for seg in _bars(ax)]
        assert len(set(xs)) == len(xs)  # no bar hides another
    finally:
        load_pyplot().close(fig)
