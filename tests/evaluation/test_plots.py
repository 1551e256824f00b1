"""Figures and their data: real runs, a real PNG/SVG, the CSV beside it, Wilson intervals."""

from __future__ import annotations

import csv

import pytest

from altl.evaluation.intervals import wilson
from altl.evaluation.runner import make_specs, run_trials
from tests.conftest import TASKS

pytest.importorskip("matplotlib")


def test_wilson_interval_matches_the_textbook_values():
    # 0 of 10: the upper end is z²/(n + z²) (Wilson 1927); 5 of 10: 0.2366 … 0.7634 (published tables).
    lo, hi = wilson(0, 10)
    assert lo == 0.0 and hi == pytest.approx(1.959963984540054**2 / (10 + 1.959963984540054**2))
    assert wilson(5, 10) == pytest.approx((0.2366, 0.7634), abs=1e-4)
    assert wilson(10, 10)[1] == 1.0 and wilson(10, 10)[0] == pytest.approx(1 - hi)


@pytest.mark.parametrize("suffix", [".png", ".svg"])
def test_plot_writes_the_figure_and_the_numbers_behind_it(tmp_path, suffix):
    from altl.evaluation.plots import plot_runs

    specs = make_specs([str(TASKS / "coffee.yaml")], ["paper"], [0.0, 0.2], trials=4, seed=3,
                       scene="random", demos=1, recoveries=("none",))
    runs = run_trials(specs)
    figure = tmp_path / f"fig{suffix}"
    data, missing = plot_runs(runs, figure)
    assert figure.stat().st_size > 1000 and data == tmp_path / "fig.csv" and missing == ""
    rows = list(csv.DictReader(data.open()))
    correct = [r for r in rows if r["panel"] == "correct"]
    assert {float(r["noise"]) for r in correct} == {0.0, 0.2}
    for r in correct:
        assert int(r["n"]) == 4
        assert float(r["low"]) <= float(r["y"]) <= float(r["high"])
    clean = next(r for r in correct if float(r["noise"]) == 0.0)
    shares = sum(run["correct"] for run in runs if run["noise"] == 0.0) / 4
    assert float(clean["y"]) == shares
    assert any(r["panel"] == "hypotheses" for r in rows)
    least = next(r for r in rows if r["panel"] == "min_answers")
    clean_runs = [run for run in runs if run["noise"] == 0.0]
    assert float(least["x"]) == pytest.approx(sum(run["min_answers"] for run in clean_runs) / 4)
    assert float(least["y"]) == pytest.approx(sum(run["queries"]["label"] + run["queries"]["feature"]
                                                  for run in clean_runs) / 4)


def test_panels_of_several_tasks_keep_their_captions_apart():
    from altl.evaluation.plots import load_pyplot, runs_figure

    specs = make_specs([str(TASKS / name) for name in ("coffee.yaml", "sandwich.yaml")], ["paper", "random"],
                       [0.0, 0.1], trials=2, seed=3, scene="random", demos=1)
    fig, _ = runs_figure(run_trials(specs))
    try:
        fig.canvas.draw()  # lays the panels out, as saving does
        renderer = fig.canvas.get_renderer()
        boxes = [ax.xaxis.label.get_window_extent(renderer) for ax in fig.axes]
        assert len(boxes) == 3  # two tasks and the panel across noise levels
        for k, box in enumerate(boxes):
            assert not any(box.overlaps(other) for other in boxes[k + 1:]), boxes  # none runs into another
        # two panels a row at most: three panels in a row made a figure too wide for a page
        assert len({round(ax.get_position().x0, 3) for ax in fig.axes}) == 2
        assert fig.get_size_inches()[0] < fig.get_size_inches()[1] * 1.5
        ticks = [t for t in fig.axes[0].get_xticks() if t >= 0]
        assert all(float(t).is_integer() for t in ticks)  # answers are whole numbers
    finally:
        load_pyplot().close(fig)


def test_the_hypotheses_panel_names_the_one_cell_of_the_grid_it_shows():
    from altl.evaluation.plots import load_pyplot, runs_figure

    coffee = str(TASKS / "coffee.yaml")
    one = run_trials(make_specs([coffee], ["paper"], [0.0], trials=2, seed=3, scene="random", demos=1))
    grid = run_trials(make_specs([coffee], ["paper"], [0.0, 0.1], trials=2, seed=3, scene="random", demos=1,
                                 teacher_errors=(0.0, 0.1)))
    titles = []
    for runs in (one, grid):
        fig, _ = runs_figure(runs)
        titles.append(fig.axes[0].get_title())
        load_pyplot().close(fig)
    assert titles == ["serve-coffee: hypotheses left", "serve-coffee: hypotheses left (noise 0, ε 0 only)"]


