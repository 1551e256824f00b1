"""Batch evaluation: workers, a Dask cluster, noise and recovery, plots, the summary."""

from __future__ import annotations

import csv
import json
import os
import re
import shutil
import signal
import subprocess
import sys

import pytest
from typer.testing import CliRunner

from altl.cli.app import app
from altl.evaluation.runner import Progress, TrialsStopped, make_specs, run_trials
from altl.evaluation.summary import summarize
from altl.files.taskfile import bundled_tasks_dir

runner = CliRunner()


def _strip(runs):
    return [{k: v for k, v in r.items() if k not in ("seconds", "physics_seconds")} for r in runs]


@pytest.fixture(scope="module")
def specs():
    return make_specs(["tasks/coffee.yaml", "tasks/sandwich.yaml"], ["paper", "per-action"], [0.0, 0.1],
                      trials=2, seed=11, scene="random", demos=1)


@pytest.fixture(scope="module")
def serial(specs):
    return run_trials(specs, workers=1)


def test_two_workers_give_the_same_runs_as_one(specs, serial):
    assert _strip(run_trials(specs, workers=2)) == _strip(serial)


def test_a_dask_local_cluster_gives_the_same_runs(specs, serial):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c:
        runs = run_trials(specs, dask_address=c.scheduler_address)
    assert _strip(runs) == _strip(serial)


def test_a_trial_lost_with_its_dask_workers_stops_the_batch_keeping_what_finished():
    distributed = pytest.importorskip("dask.distributed")
    import dask

    many = make_specs(["tasks/sandwich.yaml"], ["paper"], [0.0], trials=3000, seed=0, scene="random", demos=1)
    # The scheduler gives up on a trial the first time a worker dies running it (it retries 3 times by default).
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}), distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c:
        done: list[dict] = []

        def kill_a_worker_after_ten(run: dict) -> None:  # each worker has trials queued by then
            done.append(run)
            if len(done) == 10:
                os.kill(next(iter(c.scheduler.workers.values())).pid, signal.SIGKILL)

        with pytest.raises(TrialsStopped) as stop:
            run_trials(many, dask_address=c.scheduler_address, progress=Progress(kill_a_worker_after_ten))
    assert stop.value.exit_code == 1
    assert re.fullmatch(r"the Dask workers running sandwich paper noise 0 trial \d+ died, and the scheduler gave up "
                        r"on it: \d+ of 3000 runs finished and are kept", str(stop.value)), str(stop.value)
    assert 10 <= len(stop.value.runs) < 3000
    kept = stop.value.runs[:20]  # the kept runs are whole runs, as one worker computes them
    assert _strip(kept) == _strip(run_trials([s for s in many if s.trial in {r["trial"] for r in kept}]))


def test_unreachable_dask_scheduler_is_a_clear_error():
    result = runner.invoke(app, ["evaluate", "coffee", "--dask", "tcp://127.0.0.1:1"])
    assert result.exit_code == 1 and "Dask scheduler" in result.output


def test_same_trial_sees_the_same_scene_whatever_the_strategy(serial):
    by = {}
    for r in serial:
        by.setdefault((r["task"], r["noise"], r["trial"]), set()).add(json.dumps(r["scene_objects"]))
    assert all(len(scenes) == 1 for scenes in by.values())


def test_summary_has_one_row_per_task_strategy_noise(serial):
    rows = summarize(serial)
    assert len(rows) == 2 * 2 * 2
    for row in rows:
        assert row["runs"] == 2 and 0.0 <= row["correct"] <= 1.0
        assert row["answers"]["total"]["mean"] >= row["answers"]["label"]["mean"]


def test_per_action_needs_no_more_executions_than_paper(serial):
    for task in ("serve-coffee", "make-sandwich"):
        ex = {s: [r["executions"] for r in serial if r["task"] == task and r["strategy"] == s and r["noise"] == 0]
              for s in ("paper", "per-action")}
        assert all(pa <= p for pa, p in zip(ex["per-action"], ex["paper"], strict=True))


def test_verify_recovery_catches_wrong_answers_that_rebuild_alone_does_not():
    def correct(recovery):
        specs = make_specs(["tasks/coffee.yaml"], ["paper"], [0.2], trials=40, seed=3, scene="random", demos=1,
                           recoveries=(recovery,))
        return sum(r["correct"] for r in run_trials(specs))

    assert correct("verify") > correct("none")


def test_plot_draws_both_figures(tmp_path):
    png = tmp_path / "noise.png"
    result = runner.invoke(app, ["evaluate", "coffee", "--scene", "random", "--trials", "3", "--noise", "0,0.2",
                                 "--recovery", "rebuild,verify", "--strategy", "paper,random", "--plot", str(png)])
    assert result.exit_code == 0, result.output
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000


