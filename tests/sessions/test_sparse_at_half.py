"""The sparse prior weighs demonstrations at ρ = 1/2 too; sessions recorded before that replay as made."""

from __future__ import annotations

import json
from pathlib import Path

from typer.testing import CliRunner

from altl.cli.app import app

runner = CliRunner()
NOISY = ["sandwich", "--scene", "random", "--trials", "10", "--teacher-error", "0.1"]


def _evaluate(tmp_path: Path, name: str, *extra: str) -> list[dict]:
    out = tmp_path / f"{name}.json"
    result = runner.invoke(app, ["evaluate", *NOISY, *extra, "--json", str(out)])
    assert result.exit_code == 0, result.output
    return json.loads(out.read_text())["runs"]


def _decisions(run: dict) -> list:
    return [(row["action"], row["query"], row["answer"]) for row in run["trace"]]


def test_the_sparse_prior_does_not_jump_to_the_uniform_one_where_rho_reaches_one_half(tmp_path):
    # sandwich has 3 attributes: μ = 1.5 gives ρ = 1/2 exactly, μ = 1.4999 just below it
    at_half = _evaluate(tmp_path, "half", "--set", "criteria_prior=sparse", "--set", "prior_mean_attributes=1.5")
    below = _evaluate(tmp_path, "below", "--set", "criteria_prior=sparse", "--set", "prior_mean_attributes=1.4999")
    uniform = _evaluate(tmp_path, "uniform")
    assert [_decisions(r) for r in at_half] == [_decisions(r) for r in below]
    for a, b in zip(at_half, below, strict=True):
        assert abs(a["confidence"] - b["confidence"]) < 1e-4
    assert [_decisions(r) for r in at_half] != [_decisions(r) for r in uniform]


def test_a_sparse_session_recorded_before_the_option_replays_with_the_uniform_weights(tmp_path, without_option):
    for rule in ("uniform", "likelihood"):
        result = runner.invoke(app, ["evaluate", "sandwich", "--scene", "random", "--trials", "3", "--teacher-error",
                                     "0.1", "--set", "criteria_prior=sparse", "--set", f"sparse_at_half={rule}",
                                     "--record", str(tmp_path / rule), "--json", str(tmp_path / f"{rule}.json")])
        assert result.exit_code == 0, result.output
    old = sorted((tmp_path / "uniform").glob("*.mcap"))
    new = sorted((tmp_path / "likelihood").glob("*.mcap"))
    assert len(old) == len(new) == 3
    differs = 0
    for k, path in enumerate(old):
        legacy = tmp_path / f"legacy{k}.mcap"
        without_option(path, legacy, "sparse_at_half")
        replayed = runner.invoke(app, ["replay", str(legacy), "--json"])
        assert replayed.exit_code == 0, replayed.output
        assert json.loads(replayed.stdout)["replay"]["matches"]
        stripped = tmp_path / f"stripped{k}.mcap"
        without_option(new[k], stripped, "sparse_at_half")
        differs += runner.invoke(app, ["replay", str(stripped)]).exit_code == 1
    assert differs > 0  # the option matters: today's sessions replayed with the old rule diverge
