"""Session files: written as they happen, read back by mcap's own reader, salvaged when cut off."""

from __future__ import annotations

import contextlib
import io
import json
import os
import signal
import subprocess
import sys
import textwrap
from datetime import datetime
from pathlib import Path

import jsonschema
import pytest
from mcap.reader import make_reader
from mcap.writer import Writer

from altl import __version__
from altl.errors import AltlError, SessionFileError
from altl.files.foxglove import stamped
from altl.files.message_schema import schema_for
from altl.files.messages import (
    SCHEMA_NAMES,
    TOPICS,
    AnswerMsg,
    Color,
    CubePrimitive,
    IterationMsg,
    LocationStateMsg,
    ObjectMsg,
    Pose,
    Quat,
    QueryMsg,
    SceneEntity,
    SceneUpdateMsg,
    SessionMsg,
    Time,
    UpdateMsg,
    Vec3,
    to_json,
)
from altl.files.recording import Recorder, default_session_path, recorded_session
from altl.files.sessionfile import MAGIC, JsonDecoderFactory, read_session, recover
from altl.files.taskdata import task_to_dict
from altl.files.taskfile import load_task, resolve_task

BREAD = ObjectMsg(1, {"color": "yellow", "shape": "square", "size": "large"}, "a large yellow square")


def _events() -> list[tuple[str, object]]:
    """A short session's worth of real messages, one of most kinds."""
    cube = CubePrimitive(Pose(Vec3(0.1, 0.0, 0.2), Quat(0.0, 0.0, 0.0, 1.0)), Vec3(0.12, 0.12, 0.04),
                         Color(1.0, 0.8, 0.2, 1.0))
    entity = SceneEntity(Time(0, 0), "world", "placed-0", Time(0, 0), False,
                         [{"key": "object", "value": "bread"}], [cube])
    return [
        ("/altl/session", SessionMsg(__version__, task_to_dict(load_task(resolve_task("sandwich"))), "paper",
                                     [BREAD], {"epsilon": 0.5}, "paper", 7, 0, "oracle", 0.0, 1, "rebuild")),
        ("/altl/iteration", IterationMsg(1, 12, [1, 3], 0.25, False)),
        ("/altl/query", QueryMsg(1, "label", 0, "bread", object=BREAD, info_gain=0.918, n_best=2)),
        ("/altl/answer", AnswerMsg(1, "label", 0, True, "oracle")),
        ("/altl/update", UpdateMsg(1, 0, "label", 12, 6, [{"color": "yellow"}],
                                   LocationStateMsg([3.0, 21.0], [[1.0, 0.0], [0.0, 1.0]], 2))),
        ("/altl/table", SceneUpdateMsg([], [entity])),
        ("/altl/query", QueryMsg(2, "location", 0, "bread", point=[3.5, 21.0], deviation=0.4)),
        ("/altl/answer", AnswerMsg(2, "location", 0, False, "oracle", settled=[3.5, 21.1])),
    ]


class Ticks:
    """A clock that ticks 1 µs per call (log times in ns)."""

    def __init__(self) -> None:
        self.ns = 1_000_000_000

    def __call__(self) -> int:
        self.ns += 1_000
        return self.ns


def _record(events=None, clock=None) -> bytes:
    buf = io.BytesIO()
    recorder = Recorder(buf, clock=clock or Ticks())
    for topic, message in events or _events():
        recorder.emit(topic, message)
    recorder.close()
    return buf.getvalue()


@pytest.fixture(scope="module")
def session_bytes() -> bytes:
    return _record()


def _plain(data: bytes) -> list:
    reader = make_reader(io.BytesIO(data), decoder_factories=[JsonDecoderFactory()])
    return list(reader.iter_decoded_messages(log_time_order=False))


# -- writing ----------------------------------------------------------------------------------------
def _written(log_times: list[int]) -> list[tuple[str, dict]]:
    """``_events()`` as the writer writes them: None fields left out, table entities stamped."""
    return [(t, to_json(stamped(m, ns) if isinstance(m, SceneUpdateMsg) else m))
            for (t, m), ns in zip(_events(), log_times, strict=True)]


