"""Each answer of a run beside the task file's own answer to the question (``truth``)."""

from __future__ import annotations

import csv

import yaml
from typer.testing import CliRunner

from altl.cli.app import app
from altl.evaluation.runner import make_specs, run_trials
from tests.conftest import TASKS


def _criteria(task_file: str) -> list[dict[str, str]]:
    """Each action's criteria as the YAML file writes them."""
    with open(task_file, encoding="utf-8") as f:
        return [a["criteria"] for a in yaml.safe_load(f)["actions"]]


def test_truth_is_the_task_file_s_answer_which_the_oracle_gives_without_noise_and_noise_flips():
    task_file = str(TASKS / "sandwich.yaml")
    criteria = _criteria(task_file)
    runs = run_trials(make_specs([task_file], ["paper"], [0.0, 0.3], trials=4, seed=0, scene="random", demos=1))
    flipped = 0
    for run in runs:
        objects = {o["id"]: o for o in run["scene_objects"]}
        for entry in run["trace"]:
            query = entry["query"]
            if query is None or query["kind"] == "demo":
                assert entry["truth"] is None
                continue
            wanted = criteria[entry["action"]]
            if query["kind"] == "feature":  # of another value than the file's: neither answer is the file's
                other = query["feature"] in wanted and wanted[query["feature"]] != query["value"]
                assert entry["truth"] is (None if other else query["feature"] in wanted)
            else:
                assert entry["truth"] is all(objects[query["object"]][a] == v for a, v in wanted.items())
            located = entry["location"]
            if run["noise"] == 0:
                assert entry["answer"] == entry["truth"]
                assert located is None or located["answer"] == located["truth"]
            flipped += entry["answer"] != entry["truth"]
    assert flipped > 0  # at 30 % noise some answers differ from the task file's


def test_the_question_table_of_a_session_answered_yes_throughout_shows_the_wrong_answers(tmp_path):
    out = tmp_path / "s.mcap"
    runner = CliRunner()
    taught = runner.invoke(app, ["teach", "--out", str(out)], input="\n" * 8 + "y\n" * 40)
    assert taught.exit_code == 0, taught.output
    exported = runner.invoke(app, ["export", str(out), "--queries-csv", str(tmp_path / "q.csv")])
    assert exported.exit_code == 0, exported.output
    with open(tmp_path / "q.csv", newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    criteria = [(row["answer"], row["truth"]) for row in rows if row["kind"] in ("label", "feature")]
    assert criteria and all(answer == "true" for answer, _ in criteria)
    assert ("true", "false") in criteria and ("true", "true") in criteria  # some yes were wrong, some right
