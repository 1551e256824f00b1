"""Values that load but cannot run: ``validate`` names them at file:line, ``evaluate`` exits 2 at once."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from altl.cli.app import app
from tests.conftest import edited_sandwich

TASKS = Path(__file__).resolve().parents[2] / "tasks"
runner = CliRunner()
CHEESE = "expectations: {mean: [0.0, 26.43], std: [5.0, 2.0]}"
BOTTOM_SCENE = "    - {id: 4, size: large, color: green, shape: rectangle}    # intended: bread (bottom)\n"


def _task(folder: Path, old: str, new: str) -> Path:
    return edited_sandwich(folder, old, new, "task.yaml")


def _line_of(path: Path, text: str) -> int:
    return next(n for n, line in enumerate(path.read_text().splitlines(), start=1) if text in line)


CASES = {
    "a tile off the table": (CHEESE, "expectations: {mean: [600.0, 26.43], std: [5.0, 2.0]}", "mean: [600.0",
                             "actions[1].expectations.mean: cheese: x = 600 cm puts the small yellow triangle off "
                             "the table"),
    # The loader's own bound on a std catches this one, at the std itself.
    "a z std of 1e-300": (CHEESE, "expectations: {mean: [0.0, 27.43], std: [5.0, 1e-300]}", "1e-300",
                          "actions[1].expectations.std[1]: must be above 0.01 and at most 100, got 1e-300"),
    "a z std too narrow to demonstrate": (CHEESE, "expectations: {mean: [0.0, 27.43], std: [5.0, 0.02]}", "0.02",
                                          "actions[1].expectations: cheese: the stack settles at"),
    "a scene too wide for the table": (
        BOTTOM_SCENE, BOTTOM_SCENE + "".join(f"    - {{id: {k}, size: large, color: red, shape: circle}}\n"
                                             for k in range(5, 90)),
        "{id: 1, size: small", "scenes.paper: scene 'paper': a scene of 89 objects does not fit on the table"),
    # 90 tiles, half of them 12 cm wide, cannot be parked on the 1,000 cm table (90 small ones could)
    "a random scene too wide for the table": (
        "# options: {confidence_threshold: 0.7}", "options: {scene_objects: 90}", "scene_objects: 90",
        "options.scene_objects: a random scene of 90 objects does not fit on the table"),
}


@pytest.mark.parametrize("case", list(CASES))
def test_validate_names_the_line_of_a_value_that_cannot_run(tmp_path, case):
    old, new, marker, message = CASES[case]
    path = _task(tmp_path, old, new)
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 2
    assert result.output.count("altl: error:") == 1
    assert f"{path}:{_line_of(path, marker)}:" in result.output
    assert message in result.output


@pytest.mark.parametrize("case", list(CASES))
def test_evaluate_refuses_it_as_an_input_error_before_any_trial(tmp_path, case):
    old, new, marker, message = CASES[case]
    path = _task(tmp_path, old, new)
    result = runner.invoke(app, ["evaluate", str(path)])
    assert result.exit_code == 2
    assert f"{path}:{_line_of(path, marker)}:" in result.output and message in result.output
    assert "Demonstrat" not in result.output.replace("demonstrate this task", "")  # no trial ran


def test_a_wider_accept_radius_on_the_command_line_is_the_one_checked(tmp_path):
    path = _task(tmp_path, CHEESE, "expectations: {mean: [0.0, 26.93], std: [5.0, 0.1]}")  # 5 std off
    assert runner.invoke(app, ["evaluate", str(path), "--set", "accept_radius=2"]).exit_code == 2
    assert runner.invoke(app, ["evaluate", str(path), "--set", "accept_radius=6"]).exit_code == 0


def test_a_random_scene_too_wide_from_the_command_line_names_the_set():
    result = runner.invoke(app, ["evaluate", "sandwich", "--scene", "random", "--set", "scene_objects=200"])
    assert result.exit_code == 2, result.output
    assert result.output.strip().splitlines() == [
        "altl: error: --set scene_objects: a random scene of 200 objects does not fit on the table: a typical draw, "
        "every size in equal shares, is too wide to park beside the stack"]
    taught = runner.invoke(app, ["teach", "sandwich", "--scene", "random", "--set", "scene_objects=200"], input="")
    assert taught.exit_code == 2 and "Teaching" not in taught.output  # refused before the banner


def test_validate_warns_of_an_object_the_criteria_allow_that_settles_outside_its_region(tmp_path):
    # meat (red circle, either size): its demonstrated small circle settles on its mean; a large one,
    # 1 cm thicker, would settle 0.5 cm higher: 2.5 std of 0.2, past accept_radius 2
    path = _task(tmp_path, "expectations: {mean: [0.0, 29.40], std: [5.0, 2.0]}",
                 "expectations: {mean: [0.0, 29.40], std: [5.0, 0.2]}")
    result = runner.invoke(app, ["validate", str(path)], env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    said = " ".join(result.output.split())
    assert ("warning: meat: an object of size large meets its criteria but settles at (0.00, 29.90), outside what "
            "the simulated teacher accepts; a run whose simulated demonstration draws one stops there (--set "
            "demo_objects=redraw draws other objects instead)") in said
    path.write_text(path.read_text() + "\noptions: {demo_objects: redraw}\n")
    redraw = " ".join(runner.invoke(app, ["validate", str(path)], env={"COLUMNS": "200"}).output.split())
    assert "(0.00, 29.90), outside what the simulated teacher accepts; the simulated teacher then draws other " \
           "objects for its demonstration" in redraw
    plain = runner.invoke(app, ["validate", "sandwich"], env={"COLUMNS": "200"})
    assert "warning" not in plain.output  # with std 2 either size is accepted


def test_validate_warns_of_the_drift_of_a_stack_of_the_thickest_tiles_the_criteria_allow(tmp_path):
    # five blocks of any size expected where small ones settle (3 cm apart): one large block swapped in is
    # accepted, but four of them below the fifth lift it 4 cm, past 2 std of 2 cm
    actions = "".join(f"  - {{label: L{k}, criteria: {{color: {c}}}, expectations: {{mean: [0.0, {22.5 + 3 * k}], "
                      "std: [5.0, 2.0]}}\n" for k, c in enumerate(["red", "yellow", "blue", "green", "red"]))
    path = tmp_path / "tall.yaml"
    path.write_text(f"name: tall\ndomain: {(TASKS / 'domains' / 'blocks.yaml').as_posix()}\nactions:\n{actions}")
    result = runner.invoke(app, ["validate", str(path)], env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    warnings = [" ".join(w.split()) for w in result.output.split("warning: ")[1:]]
    assert len(warnings) == 1, result.output
    found = re.fullmatch(r"L4: when it and the actions below it use the thickest tiles their criteria allow \(size "
                         r"large\), it settles at \(0\.00, ([\d.]+)\), outside what the simulated teacher accepts; a "
                         r"run whose simulated demonstration draws such a stack stops there \(--set "
                         r"demo_objects=redraw draws other objects instead\)", warnings[0])
    assert found and 38.5 < float(found[1]) <= 39.0  # 21 cm table + 4 × 4 cm + half of 4 cm, less what it sinks


def test_the_bundled_tasks_still_validate():
    result = runner.invoke(app, ["validate", "sandwich", "coffee"])
    assert result.exit_code == 0, result.output


def test_a_plot_format_matplotlib_cannot_write_is_refused_before_any_trial(tmp_path):
    pytest.importorskip("matplotlib")
    for name in ("runs.txt", "runs"):
        result = runner.invoke(app, ["evaluate", "coffee", "--plot", str(tmp_path / name)])
        assert result.exit_code == 2, result.output
        assert result.output.startswith("altl: error: --plot: ") and "png" in result.output, result.output
        assert "|V|" not in result.output and "serve-coffee" not in result.output  # no trial ran, no Table II
    assert not list(tmp_path.iterdir())


def test_pgf_without_latex_is_refused_before_any_trial(tmp_path):
    pytest.importorskip("matplotlib")
    result = runner.invoke(app, ["evaluate", "coffee", "--plot", str(tmp_path / "runs.pgf")],
                           env={"PATH": str(tmp_path)})  # no LaTeX on this PATH
    assert result.exit_code == 2, result.output
    said = " ".join(result.output.split())
    assert "runs.pgf': matplotlib writes .pgf through xelatex, which is not installed (give one of" in said
    assert "pdf" in said and "pgf," not in said and "|V|" not in said  # no trial ran
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize(("args", "says"), [
    (["--plot", "runs.png", "--csv", "runs.csv"], "--csv and --plot's data would both write"),
    (["--json", "a.json", "--queries-csv", "a.json"], "--json and --queries-csv would both write 'a.json'"),
])
def test_two_outputs_naming_one_file_are_refused_before_any_trial(tmp_path, monkeypatch, args, says):
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, ["evaluate", "coffee", *args])
    assert result.exit_code == 2 and says in result.output, result.output  # the plot's data overwrote the table
    assert not list(tmp_path.iterdir())


SANDWICH = str(TASKS / "sandwich.yaml")


@pytest.mark.parametrize(("args", "line"), [
    (["--strategy", "paper,paper"], "--strategy: paper is given twice"),
    (["--strategy", "paper,random,paper"], "--strategy: paper is given twice"),
    (["--recovery", "none,none"], "--recovery: none is given twice"),
    (["--noise", "0.1,0.1"], "--noise: 0.1 is given twice"),
    (["--noise", "0.1,0.10"], "--noise: 0.1 is given twice (as 0.1 and 0.10)"),
    (["--teacher-error", "0.1,0.1"], "--teacher-error: 0.1 is given twice"),
    (["sandwich"], f"TASK: {SANDWICH} is given twice"),
    ([SANDWICH], f"TASK: {SANDWICH} is given twice (as sandwich and {SANDWICH})"),
    (["--strategy", ""], "--strategy: needs at least one value"),
])
def test_a_value_given_twice_is_refused_before_any_run(tmp_path, args, line):
    out = tmp_path / "runs.json"
    result = runner.invoke(app, ["evaluate", "sandwich", *args, "--json", str(out)])
    assert result.exit_code == 2, result.output
    assert result.output.strip() == f"altl: error: {line}"
    assert not out.exists()


def test_a_task_file_named_through_a_link_is_the_same_task(tmp_path):
    link = tmp_path / "same.yaml"
    link.symlink_to(SANDWICH)
    result = runner.invoke(app, ["evaluate", SANDWICH, str(link)])
    assert result.exit_code == 2
    assert result.output.strip() == f"altl: error: TASK: {link} is given twice (as {SANDWICH} and {link})"


def test_a_task_whose_region_reaches_the_table_edge_runs_every_trial(tmp_path):
    # The simulated teacher draws points off the table from this expectation (x up to 500 + tile):
    # each such draw is one that failed, as one settling outside the region; the robot places at the edge.
    task = tmp_path / "edge.yaml"
    task.write_text(f"""name: edge