def test_round_trip_reads_back_with_the_plain_mcap_reader(session_bytes):
    decoded = _plain(session_bytes)
    assert [(d.channel.topic, d.decoded_message) for d in decoded] == _written([d.message.log_time for d in decoded])
    assert {d.channel.message_encoding for d in decoded} == {"json"}
    assert {d.schema.encoding for d in decoded} == {"jsonschema"}
    assert all(d.schema.name == SCHEMA_NAMES[d.channel.topic] for d in decoded)
    assert any(d.schema.name == "foxglove.SceneUpdate" for d in decoded)


def test_round_trip_reads_back_with_read_session(session_bytes):
    record = read_session(io.BytesIO(session_bytes))
    assert record.messages == _written([d.message.log_time for d in _plain(session_bytes)])
    assert record.complete
    assert record.end_note == "the file is complete: 8 messages"
    assert record.session["seed"] == 7
    assert [a["answer"] for a in record.by_topic("/altl/answer")] == [True, False]


def test_every_message_validates_against_the_schema_stored_in_the_file(session_bytes):
    for d in _plain(session_bytes):
        schema = json.loads(d.schema.data)
        jsonschema.Draft202012Validator.check_schema(schema)
        jsonschema.Draft202012Validator(schema).validate(d.decoded_message)


def test_a_message_missing_a_required_field_does_not_validate():
    schema = schema_for(QueryMsg)
    message = to_json(_events()[2][1])
    del message["text"]  # has a default, but the recorder always writes it
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(message, schema)


def test_a_field_that_is_none_is_left_out_and_optional_in_the_schema(session_bytes):
    query = next(d for d in _plain(session_bytes) if d.channel.topic == "/altl/query")
    assert "feature" not in query.decoded_message and "point" not in query.decoded_message
    assert query.decoded_message["info_gain"] == 0.918
    required = set(json.loads(query.schema.data)["required"])
    assert {"iteration", "kind", "text"} <= required and not {"feature", "point", "object"} & required
    null = dict(query.decoded_message, feature=None)  # a null is not what the schema allows
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(null, json.loads(query.schema.data))


@pytest.mark.parametrize("topic", list(TOPICS))
def test_schemas_are_generated_and_self_contained(topic):
    schema = schema_for(TOPICS[topic])
    text = json.dumps(schema)
    assert "$ref" not in text and "$defs" not in text
    assert schema["type"] == "object"
    fields = TOPICS[topic].__dataclass_fields__
    optional = {name for name, f in fields.items() if "None" in str(f.type)}
    assert set(schema["required"]) == set(fields) - optional


def _foxglove_problems(schema: object, path: str) -> list[str]:
    """Where ``schema`` leaves what Foxglove's JSON Schema reader understands: one ``type`` a node
    (object, array or a scalar, never null or a list of types), ``properties`` on every object,
    ``items`` on every array, and no keywords but type, properties, items, required, enum and
    description (so no anyOf/oneOf/$ref/$defs)."""
    if not isinstance(schema, dict):
        return [f"{path}: not a schema"]
    allowed = {"type", "properties", "items", "required", "enum", "description"}
    problems = [f"{path}: keyword {k}" for k in schema if k not in allowed]
    kind = schema.get("type")
    if kind not in ("object", "array", "string", "number", "integer", "boolean"):
        return [*problems, f"{path}: type {kind!r}"]
    if kind == "object":
        if not isinstance(schema.get("properties"), dict):
            return [*problems, f"{path}: an object without properties"]
        problems += [f"{path}: requires {r!r}, which it lacks" for r in schema.get("required", ())
                     if r not in schema["properties"]]
        for name, field in schema["properties"].items():
            problems += _foxglove_problems(field, f"{path}.{name}")
    if kind == "array":
        problems += _foxglove_problems(schema.get("items"), f"{path}[]")
    return problems


