"""Usage errors (an unknown option, a bad or missing value) are one ``altl: error:`` line, like every other."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from altl.cli.app import app

runner = CliRunner()

SESSIONS = Path(__file__).resolve().parents[2] / "sessions"


@pytest.mark.parametrize(("args", "says"), [
    (["evaluate", "--trials", "abc"], "--trials: input should be a valid integer"),
    (["evaluate", "--trials", "0"], "--trials:"),
    (["evaluate", "--trials", "9" * 23], "--trials: input should be less than or equal to 100000"),  # planned at once
    (["evaluate", "--workers", "1000"], "--workers: input should be less than or equal to 256"),
    (["evaluate", "--noise", "0,,0.1"], "--noise: an empty item in '0,,0.1'"),
    (["evaluate", "--dask", ""], "--dask: needs the scheduler's address"),
    (["evaluate", "--seed", "-1"], "--seed: must be from 0 to 2^63-1, got -1; see 'altl evaluate --help'"),
    (["teach", "--seed", str(2**63)], f"--seed: must be from 0 to 2^63-1, got {2**63}"),
    (["evaluate", "--sed", "1"], "no such option: --sed (Possible options: --scene, --seed, --set)"),
    (["teach", "--scene"], "option '--scene' requires an argument; see 'altl teach --help'"),
    (["replay"], "missing argument 'SESSION.mcap'; see 'altl replay --help'"),
    (["frobnicate"], "no such command 'frobnicate'; see 'altl --help'"),
    (["evalute"], "no such command 'evalute'. Did you mean 'evaluate', 'validate'? See 'altl --help'."),
    (["replay", str(SESSIONS / "paper-sandwich.mcap"), "--step", "--json"],
     "--step: --json writes the whole session at once, so there is nothing to step through"),
    (["show", "a", "b"], "unexpected extra argument"),
    (["--bogus"], "no such option: --bogus; see 'altl --help'"),
])
def test_a_usage_error_is_one_line_naming_what_is_wrong(args, says):
    result = runner.invoke(app, args, env={"COLUMNS": "80"})
    assert result.exit_code == 2
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1, result.output
    assert lines[0].startswith("altl: error: ") and says in lines[0], lines[0]


def test_a_bad_value_names_the_help_of_its_command():
    result = runner.invoke(app, ["evaluate", "--workers", "0"])
    assert result.output.strip().endswith("; see 'altl evaluate --help'"), result.output


def test_in_a_real_process_the_line_goes_to_stderr():
    done = subprocess.run([sys.executable, "-m", "altl", "evaluate", "--bogus"], capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 2 and done.stdout == ""
    # Click names the program as it was run
    assert done.stderr == "altl: error: no such option: --bogus; see 'python -m altl evaluate --help'\n"


def test_plain_altl_still_shows_its_help():
    result = runner.invoke(app, [])
    assert "Usage: altl" in result.output and "evaluate" in result.output and "altl: error" not in result.output


@pytest.mark.parametrize("command", [["evaluate", "coffee"], ["teach"], ["show", "coffee", "--scene", "random"]])
@pytest.mark.parametrize("seed", ["-1", str(2**63)])
def test_a_seed_no_session_file_can_hold_is_refused_before_anything_runs(command, seed, tmp_path):
    result = runner.invoke(app, [*command, "--seed", seed], input="")  # it was a numpy traceback for -1
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert result.exit_code == 2 and len(lines) == 1 and lines[0].startswith("altl: error: --seed: "), result.output


def test_the_largest_seed_is_recorded_and_replays(tmp_path):
    result = runner.invoke(app, ["evaluate", "coffee", "--scene", "random", "--seed", str(2**63 - 1),
                                 "--record", str(tmp_path)])
    assert result.exit_code == 0, result.output
    (session,) = tmp_path.glob("*.mcap")
    replayed = runner.invoke(app, ["replay", str(session)])
    assert replayed.exit_code == 0 and "replay matches the record" in replayed.output, replayed.output


@pytest.mark.parametrize("command", [["evaluate", "coffee"], ["teach"]])
def test_more_demonstrations_than_a_session_file_holds_are_refused(command):
    result = runner.invoke(app, [*command, "--demos", "10001"], input="")  # 10**6 ran for hours
    assert result.exit_code == 2 and result.output.startswith("altl: error: --demos: "), result.output


@pytest.mark.parametrize(("args", "says"), [
    (["teach", "--out", "-"], "--out: the session file cannot be stdout ('-'), where the robot talks to you; give a "
                              "file name (./- for a file named '-')"),
    (["recover", str(SESSIONS / "paper-sandwich.mcap"), "-"], "FIXED.mcap: the recovered session cannot be stdout"),
    (["evaluate", "sandwich", "--record", "-"], "--record: the sessions are files in a folder, not stdout ('-'); "
                                                "give a folder name (./- for a folder named '-')"),
])
def test_a_session_file_output_of_dash_is_refused_not_made_a_file_named_dash(tmp_path, monkeypatch, args, says):
    # `altl teach --out -` recorded to a file named '-' (and so did recover; --record made a folder '-')
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, args, input="")
    assert result.exit_code == 2
    assert result.output.startswith(f"altl: error: {says}") and result.output.count("\n") == 1, result.output
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("command", ["show", "validate", "evaluate"])
def test_a_session_file_given_as_a_task_is_named_as_one(command):
    # it said only "not UTF-8 text (byte 0x89)"
    result = runner.invoke(app, [command, str(SESSIONS / "paper-sandwich.mcap")])
    assert result.exit_code == 2
    assert result.output.strip().endswith("not UTF-8 text (byte 0x89): a session file (MCAP), which altl replay reads")


def test_an_error_about_a_path_with_a_newline_in_it_is_one_line(tmp_path):
    folder = tmp_path / "odd\nfolder"
    (folder / "domains").mkdir(parents=True)
    tasks = SESSIONS.parent / "tasks"
    (folder / "sandwich.yaml").write_text((tasks / "sandwich.yaml").read_text().replace("{shape: rectangle}",
                                                                                        "{shape: rectangl}", 1))
    (folder / "domains" / "blocks.yaml").write_text((tasks / "domains" / "blocks.yaml").read_text())
    result = subprocess.run([sys.executable, "-m", "altl", "validate", str(folder / "sandwich.yaml")],
                            capture_output=True, text=True, env={**os.environ, "COLUMNS": "1000"})
    assert result.returncode == 2
    assert result.stderr.splitlines() == [f"altl: error: {tmp_path}/odd\\nfolder/sandwich.yaml:11:23: "
                                          "actions[0].criteria.shape: 'rectangl' is not a value of shape (circle, "
                                          "triangle, rectangle, square)"]


@pytest.mark.parametrize("encoding", ["ascii", "latin-1"])
def test_an_output_encoding_without_unicode_prints_what_it_can_instead_of_an_internal_error(tmp_path, encoding):
    # A terminal in a legacy locale: a dash or a box's line it cannot encode is shown as '?'
    env = {**os.environ, "PYTHONIOENCODING": encoding, "COLUMNS": "80"}
    for args in (["validate", "tasks/sandwich.yaml"], ["evaluate", "coffee"],
                 ["teach", "--out", str(tmp_path / f"{encoding}.mcap")]):
        proc = subprocess.run([sys.executable, "-m", "altl", *args], cwd=SESSIONS.parent, env=env, capture_output=True,
                              stdin=subprocess.DEVNULL, timeout=300)
        assert proc.returncode == 0, proc.stderr
        assert b"internal error" not in proc.stderr and b"Traceback" not in proc.stderr
        text = proc.stdout.decode(encoding)
        assert ("task 'make-sandwich'" if args[0] == "validate" else "serve-coffee" if args[0] == "evaluate"
                else "Saved to") in text + proc.stderr.decode(encoding)


def test_a_table_on_stdout_is_utf8_data_whatever_the_terminals_encoding(tmp_path):
    # The look of a screen may fall back to '?', a table's data may not: it reads as a file of it would
    import shutil

    shutil.copytree(SESSIONS.parent / "tasks" / "domains", tmp_path / "domains")
    task = tmp_path / "kase.yaml"
    task.write_text((SESSIONS.parent / "tasks" / "sandwich.yaml").read_text(encoding="utf-8").replace(
        "name: make-sandwich", "name: käse-brot"), encoding="utf-8")
    proc = subprocess.run([sys.executable, "-m", "altl", "evaluate", str(task), "--scene", "paper", "--csv", "-"],
                          env={**os.environ, "PYTHONIOENCODING": "ascii"}, capture_output=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.decode("utf-8").splitlines()[1].startswith("käse-brot,paper,oracle,")


def test_a_value_the_library_refuses_is_named_by_its_parameter_there_and_by_its_option_here(tmp_path):
    from altl import InputError
    from altl.evaluation.runner import make_specs

    with pytest.raises(InputError) as caught:
        make_specs(["sandwich"], ["paper"], [2.0], trials=1, seed=0, scene=None, demos=2)
    assert caught.value.field == "noises" and str(caught.value) == "noises: 2.0 is not a probability in [0, 1]"
    with pytest.raises(InputError) as caught:
        make_specs(["sandwich"], ["nosuch"], [0.0], trials=1, seed=0, scene=None, demos=2)
    assert caught.value.field == "strategy" and str(caught.value).startswith("strategy: unknown strategy 'nosuch'")
    result = runner.invoke(app, ["evaluate", "sandwich", "--strategy", "nosuch", "--trials", "1"])
    assert result.exit_code == 2 and "altl: error: --strategy: unknown strategy 'nosuch'" in result.output
    result = runner.invoke(app, ["teach", "sandwich", "--scene", "kitchen", "--out", str(tmp_path / "s.mcap")])
    assert result.exit_code == 2
    assert "altl: error: --scene: task 'make-sandwich' has no scene 'kitchen'" in result.output
