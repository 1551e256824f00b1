"""A simulated teacher that cannot demonstrate ends its own run, not the batch: every run is kept."""

from __future__ import annotations

import csv
import json
from pathlib import Path

from typer.testing import CliRunner

from altl.cli.app import app

runner = CliRunner()

# A clay tray (5 cm) lifts the steel lid 3.5 cm above where its 0.3 cm std accepts it: when the
# teacher draws a clay tray, no demonstration with it can be accepted. A steel one (the canonical) settles.
DOMAIN = """\
name: trays
attributes:
  kind: [tray, lid]
  material: [steel, clay]
tiles: {by: material, steel: {width: 14, thickness: 1.5}, clay: {width: 14, thickness: 5}}
table: {surface: 5}
"""
TASK = """\
name: covered-tray
domain: dom.yaml
actions:
  - {label: base, criteria: {kind: tray}, expectations: {mean: [0, 5.75], std: [3, 0.3]}}
  - {label: cover, criteria: {kind: lid, material: steel}, expectations: {mean: [0, 7.25], std: [3, 0.3]}}
scenes:
  one: [{id: 1, object: steel tray}, {id: 2, object: steel lid}]
"""


def _evaluate(tmp_path: Path, *more: str):  # noqa: ANN202 - a click Result
    (tmp_path / "dom.yaml").write_text(DOMAIN)
    (tmp_path / "task.yaml").write_text(TASK)
    assert runner.invoke(app, ["validate", str(tmp_path / "task.yaml")]).exit_code == 0
    return runner.invoke(app, ["evaluate", str(tmp_path / "task.yaml"), "--trials", "6", "--json",
                               str(tmp_path / "runs.json"), "--record", str(tmp_path / "rec"), *more])


def test_with_redraw_the_teacher_tries_other_objects_when_a_demonstration_cannot_settle(tmp_path: Path):
    result = _evaluate(tmp_path, "--set", "demo_objects=redraw")
    assert result.exit_code == 0, result.output
    runs = json.loads((tmp_path / "runs.json").read_text())["runs"]
    assert [r["stopped_by"] for r in runs] == ["converged"] * 6
    assert all(r["learned"][0]["criteria"] == {"kind": "tray"} for r in runs)


def test_a_run_whose_demonstration_cannot_settle_stops_alone_and_the_batch_is_kept(tmp_path: Path):
    result = _evaluate(tmp_path)  # by default the teacher tries the same objects again
    assert result.exit_code == 1  # a run failed; it used to be an error that threw every run away
    runs = json.loads((tmp_path / "runs.json").read_text())["runs"]
    assert len(runs) == 6
    stopped = [r for r in runs if r["stopped_by"] != "converged"]
    assert stopped and len(stopped) < 6
    for r in stopped:
        assert r["stopped_by"].startswith("teacher: could not demonstrate the task with tray clay, lid steel")
        assert not r["converged"]
    line = result.output.strip().splitlines()[-1]
    assert line.startswith(f"altl: error: {len(stopped)} of 6 runs stopped because the simulated teacher did; "
                           f"the first, covered-tray paper trial {stopped[0]['trial']}: could not demonstrate")
    assert line.endswith("(altl validate warns of stacks the task allows that settle outside the expectations when "
                         "released at their means; --set demo_objects=redraw lets the teacher try other objects)")
    replayed = runner.invoke(app, ["replay", stopped[0]["session_file"]])
    assert replayed.exit_code == 0 and "replay matches the record" in replayed.output, replayed.output


def test_with_redraw_set_the_advice_does_not_suggest_it_again(tmp_path: Path):
    # the task file's second demonstration puts a clay tray under the lid: the teacher gives it as
    # written, redraw or not, so every run that asks for it stops there
    (tmp_path / "dom.yaml").write_text(DOMAIN)
    demonstrations = "demonstrations:\n  - [steel tray, steel lid]\n  - [clay tray, steel lid]\n"
    (tmp_path / "task.yaml").write_text(TASK + demonstrations)
    validated = " ".join(runner.invoke(app, ["validate", str(tmp_path / "task.yaml")], env={"COLUMNS": "200"})
                         .output.split())
    assert "warning: demonstrations[1]: base: the tray clay settles at" in validated
    assert "the teacher gives this demonstration as written, so a run that asks for it stops there" in validated
    result = runner.invoke(app, ["evaluate", str(tmp_path / "task.yaml"), "--trials", "2", "--demos", "2",
                                 "--set", "demo_objects=redraw"])
    assert result.exit_code == 1, result.output
    line = result.output.strip().splitlines()[-1]
    assert line.startswith("altl: error: 2 of 2 runs stopped because the simulated teacher did; the first, "
                           "covered-tray paper trial 0: could not demonstrate the task with tray clay, lid steel")
    assert "--set demo_objects=redraw" not in line
    assert "(demo_objects is already redraw (a demonstration the task file writes is still given as written); " \
           "altl validate warns of stacks the task allows that settle outside the expectations" in line


