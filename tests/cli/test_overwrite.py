"""No output overwrites what a command reads, or any session file: refused before any work, exit 2."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from altl.cli.app import app
from altl.files.sessionfile import read_session
from altl.files.taskfile import bundled_tasks_dir

runner = CliRunner()
SESSIONS = Path(__file__).resolve().parents[2] / "sessions"


@pytest.fixture
def kept(tmp_path):
    path = tmp_path / "keep.mcap"
    shutil.copy(SESSIONS / "paper-sandwich.mcap", path)
    return path


@pytest.mark.parametrize("option", ["--csv", "--queries-csv"])
def test_export_does_not_write_over_the_session_it_reads(kept, option):
    before = kept.read_bytes()
    result = runner.invoke(app, ["export", str(kept), option, str(kept)])
    assert result.exit_code == 2
    assert "is one of the files this command reads" in result.output
    assert kept.read_bytes() == before and read_session(kept).complete


@pytest.mark.parametrize("option", ["--csv", "--json", "--plot"])
def test_evaluate_does_not_write_over_a_session_file(kept, option):
    before = kept.read_bytes()
    result = runner.invoke(app, ["evaluate", "sandwich", "--trials", "1", option, str(kept)])
    assert result.exit_code == 2
    assert f"{option}: '{kept}' is a session file, and altl never overwrites one" in result.output
    assert kept.read_bytes() == before


def test_evaluate_does_not_write_over_its_task_file(tmp_path):
    shutil.copytree(bundled_tasks_dir(), tmp_path / "tasks")
    task = tmp_path / "tasks" / "sandwich.yaml"
    before = task.read_text()
    result = runner.invoke(app, ["evaluate", str(task), "--json", str(task)])
    assert result.exit_code == 2 and "is one of the files this command reads" in result.output
    assert task.read_text() == before


def test_an_existing_table_is_still_replaced(tmp_path):
    out = tmp_path / "runs.csv"
    out.write_text("old\n")
    assert runner.invoke(app, ["evaluate", "sandwich", "--trials", "1", "--csv", str(out)]).exit_code == 0
    assert out.read_text().startswith("task,")


def test_a_fifo_is_still_an_output_the_tables_can_go_to(tmp_path):
    import os
    import subprocess
    import sys
    import threading

    fifo = tmp_path / "runs.csv"
    os.mkfifo(fifo)
    got: list[bytes] = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()), daemon=True)
    reader.start()
    result = subprocess.run([sys.executable, "-m", "altl", "evaluate", "sandwich", "--trials", "2", "--csv", str(fifo)],
                            capture_output=True, text=True, timeout=120)
    reader.join(timeout=30)
    assert result.returncode == 0, result.stderr
    assert got and got[0].startswith(b"task,") and got[0].count(b"\n") == 3  # the header and two runs


@pytest.fixture
def tasks(tmp_path):
    shutil.copytree(bundled_tasks_dir(), tmp_path / "tasks")
    return tmp_path / "tasks"


@pytest.mark.parametrize("option", ["--json", "--csv", "--queries-csv"])
@pytest.mark.parametrize("written", ["as named", "through a link", "by another path"])
def test_evaluate_does_not_write_over_the_domain_file_its_task_reads(tasks, option, written):
    # `evaluate sandwich --json tasks/domains/blocks.yaml` wrote the JSON over the bundled domain, exit 0
    domain = tasks / "domains" / "blocks.yaml"
    target = {"as named": domain, "by another path": tasks / ".." / "tasks" / "domains" / "blocks.yaml",
              "through a link": tasks.parent / "link.yaml"}[written]
    if written == "through a link":
        target.symlink_to(domain)
    before = domain.read_bytes()
    result = runner.invoke(app, ["evaluate", str(tasks / "sandwich.yaml"), option, str(target)])
    assert result.exit_code == 2, result.output
    assert f"altl: error: {option}: '{target}' is one of the files this command reads" in result.output
    assert domain.read_bytes() == before


def test_evaluate_does_not_write_the_plots_data_over_a_domain_file(tasks):
    # --plot d.png writes its data to d.csv, which was the task's domain file
    domain = tasks / "d.csv"
    shutil.copy(tasks / "domains" / "blocks.yaml", domain)
    task = tasks / "mine.yaml"
    task.write_text((tasks / "sandwich.yaml").read_text().replace("domain: domains/blocks.yaml", "domain: d.csv"))
    before = domain.read_bytes()
    result = runner.invoke(app, ["evaluate", str(task), "--plot", str(tasks / "d.png")])
    assert result.exit_code == 2, result.output
    assert "is one of the files this command reads" in result.output and "d.csv" in result.output
    assert domain.read_bytes() == before


@pytest.mark.parametrize("option", ["--json", "--csv", "--queries-csv"])
@pytest.mark.parametrize("linked", [False, True])
def test_no_output_replaces_a_session_file_record_is_to_write(tmp_path, option, linked):
    # `--record rr/ --json rr/<the run's session file>` wrote the JSON over the only record, exit 0
    first = tmp_path / "first"
    assert runner.invoke(app, ["evaluate", "sandwich", "--record", str(first)]).exit_code == 0
    (name,) = [p.name for p in first.iterdir()]  # the name a run's session file gets
    folder = tmp_path / "rr"
    folder.mkdir()
    into = folder
    if linked:  # the same folder by another name
        into = tmp_path / "rr-link"
        into.symlink_to(folder)
    result = runner.invoke(app, ["evaluate", "sandwich", "--record", str(folder), option, str(into / name)])
    assert result.exit_code == 2, result.output
    assert f"altl: error: {option}: '{into / name}' is one of the session files --record writes" in result.output
    assert list(folder.iterdir()) == []  # refused before any run


def test_an_output_beside_the_records_is_still_written(tmp_path):
    folder = tmp_path / "rr"
    result = runner.invoke(app, ["evaluate", "sandwich", "--record", str(folder), "--json", str(folder / "runs.json")])
    assert result.exit_code == 0, result.output
    assert sorted(p.suffix for p in folder.iterdir()) == [".json", ".mcap"]


def test_a_plot_does_not_write_its_data_over_a_table_of_someone_elses(tmp_path):
    # --plot study.png wrote study.csv beside it, over the study's exported table, without a word
    table = tmp_path / "study.csv"
    table.write_text("run,task,teacher_id\n0,make-sandwich,P01\n")
    result = runner.invoke(app, ["evaluate", "sandwich", "--trials", "2", "--plot", str(tmp_path / "study.png")])
    assert result.exit_code == 2
    assert (f"--plot: '{table}' exists, and is not the data of an altl figure; the figure's data is written beside "
            "it under that name") in " ".join(result.output.split())
    assert table.read_text() == "run,task,teacher_id\n0,make-sandwich,P01\n" and not (tmp_path / "study.png").exists()


def test_a_plot_made_again_writes_over_its_own_data(tmp_path):
    figure = tmp_path / "fig.png"
    for _ in range(2):
        result = runner.invoke(app, ["evaluate", "sandwich", "--trials", "2", "--plot", str(figure)])
        assert result.exit_code == 0, result.output
    assert (tmp_path / "fig.csv").read_text().startswith("panel,task,strategy")


@pytest.mark.parametrize("args", [["teach", "--out", "loop.mcap"], ["export", str(SESSIONS / "paper-coffee.mcap"),
                                                                     "--queries-csv", "loop.mcap"],
                                  ["evaluate", "coffee", "--json", "loop.mcap"]], ids=["teach", "export", "evaluate"])
def test_a_loop_of_symbolic_links_as_an_output_is_refused_and_left_as_it_is(tmp_path, monkeypatch, args):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "loop.mcap").symlink_to("other.mcap")
    (tmp_path / "other.mcap").symlink_to("loop.mcap")
    result = runner.invoke(app, args, input="")
    assert result.exit_code == 2, result.output
    assert "'loop.mcap' is a loop of symbolic links; give a file name" in result.output
    assert (tmp_path / "loop.mcap").is_symlink() and (tmp_path / "other.mcap").is_symlink()


def test_a_figure_onto_a_fifo_is_refused_before_any_work(tmp_path):
    import os

    os.mkfifo(tmp_path / "fig.png")
    result = runner.invoke(app, ["evaluate", "coffee", "--plot", str(tmp_path / "fig.png")])
    assert result.exit_code == 2
    assert "is not a regular file (a FIFO, a device); a figure is written to a file" in result.output


def test_dev_stdout_is_standard_output_so_what_the_shell_appended_to_stays(tmp_path):
    # Opened as a file, /dev/stdout was replaced (renamed over): what >> had kept there was lost
    import subprocess
    import sys

    out = tmp_path / "log.txt"
    out.write_text("earlier\n")
    with out.open("a") as f:
        proc = subprocess.run([sys.executable, "-m", "altl", "evaluate", "coffee", "--csv", "/dev/stdout"], stdout=f,
                              stderr=subprocess.PIPE, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    text = out.read_text()
    assert text.startswith("earlier\n") and "task,strategy" in text and "serve-coffee" in text
    both = runner.invoke(app, ["evaluate", "coffee", "--json", "-", "--csv", "/dev/stdout"])
    assert both.exit_code == 2 and "only one output can be '-' (stdout), not --json and --csv" in both.output


def test_the_library_does_not_write_a_table_over_a_session_file(tmp_path):
    from altl.errors import OutputError
    from altl.evaluation.tables import write_run_tables

    victim = tmp_path / "s.mcap"
    shutil.copy(SESSIONS / "paper-coffee.mcap", victim)
    before = victim.read_bytes()
    with pytest.raises(OutputError, match="is a session file, and altl never overwrites one"):
        write_run_tables([], victim, None)
    assert victim.read_bytes() == before


@pytest.mark.parametrize("target", ["-", "/dev/stdout"])
def test_a_figure_to_stdout_is_refused_as_such(target):
    result = runner.invoke(app, ["evaluate", "coffee", "--plot", target])
    assert result.exit_code == 2
    assert "--plot: a figure cannot go to stdout ('-'): it is a picture file, such as fig.png" in result.output


def test_an_output_that_is_where_stdout_goes_or_another_descriptor_is_refused(tmp_path):
    # Replaced by the rename, the shell's >> file lost what it held and what altl printed to it
    import subprocess
    import sys

    log = tmp_path / "log.txt"
    log.write_text("earlier\n")
    for target, said in ((str(log), "is where standard output goes (the shell's > or >>)"),
                         ("/dev/stderr", "is a descriptor of altl's own")):
        with log.open("a") as f:
            proc = subprocess.run([sys.executable, "-m", "altl", "evaluate", "coffee", "--json", target], stdout=f,
                                  stderr=subprocess.PIPE, text=True, timeout=300)
        assert proc.returncode == 2 and said in proc.stderr, proc.stderr
    assert log.read_text() == "earlier\n"
