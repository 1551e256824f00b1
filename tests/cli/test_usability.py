"""What a new user hits first: output paths, closed stdin, missing extras, bugs, help texts.

Run through a real ``python -m altl`` process where the fault is in the process (closed stdin,
unwritable paths, a missing package).
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from altl.cli import app

ROOT = Path(__file__).resolve().parents[2]


def altl(*args: str, stdin: int | None = None, env: dict[str, str] | None = None,
         cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "altl", *args], capture_output=True, text=True, timeout=120,
                          stdin=stdin, env={**os.environ, "COLUMNS": "100", **(env or {})}, cwd=cwd or ROOT)


def one_error_line(result: subprocess.CompletedProcess[str]) -> str:
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("altl: error:") and "Traceback" not in result.stderr
    return lines[0]


def test_json_into_a_missing_folder_creates_it(tmp_path):
    target = tmp_path / "new" / "deeper" / "runs.json"
    result = altl("evaluate", "coffee", "--json", str(target))
    assert result.returncode == 0, result.stderr
    assert len(json.loads(target.read_text())["runs"]) == 1


@pytest.mark.parametrize("option", ["--json", "--plot"])
def test_an_unwritable_output_is_one_line_before_any_trial(tmp_path, option):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    result = altl("evaluate", "--scene", "random", "--trials", "500", option, str(blocker / "x.out"))
    assert result.returncode == 2
    line = one_error_line(result)
    assert option in line and "a-file" in line
    assert "evaluating" not in result.stderr  # refused before the first trial


def test_record_into_a_file_is_one_line(tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    result = altl("evaluate", "coffee", "--record", str(blocker))
    assert result.returncode == 2
    assert "--record" in one_error_line(result)


def test_teach_with_stdin_closed_saves_and_stops(tmp_path):
    out = tmp_path / "closed.mcap"
    result = subprocess.run(f"'{sys.executable}' -m altl teach coffee --out '{out}' <&-", shell=True,
                            capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr and out.exists()
    assert "end of input" in result.stdout


def test_replay_step_with_stdin_closed_prints_the_table():
    session = ROOT / "sessions" / "paper-coffee.mcap"
    result = subprocess.run(f"'{sys.executable}' -m altl replay '{session}' --step <&-", shell=True,
                            capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert result.returncode == 0, result.stderr
    assert "replay matches the record" in result.stderr and "AL 1" in result.stdout


def test_a_missing_plot_extra_is_named_whole_before_any_trial(tmp_path):
    fake = tmp_path / "no-matplotlib" / "matplotlib"
    fake.mkdir(parents=True)
    (fake / "__init__.py").write_text("raise ImportError('matplotlib is not installed')\n")
    env = {"PYTHONPATH": f"{fake.parent}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    result = altl("evaluate", "--scene", "random", "--trials", "500", "--plot", str(tmp_path / "p.png"), env=env)
    assert result.returncode == 1
    assert "pip install 'altl[plot]'" in one_error_line(result)
    assert "evaluating" not in result.stderr


def test_a_bug_is_one_line_naming_debug_and_the_traceback_with_debug():
    code = ("import altl.cli.commands.files as f\n"
            "def broken(name):\n    raise KeyError('boom')\n"
            "f._path = broken\n"
            "from altl.cli.app import main\nmain()\n")
    plain = subprocess.run([sys.executable, "-c", code, "validate", "sandwich"], capture_output=True,
                           text=True, timeout=60, cwd=ROOT)
    assert plain.returncode == 1
    line = one_error_line(plain)
    assert "internal error (KeyError" in line and "--debug" in line
    debug = subprocess.run([sys.executable, "-c", code, "--debug", "validate", "sandwich"], capture_output=True,
                           text=True, timeout=60, cwd=ROOT)
    assert debug.returncode == 1 and "Traceback" in debug.stderr and "KeyError: 'boom'" in debug.stderr


def test_validate_accepts_bundled_task_names():
    result = CliRunner().invoke(app, ["validate", "sandwich", "coffee"])
    assert result.exit_code == 0, result.output
    assert "make-sandwich" in result.stdout and "serve-coffee" in result.stdout


def test_markup_in_a_user_path_is_printed_as_text(tmp_path):
    result = altl("validate", str(tmp_path / "odd[/]name[bold].yaml"))
    assert result.returncode == 2
    assert "odd[/]name[bold].yaml" in one_error_line(result)


def test_help_names_every_recovery_rule_the_extras_and_no_bool_metavar():
    runner = CliRunner()
    evaluate = runner.invoke(app, ["evaluate", "--help"], env={"COLUMNS": "200"}).stdout
    assert "rebuild, verify or none" in evaluate
    assert "altl[dask]" in evaluate and "altl[plot]" in evaluate
    for command in ("evaluate", "replay", "teach", "validate"):
        assert "<bool>" not in runner.invoke(app, [command, "--help"], env={"COLUMNS": "200"}).stdout
    root = runner.invoke(app, ["--help"], env={"COLUMNS": "200"}).stdout
    assert "--install-completion" in root and "<bool>" not in root


def _option_help(command: str, option: str) -> str:
    """The help of ``option`` of ``command``, on one line (wide enough not to wrap)."""
    text = CliRunner().invoke(app, [command, "--help"], env={"COLUMNS": "400"}).stdout
    [row] = [line for line in text.splitlines() if re.match(rf"^│ {option}\s", line)]
    return " ".join(row.strip("│ ").split()[2:])  # past the option and its type


def test_help_lists_the_strategies_teachers_and_recovery_rules_registered_now(monkeypatch):
    # a list written into the help went stale as soon as a strategy, teacher or rule was added
    from altl.learning import recovery
    from altl.learning.strategies import STRATEGIES, get_strategy, register_strategy
    from altl.teachers.registry import TEACHERS, register_teacher

    assert "cautious" not in _option_help("evaluate", "--recovery")
    register_strategy("mine", type(get_strategy("paper")))
    register_teacher("my-teacher", TEACHERS["oracle"])
    monkeypatch.setattr(recovery, "RECOVERY_RULES", (*recovery.RECOVERY_RULES, "cautious"))
    try:
        for command in ("evaluate", "teach"):
            said = _option_help(command, "--strategy")
            assert ", or one an installed plug-in adds: mine" in said, said  # after the built-in ones, whichever
        assert ", or one an installed plug-in adds: my-teacher" in _option_help("evaluate", "--teacher")
        assert "rebuild, verify, none or cautious" in _option_help("evaluate", "--recovery")
    finally:
        STRATEGIES.pop("mine", None)
        TEACHERS.pop("my-teacher", None)
    assert "mine" not in _option_help("teach", "--strategy")  # the help says what is registered when it is shown


@pytest.mark.parametrize("command", ["evaluate", "validate", "show", "teach", "replay", "recover", "export"])
def test_a_usage_line_marks_a_repeated_argument_once(command):
    usage = next(line for line in CliRunner().invoke(app, [command, "--help"]).stdout.splitlines() if "Usage" in line)
    assert "......" not in usage and "...}" not in usage, usage


@pytest.mark.parametrize("command", ["evaluate", "teach"])  # the commands with number ranges
def test_help_at_80_columns_leaves_the_descriptions_half_the_width(command):
    # a long type column ("<int range> [0<=x<=10000]") squeezed every description into 28 columns
    text = CliRunner().invoke(app, [command, "--help"], env={"COLUMNS": "80"}).stdout
    rows = re.finditer(r"^│ (--\S+)\s{2,}(\S.*?)\s{2,}([^\s│])", text, flags=re.M)  # option, type, description
    starts = [row.start(3) - row.start(0) for row in rows]
    assert starts and max(starts) <= 45, text


def test_a_full_disk_or_a_closed_stdout_is_one_line_not_an_internal_error():
    import subprocess
    import sys

    full = subprocess.run([sys.executable, "-m", "altl", "evaluate", "sandwich", "--trials", "1", "--csv", "/dev/full"],
                          capture_output=True, text=True, timeout=120)
    assert full.returncode == 1
    assert full.stderr.strip() == "altl: error: /dev/full: cannot write: No space left on device"
    closed = subprocess.run([sys.executable, "-m", "altl", "evaluate", "sandwich", "--trials", "1"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=120,
                            preexec_fn=lambda: os.close(1))
    assert closed.returncode == 2 and "standard output is closed" in closed.stderr and "internal" not in closed.stderr


def test_a_reader_that_stops_reading_ends_altl_quietly_with_the_code_of_sigpipe():
    import signal
    import subprocess
    import sys

    # about 160 kB, more than a pipe holds (64 KiB): altl is still writing when the reader stops (300 runs'
    # --csv, 54 kB, fit whole, and on a busy machine altl could finish first and exit 0)
    process = subprocess.Popen([sys.executable, "-m", "altl", "evaluate", "sandwich", "--trials", "100",
                                "--queries-csv", "-"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert process.stdout is not None and process.stderr is not None
    process.stdout.read(10)
    process.stdout.close()  # as `| head -c 10` does
    err = process.stderr.read().decode()
    assert process.wait(timeout=120) == 128 + signal.SIGPIPE and err == ""


@pytest.mark.parametrize("args", [["--help"], ["evaluate", "--help"]])
def test_help_read_by_a_reader_that_stops_ends_with_the_code_of_sigpipe(args):
    import signal
    import subprocess
    import sys

    read, write = os.pipe()
    os.close(read)  # a reader gone before the first byte, as `| head -0` (the help is short enough to fit a pipe)
    try:
        process = subprocess.run([sys.executable, "-m", "altl", *args], stdout=write, stderr=subprocess.PIPE,
                                 text=True, timeout=60)
    finally:
        os.close(write)
    assert process.returncode == 128 + signal.SIGPIPE and process.stderr == ""
    whole = subprocess.run([sys.executable, "-m", "altl", *args], capture_output=True, text=True, timeout=60)
    assert whole.returncode == 0 and "Usage" in whole.stdout  # read to its end, help is a success


def test_a_deleted_current_folder_or_too_few_file_descriptors_are_named_not_called_a_write(tmp_path):
    import resource
    import subprocess
    import sys

    gone = tmp_path / "gone"
    gone.mkdir()
    deleted = subprocess.run([sys.executable, "-m", "altl", "evaluate", "sandwich", "--trials", "2", "--workers", "2"],
                             cwd=gone, preexec_fn=lambda: os.rmdir(gone), capture_output=True, text=True, timeout=300,
                             env={**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[2])})
    assert deleted.returncode == 1
    assert deleted.stderr == ("altl: error: the current folder no longer exists (it was deleted or moved): change to "
                              "one that does\n")
    few = subprocess.run([sys.executable, "-m", "altl", "evaluate", "sandwich", "--trials", "4", "--workers", "2"],
                         capture_output=True, text=True, timeout=300,
                         preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_NOFILE, (14, 14)))
    assert few.returncode == 1
    assert few.stderr.endswith("altl: error: too many open files for the limit of this process (Too many open files; "
                               "ulimit -n raises it)\n"), few.stderr


@pytest.mark.parametrize("args", [["--scene", "paper", "--json", "-"], ["--scene", "random", "--trials", "20"]],
                         ids=["json", "table"])
def test_standard_output_cut_off_by_a_file_size_limit_is_an_error_not_a_success(tmp_path, args):
    # Python's buffered writer took the short write a limit allows as the whole: exit 0, the JSON cut off
    import resource
    import subprocess
    import sys

    def limited() -> None:
        resource.setrlimit(resource.RLIMIT_FSIZE, (1024, 1024))

    with open(tmp_path / "out", "wb") as out:
        proc = subprocess.run([sys.executable, "-m", "altl", "evaluate", "sandwich", *args], stdout=out,
                              stderr=subprocess.PIPE, text=True, timeout=300, preexec_fn=limited)
    assert proc.returncode == 1
    assert proc.stderr.endswith("altl: error: standard output: cannot write: File too large\n"), proc.stderr
    assert "Exception ignored" not in proc.stderr and "Traceback" not in proc.stderr
