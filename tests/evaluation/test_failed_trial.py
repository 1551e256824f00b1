"""A trial that fails stops the batch keeping what one worker would have: the runs before it, whatever the workers."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

from altl.evaluation.runner import TrialsStopped, make_specs, run_trials

TASKS = Path(__file__).resolve().parents[2] / "tasks"
TRIALS = 12


@pytest.fixture(scope="module")
def wide_task(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The sandwich with 80 cm large tiles and 17 objects a scene: some draws cannot be parked, most can."""
    folder = tmp_path_factory.mktemp("wide")
    shutil.copytree(TASKS / "domains", folder / "domains")
    blocks = folder / "domains" / "blocks.yaml"
    blocks.write_text(blocks.read_text().replace("large: {width: 12.0,", "large: {width: 80.0,"))
    task = folder / "wide.yaml"
    task.write_text((TASKS / "sandwich.yaml").read_text().replace("name: make-sandwich",
                                                                  "name: wide\noptions: {scene_objects: 17}"))
    return task


def _stopped(task: Path, record: Path, **how: object) -> tuple[TrialsStopped, set[str]]:
    specs = make_specs([str(task)], ["paper"], [0.0], trials=TRIALS, seed=0, scene="random", demos=1,
                       record_dir=str(record))
    with pytest.raises(TrialsStopped) as stop:
        run_trials(specs, **how)  # type: ignore[arg-type]
    return stop.value, {p.name for p in record.iterdir()}


def _strip(runs: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k not in ("seconds", "physics_seconds", "session_file")} for r in runs]


@pytest.fixture(scope="module")
def one_worker(wide_task: Path, tmp_path_factory: pytest.TempPathFactory) -> tuple[TrialsStopped, set[str], int]:
    stop, files = _stopped(wide_task, tmp_path_factory.mktemp("one"), workers=1)
    failed = int(re.search(r"trial (\d+)\); (\d+) of 12 runs finished", str(stop))[1])  # type: ignore[index]
    assert 2 <= failed < TRIALS - 2, str(stop)  # the setup means a failure with runs both before and after it
    return stop, files, failed


def test_one_worker_keeps_the_runs_before_the_trial_that_failed(one_worker):
    stop, files, failed = one_worker
    assert [r["trial"] for r in stop.runs] == list(range(failed))
    assert len(files) == failed and all(Path(r["session_file"]).name in files for r in stop.runs)
    assert stop.exit_code == 2 and "does not fit on the table" in str(stop)


@pytest.mark.parametrize("attempt", range(3))
def test_two_workers_keep_exactly_those_runs_and_files(wide_task, tmp_path, one_worker, attempt):
    # A failing draw fails at once, while the other worker is still running the trial before it: that
    # run used to be ended and lost, and a later one kept, so that the runs kept depended on timing.
    serial, serial_files, _ = one_worker
    stop, files = _stopped(wide_task, tmp_path / "two", workers=2)
    assert _strip(stop.runs) == _strip(serial.runs)
    assert files == serial_files
    assert str(stop) == str(serial) and stop.exit_code == serial.exit_code


def test_a_dask_cluster_keeps_exactly_those_runs_and_files(wide_task, tmp_path, one_worker):
    distributed = pytest.importorskip("dask.distributed")
    serial, serial_files, _ = one_worker
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c:
        stop, files = _stopped(wide_task, tmp_path / "dask", dask_address=c.scheduler_address)
    assert _strip(stop.runs) == _strip(serial.runs)
    assert files == serial_files
    assert str(stop) == str(serial)


def test_workers_started_from_a_script_without_the_main_guard_are_named_as_the_likely_cause(tmp_path):
    # Each worker imports the script that started it (spawn): unguarded, it starts workers of its own and dies
    import subprocess
    import sys

    script = tmp_path / "study.py"
    script.write_text("from altl.evaluation.runner import make_specs, run_trials\n"
                      f"specs = make_specs([{str(TASKS / 'coffee.yaml')!r}], ['paper'], [0.0], trials=2, seed=0, "
                      "scene=None, demos=1)\nrun_trials(specs, workers=2)\n")
    proc = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 1
    assert ("a worker process died (killed?, or it could not start: a script that runs trials in worker processes "
            "runs them under if __name__ == '__main__':, as each worker imports the script)") in proc.stderr
    guarded = script.read_text().replace("specs =", "if __name__ == '__main__':\n    specs =").replace(
        "\nrun_trials", "\n    run_trials")
    script.write_text(guarded)
    assert subprocess.run([sys.executable, str(script)], cwd=tmp_path, timeout=300).returncode == 0


@pytest.mark.parametrize("kind", ["strategy", "teacher"])
def test_a_plug_in_registered_in_this_process_is_refused_for_workers_before_any_trial(monkeypatch, tmp_path, kind):
    from altl.errors import InputError
    from altl.learning import strategies
    from altl.teachers import registry

    known = strategies.STRATEGIES if kind == "strategy" else registry.TEACHERS
    monkeypatch.setitem(known, "mine", known["random" if kind == "strategy" else "oracle"])  # as register_* adds it
    chosen = {"strategy": "mine"} if kind == "strategy" else {"teacher": "mine"}
    specs = make_specs([str(TASKS / "coffee.yaml")], [chosen.get("strategy", "paper")], [0.0], trials=2, seed=0,
                       scene=None, demos=1, record_dir=str(tmp_path / "rec"), teacher=chosen.get("teacher", "oracle"))
    with pytest.raises(InputError, match=f"the {kind} 'mine' is registered in this process \\(register_{kind}\\), "
                       "which worker processes do not see: run it with one worker"):
        run_trials(specs, workers=2)
    assert not (tmp_path / "rec").exists()
    assert len(run_trials(specs)) == 2  # in this process it is known


def test_fewer_than_one_worker_is_refused():
    from altl.errors import InputError

    specs = make_specs([str(TASKS / "coffee.yaml")], ["paper"], [0.0], trials=1, seed=0, scene=None, demos=1)
    with pytest.raises(InputError, match="workers: needs at least 1 worker, got 0"):
        run_trials(specs, workers=0)


@pytest.mark.parametrize(("change", "said"), [
    ({"strategies": "paper"}, "strategies: is a list, got the string 'paper'"),
    ({"noises": [float("nan")]}, "noises: nan is not a probability in [0, 1]"),
    ({"noises": [-1.0]}, "noises: -1.0 is not a probability in [0, 1]"),
    ({"trials": -1}, "trials: must be 0 or more, got -1"),
    ({"demos": -1}, "demos: must be 0 or more, got -1"),
    ({"strategies": ["nosuch"]}, "unknown strategy 'nosuch'"),
    ({"recoveries": ["cautious"]}, "recoveries: unknown recovery 'cautious'"),
])
def test_specs_no_trial_could_run_are_refused_as_they_are_made(change, said):
    from altl.errors import InputError

    given = {"task_paths": [str(TASKS / "coffee.yaml")], "strategies": ["paper"], "noises": [0.0], "trials": 1,
             "seed": 0, "scene": None, "demos": 1, **change}
    with pytest.raises(InputError, match=re.escape(said)):
        make_specs(given.pop("task_paths"), given.pop("strategies"), given.pop("noises"), **given)
