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
from dataclasses import asdict
from datetime import datetime
from pathlib import Path

import jsonschema
import pytest
from mcap.reader import make_reader
from mcap.writer import Writer

from altl import __version__
from altl.errors import AltlError, SessionFileError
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
                                     [BREAD], {"epsilon": 0.5}, "paper", 7, 0, "oracle", 0.0, 1)),
        ("/altl/iteration", IterationMsg(1, 12, [1, None], 0.25, False)),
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
def test_round_trip_reads_back_with_the_plain_mcap_reader(session_bytes):
    decoded = _plain(session_bytes)
    assert [(d.channel.topic, d.decoded_message) for d in decoded] == [(t, asdict(m)) for t, m in _events()]
    assert {d.channel.message_encoding for d in decoded} == {"json"}
    assert {d.schema.encoding for d in decoded} == {"jsonschema"}
    assert all(d.schema.name == SCHEMA_NAMES[d.channel.topic] for d in decoded)
    assert any(d.schema.name == "foxglove.SceneUpdate" for d in decoded)


def test_round_trip_reads_back_with_read_session(session_bytes):
    record = read_session(io.BytesIO(session_bytes))
    assert record.messages == [(t, asdict(m)) for t, m in _events()]
    assert record.complete
    assert record.end_note == "the file is complete: 8 messages"
    assert record.session["seed"] == 7
    assert [a["answer"] for a in record.by_topic("/altl/answer")] == [True, False]


def test_every_message_validates_against_the_schema_stored_in_the_file(session_bytes):
    for d in _plain(session_bytes):
        schema = json.loads(d.schema.data)
        jsonschema.Draft202012Validator.check_schema(schema)
        jsonschema.Draft202012Validator(schema).validate(d.decoded_message)


def test_a_message_missing_a_defaulted_field_does_not_validate():
    schema = schema_for(QueryMsg)
    message = asdict(_events()[2][1])
    del message["feature"]  # has a default, but the recorder always sends the full shape
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(message, schema)


@pytest.mark.parametrize("topic", list(TOPICS))
def test_schemas_are_generated_and_self_contained(topic):
    schema = schema_for(TOPICS[topic])
    text = json.dumps(schema)
    assert "$ref" not in text and "$defs" not in text
    assert schema["type"] == "object"
    assert set(schema["required"]) == set(TOPICS[topic].__dataclass_fields__)


def _foxglove_problems(schema: dict, path: str) -> list[str]:
    """What Foxglove Studio's open-source JSON Schema parser (mcap-support parseJsonSchema) rejects."""
    scalars = {"boolean", "string", "number", "integer"}
    if schema.get("type") != "object" or not isinstance(schema.get("properties"), dict):
        return [f"{path}: not an object with properties"]
    problems = []
    for name, field in schema["properties"].items():
        where, kind = f"{path}.{name}", field.get("type")
        if kind == "object":
            problems += _foxglove_problems(field, where)
        elif kind == "array":
            item = field.get("items", {})
            if item.get("type") == "object":
                problems += _foxglove_problems(item, where)
            elif item.get("type") not in scalars:
                problems.append(f"{where}: array items of type {item.get('type')}")
        elif kind not in scalars:
            problems.append(f"{where}: type {kind}")
    return problems


def test_foxglove_can_parse_the_table_schema():
    assert _foxglove_problems(schema_for(TOPICS["/altl/table"]), "SceneUpdate") == []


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
    assert read_session(fixed).complete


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
    assert record.messages == [(t, asdict(m)) for t, m in _events()]
    assert "between two records" in record.end_note
