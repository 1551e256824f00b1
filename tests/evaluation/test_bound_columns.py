"""The bound columns count what the criteria answers were asked with, not what came after them."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from altl.cli.app import app

runner = CliRunner()


def _criteria_answers(run: dict) -> list:
    asked = [t for t in run["trace"] if t["query"] and t["query"]["kind"] in ("label", "feature")]
    return [(t["query"], t["answer"]) for t in asked]


def test_a_checking_demonstration_after_the_last_answer_leaves_the_bounds_alone(tmp_path):
    out = tmp_path / "runs.json"
    r = runner.invoke(app, ["evaluate", "coffee", "--scene", "random", "--trials", "6", "--recovery", "none,verify",
                            "--json", str(out)])
    assert r.exit_code == 0, r.output
    runs = json.loads(out.read_text())["runs"]
    by_trial: dict[int, dict[str, dict]] = {}
    for run in runs:
        by_trial.setdefault(run["trial"], {})[run["recovery"]] = run
    assert len(by_trial) == 6
    for trial, pair in by_trial.items():
        none, verify = pair["none"], pair["verify"]
        # A truthful teacher: the same questions and answers under both rules, and verify's check on top.
        assert _criteria_answers(none) == _criteria_answers(verify), trial
        assert verify["queries"]["demo"] > none["queries"]["demo"], trial
        for field in ("bound_bits", "min_answers", "efficiency", "answers_over_min"):
            assert verify[field] == none[field], (trial, field)
    summary = {s["recovery"]: s for s in json.loads(out.read_text())["summary"]}
    assert summary["verify"]["noisy_bound"] == summary["none"]["noisy_bound"]


def test_the_details_name_bound_bits_the_bits_and_no_bound():
    # bound_bits bounds the mean answers only over truths drawn from the hypotheses: not these runs'
    r = runner.invoke(app, ["evaluate", "coffee", "--scene", "random", "--trials", "2"], env={"COLUMNS": "80"})
    assert r.exit_code == 0, r.output
    head = next(line.split() for line in r.output.splitlines() if "execs" in line.split())
    assert head[head.index("execs") + 1:head.index("execs") + 3] == ["bits", "bits/ans"]
    assert "bound" not in r.output