def _fresh_session(tmp_path: Path) -> Path:
    """A real session recorded by ``altl evaluate --record`` (the oracle teaching the coffee task)."""
    from typer.testing import CliRunner

    from altl.cli.app import app

    result = CliRunner().invoke(app, ["evaluate", "coffee", "--trials", "1", "--record", str(tmp_path),
                                      "--json", str(tmp_path / "run.json")])
    assert result.exit_code == 0, result.output
    return next(tmp_path.glob("*.mcap"))


def _schemas_of(data: bytes) -> list[tuple[object, dict]]:
    """Each schema of a file with one decoded message of its channel."""
    seen: dict[str, tuple[object, dict]] = {}
    for d in _plain(data):
        seen.setdefault(d.schema.name, (d.schema, d.decoded_message))
    return list(seen.values())


def test_a_freshly_recorded_session_has_only_foxglove_schemas(tmp_path):
    with open(_fresh_session(tmp_path), "rb") as f:
        found = _schemas_of(f.read())
    assert {s.name for s, _ in found} == set(SCHEMA_NAMES.values())
    for schema, message in found:
        body = {k: v for k, v in json.loads(schema.data).items() if k != "$schema"}
        assert _foxglove_problems(body, schema.name) == [], schema.name
        jsonschema.validate(message, body)
    assert "anyOf" not in json.dumps([json.loads(s.data) for s, _ in found])


def test_a_repeating_clock_still_gives_strictly_increasing_log_times():
    data = _record(clock=lambda: 5)
    times = [d.message.log_time for d in _plain(data)]
    assert times == list(range(5, 5 + len(_events())))


def test_the_altl_metadata_record_is_written_once(session_bytes):
    metadata = list(make_reader(io.BytesIO(session_bytes)).iter_metadata())
    assert [(m.name, m.metadata) for m in metadata] == [("altl", {"altl_version": __version__})]


def test_close_twice_is_harmless_and_emit_after_close_is_refused():
    recorder = Recorder(io.BytesIO())
    recorder.close()
    recorder.close()
    with pytest.raises(ValueError, match="closed"):
        recorder.emit(*_events()[0])


def test_emit_refuses_a_message_of_another_topic():
    with pytest.raises(TypeError, match="SessionMsg"):
        Recorder(io.BytesIO()).emit("/altl/answer", _events()[0][1])


# -- reading what cannot be read ---------------------------------------------------------------------
def test_every_cut_leaves_a_prefix_of_the_messages_or_a_session_file_error(session_bytes):
    everything = read_session(io.BytesIO(session_bytes)).messages
    previous = 0
    for cut in range(0, len(session_bytes), 7):
        try:
            record = read_session(io.BytesIO(session_bytes[:cut]))
        except SessionFileError as e:
            assert previous == 0 and "\n" not in str(e)  # only before /altl/session is complete
            continue
        n = len(record.messages)
        assert record.messages == everything[:n] and n >= previous
        assert not record.complete and record.end_note.startswith(f"the file ends after {n} message")
        previous = n
    assert previous == len(everything)  # the cuts inside the summary keep every message


