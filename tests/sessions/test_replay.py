"""``altl replay`` and ``altl recover`` on recorded evaluate runs and on broken files."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from mcap.writer import Writer
from typer.testing import CliRunner

from altl.cli.app import app
from altl.files.sessionfile import read_session

runner = CliRunner()


@pytest.fixture(scope="module")
def recorded(tmp_path_factory) -> list[Path]:
    """Six recorded evaluate runs: both tasks, paper and random scenes, two strategies, some noise."""
    root = tmp_path_factory.mktemp("runs")
    for args in (["sandwich", "--scene", "random", "--trials", "2", "--strategy", "paper,per-action"],
                 ["coffee", "--trials", "1", "--noise", "0.2", "--seed", "4"]):
        result = runner.invoke(app, ["evaluate", *args, "--record", str(root), "--json", str(root / "x.json")])
        assert result.exit_code == 0, result.output
    return sorted(root.glob("*.mcap"))


def test_every_recorded_evaluate_run_replays_exactly(recorded):
    assert len(recorded) == 5
    for path in recorded:
        result = runner.invoke(app, ["replay", str(path), "--json"])
        assert result.exit_code == 0, (path, result.output)
        run = json.loads(result.stdout)
        assert run["replay"]["matches"] and run["replay"]["complete"]


def test_replayed_run_equals_the_evaluated_run(recorded, tmp_path):
    doc = json.loads((recorded[0].parent / "x.json").read_text())
    by_file = {Path(r["session_file"]).name: r for r in doc["runs"]}
    for path in recorded:
        if path.name not in by_file:
            continue
        run = json.loads(runner.invoke(app, ["replay", str(path), "--json"]).stdout)
        original = by_file[path.name]
        for key in ("version_space", "trace", "learned", "queries", "executions", "correct"):
            assert run[key] == original[key], key


def test_a_replayed_run_names_the_task_file_its_session_records(recorded):
    for path in recorded:
        run = json.loads(runner.invoke(app, ["replay", str(path), "--json"]).stdout)
        source = read_session(path).session["task"]["source"]
        assert source in ("sandwich.yaml", "coffee.yaml") and run["task_file"] == source
    committed = runner.invoke(app, ["replay", "sessions/paper-sandwich.mcap", "--json"])
    assert json.loads(committed.stdout)["task_file"] == "sandwich.yaml"


def _rewrite(src: Path, dst: Path, change) -> None:
    """Copy a session through mcap's own writer, letting ``change(topic, message)`` edit messages."""
    record = read_session(src)
    with dst.open("wb") as f:
        w = Writer(f)
        w.start()
        channels = {}
        for t, (topic, msg) in enumerate(record.messages):
            if topic not in channels:
                sid = w.register_schema(topic, "jsonschema", b"{}")
                channels[topic] = w.register_channel(topic, "json", sid)
            msg = change(topic, msg)
            w.add_message(channels[topic], log_time=t + 1, data=json.dumps(msg).encode(), publish_time=t + 1)
        w.finish()


def test_a_tampered_answer_is_reported_as_the_first_difference(recorded, tmp_path):
    flipped = {"done": False}

    def flip(topic, msg):
        if topic == "/altl/answer" and msg["kind"] in ("label", "feature") and not flipped["done"]:
            flipped["done"] = True
            msg = dict(msg, answer=not msg["answer"])
        return msg

    bad = tmp_path / "tampered.mcap"
    _rewrite(recorded[0], bad, flip)
    result = runner.invoke(app, ["replay", str(bad)])
    assert result.exit_code == 1
    assert "differs" in result.output and "/altl/update" in result.output


def test_a_changed_seed_diverges(recorded, tmp_path):
    bad = tmp_path / "seed.mcap"
    _rewrite(recorded[0], bad, lambda topic, m: dict(m, seed=m["seed"] + 1) if topic == "/altl/session" else m)
    result = runner.invoke(app, ["replay", str(bad)])
    assert result.exit_code == 1 and "differs" in result.output


def test_truncated_file_replays_what_was_written_and_says_where_it_ended(recorded, tmp_path):
    data = recorded[0].read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) * 2 // 3])
    result = runner.invoke(app, ["replay", str(cut), "--json"])
    assert result.exit_code == 0, result.output
    run = json.loads(result.stdout)
    assert run["replay"]["matches"] and not run["replay"]["complete"]
    assert "the file ends after" in run["replay"]["end_note"]
    full = json.loads(runner.invoke(app, ["replay", str(recorded[0]), "--json"]).stdout)
    assert 0 < run["queries"]["total"] <= full["queries"]["total"]
    fixed = tmp_path / "fixed.mcap"
    rec = runner.invoke(app, ["recover", str(cut), str(fixed)])
    assert rec.exit_code == 0 and "wrote" in rec.output
    assert runner.invoke(app, ["replay", str(fixed)]).exit_code == 0


@pytest.mark.parametrize(("content", "words"), [
    (b"", "empty"),
    (b"hello, this is not mcap", "not an MCAP file"),
    (b"\x89MCAP0\r\n" + b"\x00" * 64, "session"),
])
def test_broken_files_get_one_clear_line_and_exit_2(tmp_path, content, words):
    path = tmp_path / "broken.mcap"
    path.write_bytes(content)
    result = runner.invoke(app, ["replay", str(path)])
    assert result.exit_code == 2
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1 and str(path) in lines[0] and words in lines[0]
    assert "Traceback" not in result.output