def test_names_the_font_cannot_draw_are_one_note_not_a_python_warning(tmp_path):
    import subprocess
    import sys

    text = (TASKS / "sandwich.yaml").read_text().replace("name: make-sandwich", "name: 三明治")
    task = tmp_path / "t.yaml"
    task.write_text(text.replace("domain: domains/blocks.yaml", f"domain: {TASKS / 'domains' / 'blocks.yaml'}"))
    result = subprocess.run([sys.executable, "-m", "altl", "evaluate", str(task), "--plot", str(tmp_path / "p.png")],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert "Warning" not in result.stderr and "plots.py" not in result.stderr
    assert "note: the plot's font has no glyph for 三明治" in " ".join(result.stderr.split())
    assert (tmp_path / "p.png").stat().st_size > 1000


def test_the_library_says_what_it_cannot_plot_or_write_as_altl_errors(tmp_path):
    # Called from a notebook, not through evaluate's checks before the first trial
    from altl.errors import InputError, OutputError
    from altl.evaluation.plots import plot_runs
    from altl.evaluation.tables import write_run_tables

    runs = run_trials(make_specs([str(TASKS / "coffee.yaml")], ["paper"], [0.0], trials=1, seed=0, scene="random",
                                 demos=1))
    with pytest.raises(InputError, match="no runs to plot"):
        plot_runs([], tmp_path / "none.png")
    with pytest.raises(InputError, match="the suffix names no picture format"):
        plot_runs(runs, tmp_path / "fig.xyz")
    for write in (lambda: plot_runs(runs, tmp_path / "gone" / "fig.png"),
                  lambda: write_run_tables(runs, tmp_path / "gone" / "runs.csv", None)):
        with pytest.raises(OutputError, match=r"gone/\w+\.\w+: cannot write: No such file or directory"):
            write()
    assert not list(tmp_path.iterdir())


def test_a_condition_whose_runs_were_all_stopped_is_still_named_in_the_legend():
    # A study where the one session of a condition was stopped: it vanished from the figure
    from altl.evaluation.plots import load_pyplot, runs_figure

    specs = make_specs([str(TASKS / "coffee.yaml")], ["paper"], [0.0], trials=2, seed=3, scene="random", demos=1,
                       teacher_errors=(None, 0.1))
    runs = run_trials(specs)
    for r in runs:
        if r["teacher_error"] == 0.1:
            r["stopped_by"] = "signal: interrupted (Ctrl-C)"
    fig, rows = runs_figure(runs)
    try:
        legend = [t.get_text() for t in fig.axes[-1].get_legend().get_texts()]
        assert any("assumed error 0.1" in t and "n=0, 2 stopped left out" in t for t in legend), legend
        assert not any(r[0] == "correct" and r[5] == 0.1 for r in rows)  # nothing drawn for it, so no data row
    finally:
        load_pyplot().close(fig)
    stopped_only = runs_figure([r for r in runs if r["teacher_error"] == 0.1])[0]
    try:
        assert stopped_only.axes[0].get_title() == "serve-coffee: every run was stopped (by its teacher, a signal or " \
                                                   "an error)"
    finally:
        load_pyplot().close(stopped_only)


def test_the_library_keeps_someone_elses_csv_beside_a_figure_and_two_tables_apart(tmp_path):
    from altl.errors import InputError
    from altl.evaluation.plots import plot_runs
    from altl.evaluation.tables import write_run_tables

    runs = run_trials(make_specs([str(TASKS / "coffee.yaml")], ["paper"], [0.0], trials=1, seed=0, scene=None,
                                 demos=1))
    (tmp_path / "runs.csv").write_text("task,strategy\nmine,kept\n")
    with pytest.raises(InputError, match="exists, and is not the data of an altl figure"):
        plot_runs(runs, tmp_path / "runs.png")
    assert (tmp_path / "runs.csv").read_text() == "task,strategy\nmine,kept\n" and not (tmp_path / "runs.png").exists()
    plot_runs(runs, tmp_path / "fig.png")
    plot_runs(runs, tmp_path / "fig.png")  # its own data of an earlier figure is written over
    with pytest.raises(InputError, match="both tables would be written to"):
        write_run_tables(runs, tmp_path / "t.csv", tmp_path / "." / "t.csv")


def test_at_one_noise_level_the_share_correct_is_drawn_against_the_assumed_error():
    # a person's sessions (altl flips no answer: noise 0) differing in assumed error were drawn at noise 0
    from altl.evaluation.plots import load_pyplot, runs_figure

    runs = run_trials(make_specs([str(TASKS / "coffee.yaml")], ["paper"], [0.0], trials=2, seed=3, scene="random",
                                 demos=1, teacher_errors=(None, 0.1)))
    fig, rows = runs_figure(runs)
    try:
        panel = fig.axes[-1]
        assert panel.get_title() == "learned criteria correct vs. assumed teacher error"
        assert panel.get_xlabel().startswith("the teacher error the learner assumes")
        points = sorted((r[6], r[5], r[4]) for r in rows if r[0] == "correct")  # (x, teacher_error, noise)
        assert points == [(0.0, 0.0, 0.0), (0.1, 0.1, 0.0)]
        legend = [t.get_text() for t in panel.get_legend().get_texts()]
        assert legend == ["serve-coffee, paper, rebuild (n=2)"]
    finally:
        load_pyplot().close(fig)
    noisy = run_trials(make_specs([str(TASKS / "coffee.yaml")], ["paper"], [0.0, 0.2], trials=2, seed=3,
                                  scene="random", demos=1))
    fig, rows = runs_figure(noisy)
    try:
        assert fig.axes[-1].get_title() == "learned criteria correct vs. answer noise"
        assert sorted(r[6] for r in rows if r[0] == "correct") == [0.0, 0.2]
    finally:
        load_pyplot().close(fig)
