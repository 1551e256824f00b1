"""The command line as a user runs it: CliRunner for most, one real subprocess."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from typer.testing import CliRunner

from altl.cli.app import app

runner = CliRunner()


def test_evaluate_without_arguments_runs_every_bundled_task_on_the_paper_scene():
    result = runner.invoke(app, ["evaluate"], env={"COLUMNS": "140"})
    assert result.exit_code == 0, result.output
    assert "make-sandwich" in result.output and "serve-coffee" in result.output
    assert "296" in result.output and "222" in result.output
    assert "<Demo, confidence 0.5714>" in result.output


def test_evaluate_json_to_stdout_has_the_design_fields():
    result = runner.invoke(app, ["evaluate", "coffee", "--trials", "2", "--json", "-"])
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    assert set(doc) == {"altl_version", "runs", "summary"}
    run = doc["runs"][0]
    for key in ("task", "strategy", "noise", "scene", "seed", "trial", "converged", "correct", "queries",
                "executions", "version_space", "trace", "learned", "bound_bits", "seconds"):
        assert key in run
    assert set(run["queries"]) == {"demo", "label", "feature", "location", "total"}
    assert run["version_space"][:3] == [222, 21, 9] and run["version_space"][-1] == 3
    assert run["trace"][-1]["query"] is None
    assert {t["trial"] for t in doc["runs"]} == {0, 1}
    assert doc["summary"][0]["runs"] == 2


def test_evaluate_same_seed_gives_the_same_runs():
    def runs(seed):
        r = runner.invoke(app, ["evaluate", "sandwich", "--scene", "random", "--trials", "3", "--seed", str(seed),
                                "--json", "-"])
        assert r.exit_code == 0, r.output
        out = json.loads(r.stdout)["runs"]
        for run in out:
            run.pop("seconds"), run.pop("physics_seconds")
        return out

    assert runs(5) == runs(5)
    assert runs(5) != runs(6)


def test_unknown_scene_is_one_clear_line_and_exit_2():
    result = runner.invoke(app, ["evaluate", "sandwich", "--scene", "kitchen"])
    assert result.exit_code == 2
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1 and "kitchen" in lines[0] and "paper" in lines[0]
    assert "Traceback" not in result.output


def test_bad_option_value_and_unknown_strategy_exit_2():
    r1 = runner.invoke(app, ["evaluate", "--set", "confidence_threshold=2"])
    assert r1.exit_code == 2 and "confidence_threshold" in r1.output
    r2 = runner.invoke(app, ["evaluate", "--strategy", "clever"])
    assert r2.exit_code == 2 and "clever" in r2.output and "paper" in r2.output
    r3 = runner.invoke(app, ["evaluate", "--noise", "1.5"])
    assert r3.exit_code == 2 and "--noise" in r3.output


def test_missing_task_file_exits_2():
    result = runner.invoke(app, ["evaluate", "no-such-task.yaml"])
    assert result.exit_code == 2 and "no-such-task" in result.output


def test_validate_reports_where_the_stack_settles(tmp_path):
    result = runner.invoke(app, ["validate", "tasks/sandwich.yaml", "tasks/domains/blocks.yaml"],
                           env={"COLUMNS": "140"})
    assert result.exit_code == 0, result.output
    assert "bread (bottom)" in result.output and "22.96" in result.output
    assert "warning" not in result.output


def test_validate_warns_when_an_expectation_is_far_from_the_settled_stack(tmp_path):
    text = Path("tasks/coffee.yaml").read_text().replace("mean: [0.0, 29.40]", "mean: [0.0, 32.0]")
    (tmp_path / "domains").mkdir()
    (tmp_path / "domains" / "blocks.yaml").write_text(Path("tasks/domains/blocks.yaml").read_text())
    (tmp_path / "far.yaml").write_text(text)
    result = runner.invoke(app, ["validate", str(tmp_path / "far.yaml")], env={"COLUMNS": "160"})
    assert result.exit_code == 0, result.output
    assert "warning: coffee" in result.output and "1.3 std" in result.output


def test_validate_bad_file_names_file_line_and_field(tmp_path):
    bad = tmp_path / "bad.yaml"
    (tmp_path / "domains").mkdir()
    (tmp_path / "domains" / "blocks.yaml").write_text(Path("tasks/domains/blocks.yaml").read_text())
    text = Path("tasks/sandwich.yaml").read_text()
    bad.write_text(text.replace("criteria: {color: yellow", "criteria: {colour: yellow"))
    result = runner.invoke(app, ["validate", str(bad)])
    assert result.exit_code == 2
    assert f"{bad}:" in result.output and "colour" in result.output and "unknown attribute" in result.output
    assert "Traceback" not in result.output


def test_show_draws_the_goal_and_the_ground_truth():
    result = runner.invoke(app, ["show", "coffee"], env={"COLUMNS": "120"})
    assert result.exit_code == 0, result.output
    for word in ("saucer", "cup", "coffee", "shape: square", "small blue triangle"):
        assert word in result.output
    assert "parked beside the stack:" in result.output and "pick by" not in result.output  # show takes no input


def test_show_random_scene_and_unknown_scene():
    assert runner.invoke(app, ["show", "sandwich", "--scene", "random", "--seed", "3"]).exit_code == 0
    result = runner.invoke(app, ["show", "sandwich", "--scene", "nope"])
    assert result.exit_code == 2 and "nope" in result.output


def test_real_subprocess_evaluate_json():
    proc = subprocess.run([sys.executable, "-m", "altl", "evaluate", "coffee", "--json", "-"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    run = json.loads(proc.stdout)["runs"][0]
    assert run["correct"] and run["version_space"][0] == 222


def test_version_and_help():
    assert runner.invoke(app, ["--version"]).output.startswith("altl ")
    out = runner.invoke(app, ["teach", "--help"], env={"COLUMNS": "120"}).output
    assert "stdin" in out and "--scene" in out


def test_validate_counts_the_empty_conjunction_when_the_task_allows_it(tmp_path):
    (tmp_path / "one.yaml").write_text("name: one\nattributes: {kind: [block, ball]}\n"
                                       "tiles: {by: kind, block: {width: 10, thickness: 3}, ball: {width: 6, "
                                       "thickness: 3}}\ntable: {surface: 0}\n")
    task = ("name: {name}\ndomain: one.yaml\n{options}actions:\n  - {{label: only, criteria: {criteria}, "
            "expectations: {{mean: [0, 1.5], std: [3, 1]}}}}\n")
    (tmp_path / "any.yaml").write_text(task.format(name="any", options="options: {allow_empty: true}\n",
                                                   criteria="{}"))
    (tmp_path / "some.yaml").write_text(task.format(name="some", options="", criteria="{kind: ball}"))
    # {}, {kind: block}, {kind: ball} with the empty conjunction; without it the last two
    assert "hypotheses per action: 3" in runner.invoke(app, ["validate", str(tmp_path / "any.yaml")]).output
    assert "hypotheses per action: 2" in runner.invoke(app, ["validate", str(tmp_path / "some.yaml")]).output


def test_the_tables_of_one_trial_over_a_grid_say_which_cell_each_is():
    result = CliRunner().invoke(app, ["evaluate", "coffee", "--noise", "0,0.2", "--recovery", "none,verify"],
                                env={"COLUMNS": "120"})
    assert result.exit_code == 0, result.output
    titles = [line.strip() for line in result.output.splitlines() if line.startswith("serve-coffee —")]
    assert titles == [f"serve-coffee — paper{n}, recovery {r}, scene paper, seed 0, trial 0"
                      for n in ("", ", noise 0.2") for r in ("none", "verify")]