domain: {TASKS / "domains" / "blocks.yaml"}
actions:
  - label: base
    criteria: {{shape: rectangle}}
    expectations: {{mean: [480.0, 22.5], std: [12.0, 1.0]}}
""")
    out = tmp_path / "x.json"
    result = runner.invoke(app, ["evaluate", str(task), "--trials", "10", "--scene", "random", "--json", str(out)])
    assert result.exit_code == 0, result.output
    runs = json.loads(out.read_text())["runs"]
    assert len(runs) == 10 and all(r["converged"] for r in runs)
    points = [e["location"]["point"] for r in runs for e in r["trace"] if e.get("location")]
    assert points and all(-500 <= x <= 500 for x, _ in points)


def test_a_drawn_scene_too_wide_to_park_names_its_trial_and_its_width(tmp_path):
    # validate only warns: a draw of many large (95 cm) tiles does not fit, one of few does
    path = _task(tmp_path, "name: make-sandwich", "name: wide\noptions: {scene_objects: 17}")
    domain = tmp_path / "domains" / "blocks.yaml"
    domain.write_text(domain.read_text().replace("large: {width: 12.0,", "large: {width: 95.0,"))
    result = runner.invoke(app, ["evaluate", str(path), "--scene", "random", "--trials", "3"],
                           env={"COLUMNS": "300"})
    assert result.exit_code == 2, result.output
    said = " ".join(result.output.split())
    assert re.search(r"a scene of 17 objects does not fit on the table: they are parked 2 cm apart on either side "
                     r"of the stack, .* finds [\d.]+ cm left on the right and [\d.]+ cm on the left \(task paper "
                     r"noise 0 trial \d\)", said), said


def test_a_scene_too_wide_gives_the_room_each_side_has_left_not_a_total_under_the_table(tmp_path):
    # 9 tiles 100 cm wide: each side of the stack has 470 cm (30 cm from the assembly spot to the end at
    # 500), which takes 4 of them with 2 cm gaps (408 cm) and leaves 62 cm; the 9th fits on neither side
    (tmp_path / "wide.yaml").write_text("name: wide\nattributes: {w: [a, b]}\ntable: {surface: 0}\ntiles: {by: w, "
                                        "a: {width: 100, thickness: 1}, b: {width: 0.1, thickness: 0.1}}\n")
    scene = ", ".join(f"{{id: {k}, w: a}}" for k in range(1, 10))
    task = tmp_path / "task.yaml"
    task.write_text("name: tw\ndomain: wide.yaml\nactions:\n  - {label: x, criteria: {w: a}, "
                    f"expectations: {{mean: [0, 0.5], std: [5, 2]}}}}\nscenes:\n  s: [{scene}]\n")
    result = runner.invoke(app, ["validate", str(task)])
    assert result.exit_code == 2
    assert result.output.strip() == (
        f"altl: error: {task}:6:6: scenes.s: scene 's': a scene of 9 objects does not fit on the table: they are "
        "parked 2 cm apart on either side of the stack, from 30 cm beside the assembly spot to the table's ends "
        "(470 cm a side), and after 8 of them object 9 (a, 100 cm wide) finds 62 cm left on the right and 62 cm on "
        "the left")


def test_a_distance_just_past_its_limit_is_shown_past_it(tmp_path):
    # bread (bottom) settles at z 22.96; a mean 4.01 cm above is 2.005 std of 2 cm off, which "2" to three
    # digits read as within accept_radius 2; a mean 2.005 cm above is 1.0025 std, "1.0" as a warning had it
    path = _task(tmp_path, "mean: [0.0, 22.96]", "mean: [0.0, 26.97]")
    said = " ".join(runner.invoke(app, ["validate", str(path)]).output.split())
    found = re.search(r"the stack settles at \(0\.00, 22\.96\) cm, ([\d.]+) std from the expected \(0, 26\.97\) "
                      r"\(std 5, 2\); the simulated teacher accepts at most 2 std", said)
    assert found and float(found[1]) > 2, said
    path = _task(tmp_path / "warned", "mean: [0.0, 22.96]", "mean: [0.0, 24.965]")
    result = runner.invoke(app, ["validate", str(path)], env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    said = " ".join(result.output.split())
    found = re.search(r"warning: bread \(bottom\): expectation mean \(0, 24\.965\) is ([\d.]+) std from where", said)
    assert found and float(found[1]) > 1, said
    row = next(line for line in result.output.splitlines() if "bread (bottom)" in line and "24.9" in line)
    assert float(row.split("│")[-2]) > 1, row  # the table's distance column too
