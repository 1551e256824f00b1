"""The evaluate summary reads at 80 columns: headline columns whole, details in a second table."""

from __future__ import annotations

from typer.testing import CliRunner

from altl.cli import app


def test_summary_headline_columns_are_whole_at_80_columns():
    result = CliRunner().invoke(
        app, ["evaluate", "--scene", "random", "--trials", "3", "--noise", "0,0.1", "--recovery", "none,verify"],
        env={"COLUMNS": "80"},
    )
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert all(len(line) <= 80 for line in lines)
    header = next(line for line in lines if " task " in line)
    for column in ("task", "strategy", "noise", "runs", "correct", "answers"):
        assert f" {column}" in header
    rows = [line for line in lines if "serve-coffee" in line or "make-sandwich" in line]
    assert len(rows) == 2 * 4  # (0 none) + (0 verify) + (0.1 none) + (0.1 verify), per task
    assert not any("…" in line for line in rows)
    assert any("0.1 verify" in line and "%" in line for line in rows)
    details = lines[lines.index(next(line for line in lines if line.startswith("details"))) :]
    assert any("bits/ans" in line and "wrong" in line for line in details)
    assert any(line.strip().startswith("#") and "hellinger" in line for line in details)


def test_two_recovery_rules_without_noise_are_told_apart_in_the_headline():
    result = CliRunner().invoke(app, ["evaluate", "sandwich", "--trials", "2", "--recovery", "rebuild,verify"],
                                env={"COLUMNS": "80"})
    assert result.exit_code == 0, result.output
    rows = [line.split() for line in result.stdout.splitlines() if "make-sandwich" in line]
    assert [row[3:5] for row in rows] == [["0", "2"], ["0", "verify"]]  # the noise column: 0, and 0 verify


def test_runs_that_ended_sure_and_wrong_without_noise_are_shown_in_the_wrong_column(tmp_path):
    # A learner that takes its own picks as examples (update_threshold below 1) can learn the wrong criteria
    # from a perfect teacher: the summary must show it, as it does under noise
    import json

    out = tmp_path / "runs.json"
    result = CliRunner().invoke(app, ["evaluate", "lunch", "--scene", "random", "--trials", "4", "--set",
                                          "update_threshold=0.3", "--json", str(out)], env={"COLUMNS": "100"})
    assert result.exit_code == 0, result.output
    runs = json.loads(out.read_text())["runs"]
    wrong = sum(r["converged"] and not r["correct"] for r in runs)
    assert wrong, "this seed's runs must include one that converged on the wrong criteria"
    header = next(line for line in result.stdout.splitlines() if " wrong " in line)
    row = result.stdout.splitlines()[result.stdout.splitlines().index(header) + 2].split()
    assert row[header.split().index("wrong")] == f"{100 * wrong / len(runs):.0f}%"
    clean = CliRunner().invoke(app, ["evaluate", "lunch", "--scene", "random", "--trials", "4"],
                               env={"COLUMNS": "100"})
    assert clean.exit_code == 0 and " wrong " not in clean.stdout  # the default learner's runs are all right