def test_missing_session_file(tmp_path):
    result = runner.invoke(app, ["replay", str(tmp_path / "nope.mcap")])
    assert result.exit_code == 2 and "nope.mcap" in result.output


def test_recover_refuses_to_overwrite(recorded, tmp_path):
    target = tmp_path / "exists.mcap"
    target.write_bytes(b"keep")
    result = runner.invoke(app, ["recover", str(recorded[0]), str(target)])
    assert result.exit_code == 2 and target.read_bytes() == b"keep"


@pytest.mark.parametrize(("name", "sizes"), [
    ("paper-sandwich", [296, 28, 12, 11, 10, 9, 8, 7, 6, 4]),
    ("paper-coffee", [222, 21, 9, 8, 7, 5, 3]),
])
def test_committed_example_sessions_replay_the_papers_path(name, sizes):
    result = runner.invoke(app, ["replay", f"sessions/{name}.mcap", "--json"])
    assert result.exit_code == 0, result.output
    run = json.loads(result.stdout)
    assert run["replay"]["matches"] and run["version_space"] == sizes and run["correct"]


def test_real_sessions_open_with_the_plain_reader_and_validate_against_their_schemas(recorded):
    import jsonschema
    from mcap.reader import make_reader

    from altl.files.sessionfile import JsonDecoderFactory

    topics = set()
    for path in recorded[:2]:
        with path.open("rb") as f:
            reader = make_reader(f, decoder_factories=[JsonDecoderFactory()])
            for schema, channel, _, decoded in reader.iter_decoded_messages():
                jsonschema.validate(decoded, json.loads(schema.data))
                topics.add((channel.topic, schema.name))
    assert ("/altl/table", "foxglove.SceneUpdate") in topics
    assert {t for t, _ in topics} >= {"/altl/session", "/altl/demonstration", "/altl/query", "/altl/answer",
                                      "/altl/update", "/altl/iteration"}


def test_a_difference_names_the_field_that_differs(recorded, tmp_path):
    changed = {"done": False}

    def settle_elsewhere(topic, msg):
        if topic == "/altl/answer" and msg.get("settled") and not changed["done"]:
            changed["done"] = True
            msg = dict(msg, settled=[msg["settled"][0] + 5.0, msg["settled"][1]])
        return msg

    bad = tmp_path / "moved.mcap"
    _rewrite(recorded[0], bad, settle_elsewhere)
    result = runner.invoke(app, ["replay", str(bad)])
    assert result.exit_code == 1
    line = " ".join(result.output.split())
    assert "(/altl/answer) differs in settled: recorded /altl/answer {'settled': [" in line, line


def test_a_session_a_teacher_ended_by_raising_says_so_and_not_that_the_teacher_stopped(sandwich, tmp_path):
    # A notebook's own teacher raised on its third answer: the file is finished, and records why it ends
    from mcap.reader import make_reader

    from altl.core.options import task_options
    from altl.core.rngs import make_rngs
    from altl.evaluation.studies import read_session_run
    from altl.files.recording import recorded_session
    from altl.sessions.loop import Session
    from altl.sessions.runs import SessionConfig
    from altl.sessions.wire import EventRecorder
    from altl.teachers import OracleTeacher

    class Raising(OracleTeacher):
        answered = 0

        def answer(self, question):
            self.answered += 1
            if self.answered == 3:
                raise RuntimeError("lost the connection to the robot")
            return super().answer(question)

    options, rngs = task_options(sandwich), make_rngs(0)
    config = SessionConfig(sandwich, "paper", sandwich.scenes["paper"], options, seed=0)
    path = tmp_path / "s.mcap"
    with pytest.raises(RuntimeError), recorded_session(path) as emit:
        Session(config, Raising(sandwich, options, rngs.teacher), rngs, EventRecorder(emit)).run()
    with path.open("rb") as f:
        [stop] = [m for m in make_reader(f).iter_metadata() if m.name == "altl_stopped"]
    assert stop.metadata == {"why": "RuntimeError: lost the connection to the robot", "by": "error"}
    back = read_session_run(path)
    assert back.complete and back.run["stopped_by"] == "error: RuntimeError: lost the connection to the robot"
    assert back.note.endswith("; the session was ended by an error: RuntimeError: lost the connection to the robot")
    shown = CliRunner().invoke(app, ["replay", str(path)], env={"COLUMNS": "200"})
    assert shown.exit_code == 0, shown.output
    assert "the session was ended by an error: RuntimeError: lost the connection to the robot; nothing after" in \
        shown.output


def test_a_difference_inside_a_field_names_where_and_shows_both_values(recorded, tmp_path):
    # the demonstration's first step settled elsewhere: the summary of the message would cut before it
    def move(topic, msg):
        if topic == "/altl/demonstration" and msg["index"] == 1:
            msg = dict(msg, steps=[dict(msg["steps"][0], settled=[1.0e6, 2.0e6]), *msg["steps"][1:]])
        return msg

    bad = tmp_path / "moved.mcap"
    _rewrite(recorded[0], bad, move)
    result = runner.invoke(app, ["replay", str(bad)])
    assert result.exit_code == 1
    line = " ".join(result.output.split())
    assert "(/altl/demonstration) differs in steps[0].settled: recorded [1000000.0, 2000000.0], replayed [" \
        in line, line
