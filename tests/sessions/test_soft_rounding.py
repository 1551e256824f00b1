"""Under an assumed teacher error rounding decides nothing: no question worth no information, no
execution that deletes hypotheses; sessions recorded before that replay as they were made."""

from __future__ import annotations

import json
from pathlib import Path

from typer.testing import CliRunner

from altl.cli.app import app
from altl.core.options import task_options
from altl.files.sessionfile import read_session
from altl.learning.learner import Evidence, Learner

runner = CliRunner()
LABEL_ONLY = ["evaluate", "sandwich", "--strategy", "label-only", "--scene", "paper", "--teacher-error", "0.1"]


def _record(tmp_path: Path, name: str, *extra: str) -> Path:
    result = runner.invoke(app, [*LABEL_ONLY, *extra, "--record", str(tmp_path / name),
                                 "--json", str(tmp_path / f"{name}.json")])
    assert result.exit_code == 0, result.output
    (path,) = (tmp_path / name).glob("*.mcap")
    return path


def test_label_only_asks_nothing_worth_no_information_and_its_executions_delete_nothing(tmp_path):
    record = read_session(_record(tmp_path, "guarded"))
    gains = [m["info_gain"] for t, m in record.messages if t == "/altl/query" and m["kind"] in ("label", "feature")]
    assert gains and min(gains) > 1e-9  # the floor docs/method.md states
    executions = [m for t, m in record.messages if t == "/altl/update" and m["cause"] == "execution"]
    assert all(m["size_after"] == m["size_before"] for m in executions)
    # the same question again and again is no longer asked until its gain is rounding (76 answers before)
    run = json.loads((tmp_path / "guarded.json").read_text())["runs"][0]
    assert run["queries"]["label"] < 50


def test_an_execution_whose_probability_is_one_by_rounding_does_not_update(sandwich):
    from altl.learning.rounding import learns_from_execution

    options = task_options(sandwich, {"teacher_error": 0.1})
    d = sandwich.domain
    learner = Learner.start(sandwich, options)
    learner, _ = learner.observe(2, Evidence("demonstration", True, obj=d.parse_object("large red circle")))
    used = d.parse_object("small red circle", id=3)  # {size: large, …} reject it
    for _ in range(25):
        learner, _ = learner.observe(2, Evidence("label", True, obj=used))
    space = learner.spaces[2]
    _, prob = learner.best_object(2, [used])
    assert prob == 1.0 and not space.accepts(used).all()  # 1 by rounding, some hypotheses reject it
    assert not learns_from_execution(space, options, used, prob)
    legacy = task_options(sandwich, {"teacher_error": 0.1, "soft_rounding": "unguarded"})
    assert learns_from_execution(space, legacy, used, prob)


def test_a_session_recorded_before_the_option_replays_with_the_old_rule(tmp_path, without_option):
    old = _record(tmp_path, "unguarded", "--set", "soft_rounding=unguarded")
    legacy = tmp_path / "legacy.mcap"
    without_option(old, legacy, "soft_rounding")
    replayed = runner.invoke(app, ["replay", str(legacy), "--json"])
    assert replayed.exit_code == 0, replayed.output
    assert json.loads(replayed.stdout)["replay"]["matches"]
    stripped = tmp_path / "stripped.mcap"
    without_option(_record(tmp_path, "guarded"), stripped, "soft_rounding")
    assert runner.invoke(app, ["replay", str(stripped)]).exit_code == 1  # today's, replayed by the old rule
