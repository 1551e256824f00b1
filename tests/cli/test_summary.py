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