def test_a_cut_in_the_middle_of_a_record_says_so(session_bytes):
    record = read_session(io.BytesIO(session_bytes[: len(session_bytes) // 2]))
    assert "cut off in the middle of a record" in record.end_note
    assert "did not finish" in record.end_note


def test_corrupt_bytes_never_raise_anything_but_session_file_error(session_bytes):
    for offset in range(len(MAGIC), len(session_bytes), 13):
        data = bytearray(session_bytes)
        data[offset] ^= 0xFF
        with contextlib.suppress(SessionFileError):  # anything else fails the test
            read_session(io.BytesIO(bytes(data)))


@pytest.mark.parametrize(
    ("content", "expected"),
    [
        (b"", "empty"),
        (b"this is a text file, not a session\n", "not an MCAP file"),
        (bytes(range(256)) * 4, "not an MCAP file"),
        (MAGIC, "no /altl/session"),
        (MAGIC + b"\x01\xff\xff\xff\xff\xff\xff\xff\x7f", "no /altl/session"),
    ],
)
def test_unreadable_files_give_one_line_naming_the_file(tmp_path, content, expected):
    path = tmp_path / "bad.mcap"
    path.write_bytes(content)
    with pytest.raises(SessionFileError, match=expected) as info:
        read_session(path)
    assert str(info.value).startswith(str(path)) and "\n" not in str(info.value)


def test_a_missing_file_is_a_session_file_error(tmp_path):
    with pytest.raises(SessionFileError, match="cannot read"):
        read_session(tmp_path / "nope.mcap")


def test_an_mcap_file_without_a_session_message_is_refused():
    buf = io.BytesIO()
    writer = Writer(buf)
    writer.start()
    channel = writer.register_channel("/other", "json", writer.register_schema("x", "jsonschema", b"{}"))
    writer.add_message(channel, 1, b"{}", 1)
    writer.finish()
    with pytest.raises(SessionFileError, match="no /altl/session"):
        read_session(io.BytesIO(buf.getvalue()))


# -- recovery ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("fraction", [0.5, 0.8, 1.0])
def test_recover_writes_a_file_the_plain_reader_opens(tmp_path, session_bytes, fraction):
    broken, fixed = tmp_path / "broken.mcap", tmp_path / "fixed.mcap"
    broken.write_bytes(session_bytes[: int(len(session_bytes) * fraction)])
    salvaged = read_session(broken)
    assert recover(broken, fixed) == len(salvaged.messages) > 0
    with open(fixed, "rb") as f:
        copied = list(make_reader(f, decoder_factories=[JsonDecoderFactory()]).iter_decoded_messages())
    original = _plain(session_bytes)[: len(copied)]
    assert [(d.channel.topic, d.decoded_message) for d in copied] == salvaged.messages
    assert [d.message.log_time for d in copied] == [d.message.log_time for d in original]
    assert [d.schema.data for d in copied] == [d.schema.data for d in original]
    again = read_session(fixed)  # a file recovered from a cut-off one keeps saying so
    assert again.complete is (fraction == 1.0)
    assert ("recovered (altl recover) from broken.mcap, which was read in part: it was cut off" in again.end_note) \
        is (fraction < 1.0)


def test_recover_refuses_to_overwrite(tmp_path, session_bytes):
    broken, fixed = tmp_path / "broken.mcap", tmp_path / "fixed.mcap"
    broken.write_bytes(session_bytes)
    fixed.write_bytes(b"keep me")
    with pytest.raises(SessionFileError, match="already exists"):
        recover(broken, fixed)
    assert fixed.read_bytes() == b"keep me"


# -- files on disk -----------------------------------------------------------------------------------
def test_recorded_session_creates_directories_and_refuses_to_overwrite(tmp_path):
    path = tmp_path / "a" / "b" / "s.mcap"
    with recorded_session(path) as emit:
        emit(*_events()[0])
    assert read_session(path).complete
    with pytest.raises(SessionFileError, match="already exists"), recorded_session(path):
        pass
    assert read_session(path).complete


@pytest.mark.parametrize("interruption", [KeyboardInterrupt, RuntimeError])
def test_recorded_session_finishes_the_file_when_interrupted(tmp_path, interruption):
    path = tmp_path / "s.mcap"
    with pytest.raises(interruption), recorded_session(path) as emit:
        for topic, message in _events()[:3]:
            emit(topic, message)
        raise interruption()
    record = read_session(path)
    assert record.complete and len(record.messages) == 3


def test_default_session_path_never_names_an_existing_file(tmp_path):
    now = datetime(2024, 5, 6, 7, 8, 9)
    first = default_session_path("make sandwich", tmp_path, now=now)
    assert first == tmp_path / "20240506-070809-make-sandwich.mcap"
    first.touch()
    second = default_session_path("make sandwich", tmp_path, now=now)
    assert second.name == "20240506-070809-make-sandwich-2.mcap"
    second.touch()
    assert default_session_path("make sandwich", tmp_path, now=now).name.endswith("-3.mcap")


def test_errors_are_altl_errors():
    assert issubclass(SessionFileError, AltlError)


KILLED_WRITER = textwrap.dedent(
    """
    import sys, time
    from altl.files.recording import Recorder
    from tests.files.test_recording import _events
    recorder = Recorder(sys.argv[1])
    for topic, message in _events():
        recorder.emit(topic, message)
        print(topic, flush=True)
    time.sleep(60)
    """
)


def test_a_process_killed_after_k_messages_leaves_all_k_readable(tmp_path):
    path, k = tmp_path / "killed.mcap", len(_events())
    root = Path(__file__).resolve().parents[2]
    process = subprocess.Popen([sys.executable, "-c", KILLED_WRITER, str(path)], cwd=root,
                               stdout=subprocess.PIPE, text=True)
    try:
        lines = [process.stdout.readline() for _ in range(k)]
    finally:
        os.kill(process.pid, signal.SIGKILL)
        process.wait(timeout=10)
        process.stdout.close()
    assert len([line for line in lines if line]) == k
    record = read_session(path)
    assert not record.complete
    # The table message is stamped with the clock's log time, which the record does not give back.
    assert [m for m in record.messages if m[0] != "/altl/table"] == [
        m for m in _written([0] * k) if m[0] != "/altl/table"]
    assert [t for t, _ in record.messages] == [t for t, _ in _events()]
    assert "between two records" in record.end_note


def test_table_entities_are_stamped_with_their_log_time(session_bytes):
    (table,) = [d for d in _plain(session_bytes) if d.channel.topic == "/altl/table"]
    ns = table.message.log_time
    assert [e["timestamp"] for e in table.decoded_message["entities"]] == [
        {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}]


def test_a_session_deletes_the_old_tiles_when_the_table_is_cleared(tmp_path):
    record = read_session(_fresh_session(tmp_path))
    tables = record.by_topic("/altl/table")
    deleting = [k for k, m in enumerate(tables) if m["deletions"]]
    assert all(m["deletions"] == [{"timestamp": m["entities"][0]["timestamp"], "type": 1, "id": ""}]
               for m in (tables[k] for k in deleting))  # type 1: delete every entity drawn before
    # One deletion per cleared table: each demonstration and each execution starts with one, and a
    # message that follows one with more tiles on it (a new stack) always deletes.
    placed = [sum(e["id"].startswith("placed-") for e in m["entities"]) for m in tables]
    assert deleting[0] == 0 and placed[0] == 1
    for k in range(1, len(tables)):
        if placed[k] <= placed[k - 1]:  # fewer or as many tiles than before: a new stack was begun
            assert k in deleting, (k, placed[k - 1], placed[k])
        else:
            assert k not in deleting
    demos, executions = record.by_topic("/altl/demonstration"), placed.count(1)
    assert len(deleting) == executions and executions > len(demos)


def test_the_table_top_spans_the_parked_objects_and_the_assembly_spot(tmp_path):
    record = read_session(_fresh_session(tmp_path))
    first = record.by_topic("/altl/table")[0]
    (top,) = [e for e in first["entities"] if e["id"] == "table"]
    cube = top["cubes"][0]
    left = cube["pose"]["position"]["x"] - cube["size"]["x"] / 2
    right = cube["pose"]["position"]["x"] + cube["size"]["x"] / 2
    parked = [e["cubes"][0] for e in first["entities"] if e["id"].startswith("parked-")]
    assert parked
    for c in parked:  # every parked object and the spot at x = 0 lie on it, 5 cm in from its ends
        assert left + 0.05 - 1e-9 <= c["pose"]["position"]["x"] - c["size"]["x"] / 2
        assert c["pose"]["position"]["x"] + c["size"]["x"] / 2 <= right - 0.05 + 1e-9
    assert left <= -0.05 and right < 1.2  # tied to the objects, not a fixed 120 cm
