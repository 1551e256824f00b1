"""Signals and full disks against a real ``python -m altl``: one clear line, nothing acknowledged lost.

Ctrl-C is sent to the process group, as a terminal does; the workers' fate is read from /proc (a
worker that died but was not reaped by this container's init shows as a zombie, which is dead).
"""

from __future__ import annotations

import contextlib
import csv
import json
import os
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from altl.cli.app import app

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc")


def start(*args: str, stdin: str | None = None, **kw: object) -> subprocess.Popen[str]:
    return subprocess.Popen([sys.executable, "-m", "altl", *args], cwd=ROOT, text=True, start_new_session=True,
                            stdin=subprocess.PIPE if stdin is not None else subprocess.DEVNULL,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, **kw)


def children(pid: int) -> list[int]:
    """Every process below ``pid``: workers may be started by a fork server, a child of altl's own."""
    parents: dict[int, int] = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                fields = Path(f"/proc/{entry}/stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            parents[int(entry)] = int(fields[1])
    found, frontier = [], [pid]
    while frontier:
        below = [p for p, parent in parents.items() if parent in frontier]
        found += below
        frontier = below
    return found


def running(pid: int) -> bool:
    """Alive and not a zombie."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def wait_for_workers(process: subprocess.Popen[str], n: int, timeout: float = 60) -> list[int]:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        kids = [k for k in children(process.pid) if running(k)]
        if len(kids) >= n + 1:  # the workers and multiprocessing's resource tracker (and fork server)
            time.sleep(3)  # let the workers finish starting and take trials
            return kids
        time.sleep(0.2)
    raise AssertionError("the workers did not start")


def wait_for_cpu(process: subprocess.Popen[str], seconds: float, timeout: float = 120) -> None:
    """Until ``process`` has used ``seconds`` of CPU: trials take CPU, however loaded the machine is."""
    tick, end = os.sysconf("SC_CLK_TCK"), time.monotonic() + timeout
    while time.monotonic() < end and process.poll() is None:
        fields = Path(f"/proc/{process.pid}/stat").read_text().rsplit(")", 1)[1].split()
        if (int(fields[11]) + int(fields[12])) / tick >= seconds:
            return
        time.sleep(0.1)
    raise AssertionError("the process did not get going")


def error_line(process: subprocess.Popen[str], timeout: float = 20) -> str:
    _, err = process.communicate(timeout=timeout)
    lines = [line for line in err.strip().splitlines() if line]
    assert len(lines) >= 1 and lines[-1].startswith("altl: error: "), err
    assert "Traceback" not in err, err
    return lines[-1]


EVALUATE = ("evaluate", "sandwich", "--trials", "400")


def test_ctrl_c_with_workers_stops_at_once_and_leaves_no_worker(tmp_path):
    process = start(*EVALUATE, "--workers", "2", "--json", str(tmp_path / "runs.json"))
    kids = wait_for_workers(process, 2)
    sent = time.monotonic()
    os.killpg(process.pid, signal.SIGINT)
    line = error_line(process)
    assert time.monotonic() - sent < 10  # it used to run every queued trial first (minutes here)
    assert process.returncode == 130
    assert "interrupted (Ctrl-C)" in line and "of 400 runs finished and are kept" in line
    time.sleep(0.5)
    assert not [k for k in kids if running(k)]
    if (tmp_path / "runs.json").exists():
        assert json.loads((tmp_path / "runs.json").read_text())["partial"] is True


@pytest.mark.parametrize(("workers", "sig"), [("1", signal.SIGINT), ("2", signal.SIGINT), ("2", signal.SIGTERM)])
def test_a_stop_leaves_a_session_file_for_every_kept_run_and_for_no_other(tmp_path, workers, sig):
    from altl.files.sessionfile import read_session

    out, record = tmp_path / "runs.json", tmp_path / "rec"
    process = start(*EVALUATE, "--json", str(out), "--record", str(record), "--workers", workers)
    end = time.monotonic() + 60
    while time.monotonic() < end and len(list(record.glob("*.mcap"))) < 3:
        time.sleep(0.05)
    os.killpg(process.pid, sig) if sig == signal.SIGINT else process.send_signal(sig)
    error_line(process)
    assert process.returncode == 128 + sig
    kept = json.loads(out.read_text())["runs"]
    assert sorted(p.name for p in record.glob("*.mcap")) == sorted(Path(r["session_file"]).name for r in kept)
    assert all(read_session(p).complete for p in record.glob("*.mcap"))


def test_ctrl_c_keeps_and_writes_the_runs_finished_so_far(tmp_path):
    out = tmp_path / "runs.json"
    process = start(*EVALUATE, "--json", str(out))
    wait_for_cpu(process, 4)  # start-up takes under 1 s of CPU, a sandwich trial well under 0.1 s
    os.killpg(process.pid, signal.SIGINT)
    line = error_line(process)
    assert process.returncode == 130
    doc = json.loads(out.read_text())
    assert doc["partial"] is True
    assert 0 < len(doc["runs"]) < 400
    assert f"{len(doc['runs'])} of 400 runs finished" in line
    assert [r["trial"] for r in doc["runs"]] == list(range(len(doc["runs"])))


@pytest.mark.parametrize(("sig", "code", "said"), [(signal.SIGTERM, 143, "terminated (SIGTERM)"),
                                                    (signal.SIGHUP, 129, "hung up (SIGHUP)")])
def test_sigterm_or_sighup_takes_the_workers_with_it(sig, code, said):
    process = start(*EVALUATE, "--workers", "2")
    kids = wait_for_workers(process, 2)
    process.send_signal(sig)
    line = error_line(process)
    assert process.returncode == code
    assert said in line
    time.sleep(0.5)
    assert not [k for k in kids if running(k)]


def test_workers_die_when_the_main_process_is_killed():
    process = start(*EVALUATE, "--workers", "2")
    kids = wait_for_workers(process, 2)
    process.kill()
    process.communicate(timeout=20)
    end = time.monotonic() + 10
    while [k for k in kids if running(k)] and time.monotonic() < end:
        time.sleep(0.2)
    assert not [k for k in kids if running(k)]


def test_a_killed_worker_is_one_line_naming_what_was_lost():
    process = start(*EVALUATE, "--workers", "2")
    kids = wait_for_workers(process, 2)
    workers = [k for k in kids if "resource_tracker" not in Path(f"/proc/{k}/cmdline").read_text()]
    os.kill(workers[0], signal.SIGKILL)
    line = error_line(process)
    assert process.returncode == 1
    assert "a worker process died" in line and "sandwich paper noise 0 trial" in line
    assert "BrokenProcessPool" not in line


def _file_limit(size: int):  # noqa: ANN202 - a preexec_fn
    def apply() -> None:
        # A real full disk gives ENOSPC; a size limit gives SIGXFSZ first, which would kill at once.
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (size, size))

    return apply


def test_teach_on_a_full_disk_is_one_line_and_keeps_what_was_written(tmp_path):
    out = tmp_path / "s.mcap"
    process = start("teach", "--out", str(out), stdin="", preexec_fn=_file_limit(6000))
    _, err = process.communicate("y\n" * 60, timeout=60)
    line = err.strip().splitlines()[-1]
    assert line.startswith("altl: error: ") and "Traceback" not in err, err
    assert process.returncode == 2
    assert f"{out}: cannot write the session file (File too large)" in line
    replayed = subprocess.run([sys.executable, "-m", "altl", "replay", str(out)], cwd=ROOT, capture_output=True,
                              text=True, timeout=60)
    assert replayed.returncode == 0, replayed.stderr  # every message flushed before the failure replays
    assert "replay matches the record" in replayed.stderr


def test_evaluate_record_on_a_full_disk_is_one_line(tmp_path):
    process = start(*EVALUATE[:2], "--trials", "2", "--record", str(tmp_path / "rec"),
                    preexec_fn=_file_limit(6000))
    line = error_line(process, timeout=60)
    assert process.returncode == 2
    assert "cannot write the session file (File too large)" in line


def test_recover_on_a_full_disk_leaves_no_target_and_a_retry_works(tmp_path):
    target = tmp_path / "fixed.mcap"
    process = start("recover", "sessions/paper-sandwich.mcap", str(target), preexec_fn=_file_limit(6000))
    line = error_line(process)
    assert process.returncode == 2
    assert "cannot write the recovered file (File too large)" in line
    assert not target.exists()
    again = start("recover", "sessions/paper-sandwich.mcap", str(target))
    again.communicate(timeout=60)
    assert again.returncode == 0 and target.stat().st_size > 6000


@pytest.mark.parametrize(("sig", "code", "said", "recorded"), [
    (signal.SIGINT, 130, "interrupted", "interrupted (Ctrl-C)"),
    (signal.SIGTERM, 143, "terminated (SIGTERM)", "terminated (SIGTERM)"),
    (signal.SIGHUP, 129, "hung up (SIGHUP)", "hung up (SIGHUP)")])
def test_teach_stopped_by_a_signal_finishes_the_file_with_every_answer(tmp_path, sig, code, said, recorded):
    from altl.files.sessionfile import read_session

    out = tmp_path / "s.mcap"
    process = start("teach", "--out", str(out), stdin="")
    process.stdin.write("4\n3\n2\n1\ny\ny\n")  # the demonstration, two answers, then it waits for more
    process.stdin.flush()
    end = time.monotonic() + 60
    while time.monotonic() < end and len([t for t, _ in _messages(out) if t == "/altl/answer"]) < 2:
        time.sleep(0.2)
    assert len([t for t, _ in _messages(out) if t == "/altl/answer"]) == 2
    os.killpg(process.pid, sig) if sig == signal.SIGINT else process.send_signal(sig)
    for _ in range(3):  # impatient repeats while the file is being finished change nothing
        time.sleep(0.01)
        with contextlib.suppress(ProcessLookupError):
            process.send_signal(sig)
    _, err = process.communicate(timeout=30)
    assert process.returncode == code, err
    assert f"{said}; the session so far is saved in {out}" in err and "Traceback" not in err
    record = read_session(out)
    assert record.complete  # finished with footer, not merely cut off
    assert len(record.by_topic("/altl/answer")) == 2
    # replay and export say that a signal stopped it, not that the teacher ended it
    exported = CliRunner().invoke(app, ["export", str(out), "--csv", str(tmp_path / "s.csv")])
    assert exported.exit_code == 0, exported.output
    with open(tmp_path / "s.csv", newline="") as f:
        assert [row["stopped_by"] for row in csv.DictReader(f)] == [f"signal: {recorded}"]
    replayed = CliRunner().invoke(app, ["replay", str(out), "--json"])
    assert replayed.exit_code == 0, replayed.output
    run = json.loads(replayed.stdout)
    assert run["stopped_by"] == f"signal: {recorded}"
    assert run["replay"]["end_note"].endswith(f"; the session was stopped: {recorded}")
    table = CliRunner().invoke(app, ["replay", str(out)], env={"COLUMNS": "200"})
    assert table.exit_code == 0
    assert f"after AL 1: the session was stopped: {recorded}; nothing after it was recorded" in table.output


def _messages(path: Path) -> list[tuple[str, object]]:
    from altl.errors import AltlError
    from altl.files.sessionfile import read_session

    try:
        return read_session(path).messages
    except AltlError:
        return []


def _scheduler_tasks(client, state: str | None = None) -> int:  # noqa: ANN001 - a dask Client
    return client.run_on_scheduler(lambda dask_scheduler, state=state: sum(
        1 for t in dask_scheduler.tasks.values() if state is None or t.state == state))


@pytest.mark.parametrize(("sig", "code", "said"), [(signal.SIGINT, 130, "interrupted (Ctrl-C)"),
                                                   (signal.SIGTERM, 143, "terminated (SIGTERM)")])
def test_a_signal_on_dask_keeps_the_finished_runs_and_cancels_the_rest(tmp_path, sig, code, said):
    distributed = pytest.importorskip("dask.distributed")
    from altl.files.sessionfile import read_session

    out, record = tmp_path / "runs.json", tmp_path / "rec"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c, \
            distributed.Client(c) as client:
        process = start("evaluate", "sandwich", "--trials", "5000", "--dask", c.scheduler_address, "--json", str(out),
                        "--record", str(record))
        end = time.monotonic() + 60
        while _scheduler_tasks(client, "memory") < 20 and time.monotonic() < end:  # trials have finished
            time.sleep(0.1)
        os.killpg(process.pid, sig) if sig == signal.SIGINT else process.send_signal(sig)
        line = error_line(process)
        assert process.returncode == code and said in line and "of 5000 runs finished and are kept" in line, line
        doc = json.loads(out.read_text())
        assert doc["partial"] is True and 0 < len(doc["runs"]) < 5000
        assert f"{len(doc['runs'])} of 5000 runs finished" in line
        end = time.monotonic() + 10
        while _scheduler_tasks(client) and time.monotonic() < end:  # the queued trials are forgotten
            time.sleep(0.1)
        assert _scheduler_tasks(client) == 0
        # The trials the workers were running when the signal came have finished by now: each is kept
        # with its file, or its file is gone.
        files = sorted(p.name for p in record.glob("*.mcap"))
        assert files == sorted(Path(r["session_file"]).name for r in doc["runs"])
        assert all(read_session(record / name).complete for name in files)


def test_a_stop_dropped_while_altl_starts_ends_it_with_the_code_of_ctrl_c(tmp_path):
    # A Ctrl-C landing in importlib's callbacks was printed as "Exception ignored" and lost: the batch ran
    script = (
        "import os, signal, sys, time\n"
        "from altl.core.stops import catch_stops_from_start\n"
        "catch_stops_from_start((signal.SIGINT,))\n"
        "class Dropped:\n"
        "    def __del__(self):\n"
        "        os.kill(os.getpid(), signal.SIGINT)\n"
        "        end = time.monotonic() + 2\n"
        "        while time.monotonic() < end: pass\n"
        "Dropped()\n"
        "sys.argv = ['altl', 'evaluate', 'sandwich', '--trials', '3', '--json', 'k.json']\n"
        "from altl.__main__ import main\n"
        "main()\n"
    )
    done = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert done.returncode == 130, done.stderr
    assert "Exception ignored" not in done.stderr and "Traceback" not in done.stderr
    assert not (tmp_path / "k.json").exists()  # stopped before any trial


@pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")  # dropped on purpose
def test_teach_stopped_before_anything_is_recorded_says_so(tmp_path):
    from altl.core.stops import raise_stopped

    class Dropped:
        def __del__(self):
            raise_stopped(signal.SIGINT, None)

    Dropped()  # a stop that arrived while teach was starting
    out = tmp_path / "s.mcap"
    result = CliRunner().invoke(app, ["teach", "--out", str(out)], input="")
    assert result.exit_code == 130
    assert "interrupted; nothing was recorded" in result.output and "saved in" not in result.output
    assert not out.exists()


def test_teach_whose_reader_stops_reading_says_where_the_session_is_and_records_why(tmp_path):
    # altl teach < answers | head: the screen's reader goes away mid-session (SIGPIPE's exit, as a Unix tool)
    out = tmp_path / "s.mcap"
    answers = tmp_path / "answers.txt"
    answers.write_text("\n" * 8 + "y\n" * 30)
    shell = f"{sys.executable} -m altl teach --out {out} < {answers} | head -300 > /dev/null; exit ${{PIPESTATUS[0]}}"
    proc = subprocess.run(["bash", "-c", shell], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 141, proc.stderr
    assert proc.stderr == f"output closed (SIGPIPE); the session so far is saved in {out}\n"
    replayed = CliRunner().invoke(app, ["replay", str(out), "--json"])
    assert replayed.exit_code == 0, replayed.output
    run = json.loads(replayed.stdout)
    assert run["stopped_by"] == "signal: output closed (SIGPIPE)" and run["queries"]["total"] > 0


def test_teach_whose_file_and_screen_both_meet_a_file_size_limit_is_one_line_not_a_traceback(tmp_path):
    out, screen = tmp_path / "s.mcap", tmp_path / "screen.txt"
    with screen.open("w") as f:
        proc = subprocess.run([sys.executable, "-m", "altl", "teach", "--out", str(out)], input="\n" * 8 + "y\n" * 60,
                              stdout=f, stderr=subprocess.PIPE, text=True, timeout=300, cwd=ROOT,
                              preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (12 << 10, 12 << 10)))
    assert proc.returncode == 2, proc.stderr
    assert "Exception ignored" not in proc.stderr and "Traceback" not in proc.stderr
    assert "cannot write the session file (File too large)" in proc.stderr