# -- the summary of a batch with stopped runs ---------------------------------------------------
def _write(tmp_path: Path, demonstrations: str = "", name: str = "task.yaml") -> Path:
    (tmp_path / "dom.yaml").write_text(DOMAIN)
    (tmp_path / name).write_text(TASK + demonstrations)
    return tmp_path / name


def test_the_summary_counts_the_stopped_runs_and_averages_the_others(tmp_path: Path):
    task = _write(tmp_path)
    result = runner.invoke(app, ["evaluate", str(task), "--trials", "6", "--json", str(tmp_path / "runs.json"),
                                 "--plot", str(tmp_path / "fig.png")])
    assert result.exit_code == 1, result.output  # some runs stopped: said, as before, in one line
    assert "did not converge" not in result.output  # not a second time, as if the learner had failed
    doc = json.loads((tmp_path / "runs.json").read_text())
    finished = [r for r in doc["runs"] if r["stopped_by"] == "converged"]
    assert 0 < len(finished) < 6 and all(r["stopped_by"].startswith("teacher: ") or r in finished for r in doc["runs"])
    row = doc["summary"][0]
    assert (row["runs"], row["stopped"]) == (6, 6 - len(finished))
    # the stopped runs asked nothing: averaged in, they made the learner look cheaper and less often right
    assert row["correct"] == sum(r["correct"] for r in finished) / len(finished) == 1.0
    totals = [r["queries"]["total"] for r in finished]
    assert row["answers"]["total"]["mean"] == sum(totals) / len(totals) > 0
    assert row["answers"]["total"]["max"] == max(totals)
    rows = list(csv.DictReader((tmp_path / "fig.csv").open()))  # the figure leaves them out and counts them too
    assert rows and all(int(r["stopped"]) == 6 - len(finished) and int(r["n"]) == len(finished) for r in rows)

    table = runner.invoke(app, ["evaluate", str(task), "--trials", "6"], env={"COLUMNS": "80"})
    assert table.exit_code == 1
    lines = table.stdout.splitlines()
    assert "means over the runs not stopped" in lines[0]
    header = next(line.split() for line in lines if " task " in line)
    cells = next(line.split() for line in lines if "covered-tray" in line)
    assert header[3:6] == ["runs", "stopped", "correct"] and cells[3:6] == ["6", str(6 - len(finished)), "100%"]


def test_a_row_whose_runs_all_stopped_has_no_rates_and_one_finished_run_no_sd(tmp_path: Path):
    task = _write(tmp_path, "demonstrations:\n  - [steel tray, steel lid]\n  - [clay tray, steel lid]\n")
    result = runner.invoke(app, ["evaluate", str(task), "--trials", "2", "--demos", "2", "--json", "-"])
    assert result.exit_code == 1
    row = json.loads(result.stdout)["summary"][0]
    assert (row["runs"], row["stopped"]) == (2, 2)
    assert row["correct"] is row["converged"] is row["wrong"] is None
    assert row["answers"]["total"] == {"mean": None, "sd": None, "max": None}
    shown = runner.invoke(app, ["evaluate", str(task), "--trials", "2", "--demos", "2"], env={"COLUMNS": "80"})
    cells = next(line.split() for line in shown.stdout.splitlines() if "covered-tray" in line)
    assert cells[3:] == ["2", "2", "–", "–"]

    # trials 0 and 1 of seed 0 stop, trial 2 finishes: its row's answers are one run's, with no sd
    plain = _write(tmp_path, name="plain.yaml")  # another path: the runner keeps the tasks it loaded by path
    shown = runner.invoke(app, ["evaluate", str(plain), "--trials", "3"], env={"COLUMNS": "80"})
    cells = next(line.split() for line in shown.stdout.splitlines() if "covered-tray" in line)
    assert cells[3:5] == ["3", "2"] and cells[-2:] == ["±", "–"], shown.stdout


def test_a_batch_where_no_run_stopped_shows_no_stopped_column():
    result = runner.invoke(app, ["evaluate", "coffee", "--trials", "2"], env={"COLUMNS": "80"})
    assert result.exit_code == 0, result.output
    assert "stopped" not in result.stdout and "means over runs" in result.stdout