def test_record_dir_writes_one_session_per_run(tmp_path):
    result = runner.invoke(app, ["evaluate", "coffee", "--trials", "3", "--record", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert len(list(tmp_path.glob("*.mcap"))) == 3
    again = runner.invoke(app, ["evaluate", "coffee", "--trials", "3", "--record", str(tmp_path)])
    assert again.exit_code == 2 and "exists" in again.output


def test_a_dask_worker_in_another_folder_reads_and_writes_the_paths_given_here(tmp_path, monkeypatch):
    distributed = pytest.importorskip("dask.distributed")
    here, elsewhere = tmp_path / "here", tmp_path / "elsewhere"
    shutil.copytree(bundled_tasks_dir(), here / "tasks")
    elsewhere.mkdir()
    monkeypatch.chdir(here)
    specs = make_specs(["tasks/coffee.yaml"], ["paper"], [0.0], trials=2, seed=3, scene="random", demos=1,
                       record_dir="rec")
    with distributed.LocalCluster(n_workers=0, dashboard_address=None) as c:
        worker = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", c.scheduler_address,
                                   "--nthreads", "1", "--no-dashboard"], cwd=elsewhere,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            with distributed.Client(c.scheduler_address) as client:
                client.wait_for_workers(1, timeout=60)
            runs = run_trials(specs, dask_address=c.scheduler_address)
        finally:
            worker.terminate()
            worker.wait(timeout=60)
    assert [r["task_file"] for r in runs] == ["tasks/coffee.yaml"] * 2
    assert [r["session_file"] for r in runs] == [f"rec/serve-coffee-paper-n0-s3-t000{t}.mcap" for t in (0, 1)]
    assert all((here / r["session_file"]).is_file() for r in runs) and not (elsewhere / "rec").exists()
    local = run_trials(make_specs(["tasks/coffee.yaml"], ["paper"], [0.0], trials=2, seed=3, scene="random", demos=1))
    assert [{k: v for k, v in r.items() if k != "session_file"} for r in _strip(runs)] == _strip(local)


def test_noise_one_half_runs_and_states_no_noisy_bound(tmp_path):
    # At noise 0.5 an answer carries no information: no number of answers bounds the learning.
    out = tmp_path / "runs.json"
    result = runner.invoke(app, ["evaluate", "sandwich", "--trials", "2", "--noise", "0.5", "--json", str(out)])
    assert result.exit_code == 0, result.output
    summary = json.loads(out.read_text())["summary"][0]
    assert summary["noise"] == 0.5 and summary["noisy_bound"]["mean"] is None
    assert summary["bound_bits"]["mean"] > 0


def test_passive_learning_that_uses_up_its_demonstrations_says_so(tmp_path):
    out = tmp_path / "runs.json"
    result = runner.invoke(app, ["evaluate", "sandwich", "--strategy", "passive", "--set", "passive_max_demos=2",
                                 "--json", str(out)])
    assert result.exit_code == 0, result.output
    run = json.loads(out.read_text())["runs"][0]
    assert run["queries"]["demo"] == 2 and not run["converged"] and run["stopped_by"] == "demo-budget"


def test_without_noise_every_recovery_rule_runs_and_the_plot_shows_each(tmp_path):
    # verify asks a checking demonstration even when no answer is wrong: it is not the same as none
    png = tmp_path / "rules.png"
    result = runner.invoke(app, ["evaluate", "coffee", "--scene", "random", "--trials", "4", "--noise", "0,0.2",
                                 "--recovery", "none,verify", "--json", "-", "--plot", str(png)])
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    rows = {(s["noise"], s["recovery"]): s for s in doc["summary"]}
    assert sorted(rows) == [(0.0, "none"), (0.0, "verify"), (0.2, "none"), (0.2, "verify")]
    assert all(s["runs"] == 4 for s in rows.values())
    demos = {rule: [r["queries"]["demo"] for r in doc["runs"] if r["noise"] == 0 and r["recovery"] == rule]
             for rule in ("none", "verify")}
    assert all(v >= n + 1 for v, n in zip(demos["verify"], demos["none"], strict=True))  # the check it asks
    with open(png.with_suffix(".csv"), newline="") as f:
        plotted = list(csv.DictReader(f))
    correct = {(r["recovery"], float(r["noise"])): int(r["n"]) for r in plotted if r["panel"] == "correct"}
    assert correct == {("none", 0.0): 4, ("none", 0.2): 4, ("verify", 0.0): 4, ("verify", 0.2): 4}
    curves = {r["recovery"] for r in plotted if r["panel"] == "hypotheses"}
    assert curves == {"none", "verify"}  # one curve per rule at noise 0, not both rules' runs pooled
    assert {int(r["n"]) for r in plotted if r["panel"] == "hypotheses"} == {4}
