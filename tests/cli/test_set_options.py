"""``--set NAME=VALUE`` through the real CLI: the value in force reaches the run, a bad one states the range."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from altl.cli.app import app

runner = CliRunner()
ROOT = Path(__file__).resolve().parents[2]


def _scene_sizes(tmp_path, *sets: str) -> list[int]:
    out = tmp_path / "out.json"
    args = ["evaluate", "sandwich", "--scene", "random", "--trials", "3", "--json", str(out)]
    result = runner.invoke(app, [*args, *(a for s in sets for a in ("--set", s))])
    assert result.exit_code == 0, result.output
    return [len(run["scene_objects"]) for run in json.loads(out.read_text())["runs"]]


def test_set_scene_objects_draws_that_many_objects_per_random_scene(tmp_path):
    assert _scene_sizes(tmp_path, "scene_objects=8") == [8, 8, 8]


def test_random_scenes_default_to_one_object_per_action(tmp_path):
    assert _scene_sizes(tmp_path) == [4, 4, 4]  # the sandwich has four actions


@pytest.mark.parametrize(
    ("setting", "message"),
    [
        ("confidence_threshold=1.5", "--set confidence_threshold: must be between 0 and 1, got 1.5"),
        ("scene_objects=-1", "--set scene_objects: must be at least 0, got -1"),
        ("max_iterations=0", "--set max_iterations: must be at least 1, got 0"),
        ("accept_radius=0", "--set accept_radius: must be above 0 and at most 100, got 0"),
        ("allow_empty=yes", "--set allow_empty: expected true or false, got 'yes'"),
        ("location_prior_std=[1]", "--set location_prior_std: expected a list of two numbers [x, z], got 1 items"),
        ("location_prior_std=[1e-9,1e-9]", "--set location_prior_std[0]: must be between 0.01 and 100, got 1e-9"),
        ("location_prior_std=[1,0.001]", "--set location_prior_std[1]: must be between 0.01 and 100, got 0.001"),
        ("confidence=0.5", "--set confidence: unknown option (expected confidence_threshold, "),
        ("=0.5", "--set: expected NAME=VALUE, got '=0.5'"),
    ],
)
def test_a_bad_set_value_is_one_line_stating_what_is_allowed(setting, message):
    result = runner.invoke(app, ["evaluate", "sandwich", "--set", setting])
    assert result.exit_code == 2
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1 and message in lines[0], result.output
    assert "Traceback" not in result.output


def test_turning_allow_empty_off_for_a_task_with_empty_criteria_is_refused(tmp_path):
    domain = tmp_path / "one.yaml"
    domain.write_text("name: one\nattributes: {size: [small, large]}\n"
                      "tiles: {by: size, small: {width: 8, thickness: 3}, large: {width: 12, thickness: 4}}\n"
                      "table: {surface: 21}\n")
    task = tmp_path / "task.yaml"
    task.write_text("name: any-top\ndomain: one.yaml\noptions: {allow_empty: true}\nactions:\n"
                    "  - {label: bottom, criteria: {size: large}, expectations: {mean: [0, 23], std: [5, 2]}}\n"
                    "  - {label: top, criteria: {}, expectations: {mean: [0, 27], std: [5, 2]}}\n")
    assert runner.invoke(app, ["evaluate", str(task), "--trials", "1"]).exit_code == 0
    for command in (["evaluate", str(task), "--trials", "1"], ["teach", str(task), "--out", str(tmp_path / "s.mcap")]):
        result = runner.invoke(app, [*command, "--set", "allow_empty=false"], input="")
        assert result.exit_code == 2, result.output
        assert result.output.strip() == (f"altl: error: {task.resolve()}: actions[1].criteria: empty criteria accept "
                                         "any object, which the learner can learn only with allow_empty true; the "
                                         "options given turn it off")
    assert not (tmp_path / "s.mcap").exists()


def test_a_location_floor_below_a_tenth_of_a_millimetre_is_refused_where_it_is_written(tmp_path):
    # below 0.01 cm the floor is lost in rounding beside the sample covariance: evaluate (either query
    # rule) and a task file's options are refused before any run, naming the range
    for extra in ([], ["--set", "location_query=ray"]):
        result = runner.invoke(app, ["evaluate", "sandwich", "--set", "location_prior_std=[1e-9,1e-9]", *extra])
        assert result.exit_code == 2, result.output
        assert "must be between 0.01 and 100, got 1e-9" in result.output
        assert "internal error" not in result.output
    task = tmp_path / "tiny.yaml"
    blocks = (ROOT / "tasks" / "domains" / "blocks.yaml").as_posix()
    task.write_text(f"name: tiny\ndomain: {blocks}\noptions: {{location_prior_std: [1.0e-10, 1.0e-10]}}\n"
                    "actions:\n  - {label: base, criteria: {size: large},\n"
                    "     expectations: {mean: [0, 22.96], std: [5, 2]}}\n")
    for command in ("validate", "evaluate"):
        result = runner.invoke(app, [command, str(task)])
        assert result.exit_code == 2, result.output
        assert result.output.strip() == (f"altl: error: {task}:3:32: options.location_prior_std[0]: "
                                         "must be between 0.01 and 100, got 1.0e-10")  # as written


def test_the_smallest_location_floor_runs_with_random_scenes_and_a_weighing_learner(tmp_path):
    out = tmp_path / "out.json"
    result = runner.invoke(app, ["evaluate", "sandwich", "coffee", "--scene", "random", "--trials", "4",
                                 "--noise", "0,0.2", "--teacher-error", "0.1",
                                 "--set", "location_prior_std=[0.01,0.01]", "--json", str(out)])
    assert result.exit_code == 0, result.output
    assert len(json.loads(out.read_text())["runs"]) == 16


@pytest.mark.parametrize("command", [["evaluate", "sandwich"], ["teach", "sandwich"]])
@pytest.mark.parametrize("given", ["0.2", "0.1,0.2"])
def test_teacher_error_given_twice_with_two_values_is_refused(command, given):
    result = runner.invoke(app, [*command, "--teacher-error", given, "--set", "teacher_error=0.1"], input="")
    assert result.exit_code == 2, result.output
    assert result.output.strip() == (f"altl: error: --teacher-error: {given} disagrees with --set teacher_error=0.1; "
                                     "give the error rate once")


def test_teacher_error_given_twice_with_one_value_runs_with_it(tmp_path):
    out = tmp_path / "out.json"
    result = runner.invoke(app, ["evaluate", "sandwich", "--teacher-error", "0.10", "--set", "teacher_error=0.1",
                                 "--json", str(out)])
    assert result.exit_code == 0, result.output
    assert [run["teacher_error"] for run in json.loads(out.read_text())["runs"]] == [0.1]


@pytest.mark.parametrize(("value", "said"), [
    ("max_iterations=1e3", "--set max_iterations: expected a whole number, got 1e3"),
    ("confidence_threshold=1e3", "--set confidence_threshold: must be between 0 and 1, got 1e3"),
    ("confidence_threshold=2", "--set confidence_threshold: must be between 0 and 1, got 2"),
])
def test_a_bad_number_is_quoted_as_it_was_written(value, said):
    # it was quoted as Python's float: "got 1000.0", "got 2.0"
    result = runner.invoke(app, ["evaluate", "--set", value])
    assert result.exit_code == 2 and result.output.strip() == f"altl: error: {said}"
